#include "service.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "monorail/adapters/dds/convert.hpp"

namespace monorail::service {

struct TomlDocument {
  toml::table table;
  const toml::table* section(const std::string& name) const { return table[name].as_table(); }
};

template <typename T>
std::optional<std::optional<T>> Section::value(const std::string& key) {
  known_.insert(key);
  const toml::table* table = document_->section(name_);
  const toml::node* node = table == nullptr ? nullptr : table->get(key);
  if (node == nullptr) return std::nullopt;
  if constexpr (std::is_same_v<T, double>) {
    if (!node->is_number()) return std::optional<T>{};
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    if (!node->is_integer()) return std::optional<T>{};
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!node->is_boolean()) return std::optional<T>{};
  } else {
    static_assert(std::is_same_v<T, std::string>);
    if (!node->is_string()) return std::optional<T>{};
  }
  return std::optional<T>{node->value<T>()};
}

double Section::number(const std::string& key, double fallback, double min, double max) {
  const auto value = this->value<double>(key);
  if (!value) return fallback;
  if (!*value || !(**value >= min && **value <= max)) {
    if (!error_) {
      error_ = name_ + "." + key + ": expected a number in [" + std::to_string(min) + ", " +
               std::to_string(max) + "]";
    }
    return fallback;
  }
  return **value;
}

std::int64_t Section::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                              std::int64_t max) {
  const auto value = this->value<std::int64_t>(key);
  if (!value) return fallback;
  if (!*value || **value < min || **value > max) {
    if (!error_) {
      error_ = name_ + "." + key + ": expected an integer in [" + std::to_string(min) + ", " +
               std::to_string(max) + "]";
    }
    return fallback;
  }
  return **value;
}

std::string Section::text(const std::string& key, const std::string& fallback) {
  const auto value = this->value<std::string>(key);
  if (!value) return fallback;
  if (!*value) {
    if (!error_) error_ = name_ + "." + key + ": expected a string";
    return fallback;
  }
  return **value;
}

bool Section::flag(const std::string& key, bool fallback) {
  const auto value = this->value<bool>(key);
  if (!value) return fallback;
  if (!*value) {
    if (!error_) error_ = name_ + "." + key + ": expected true or false";
    return fallback;
  }
  return **value;
}

Section::Matrix3 Section::matrix3(const std::string& key, const Matrix3& fallback) {
  known_.insert(key);
  const toml::table* table = document_->section(name_);
  const toml::node* node = table == nullptr ? nullptr : table->get(key);
  if (node == nullptr) return fallback;
  Matrix3 matrix{};
  const toml::array* rows = node->as_array();
  bool shaped = rows != nullptr && rows->size() == 3;
  for (std::size_t r = 0; shaped && r < 3; ++r) {
    const toml::array* row = (*rows)[r].as_array();
    shaped = row != nullptr && row->size() == 3;
    for (std::size_t c = 0; shaped && c < 3; ++c) {
      const auto value = (*row)[c].value<double>();
      shaped = value.has_value();
      if (shaped) matrix[r][c] = *value;
    }
  }
  if (!shaped) {
    if (!error_) error_ = name_ + "." + key + ": expected three rows of three numbers";
    return fallback;
  }
  return matrix;
}

navigation::Result<navigation::Success> Section::finish() const {
  if (error_) return navigation::Error{*error_};
  if (const toml::table* table = document_->section(name_)) {
    for (const auto& [key, value] : *table) {
      if (known_.count(std::string(key.str())) == 0) {
        return navigation::Error{name_ + "." + std::string(key.str()) + ": unknown key"};
      }
    }
  }
  return navigation::Success{};
}

navigation::Result<Config> Config::load(const std::string& path) {
  try {
    Config config;
    config.path_ = path;
    config.document_ = std::make_shared<const TomlDocument>(TomlDocument{toml::parse_file(path)});
    return config;
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
          << e.description();
    return navigation::Error{where.str()};
  }
}

namespace {

/// The [imu] section: the IMU's datasheet. `grade` picks a unit; each field given replaces its
/// figure; validate() holds the ranges, with the field's name.
navigation::Result<navigation::Success> readImuSpecification(
    const Config& config, navigation::ImuSpecification& specification) {
  Section s = config.section("imu");
  auto named = navigation::imuSpecificationNamed(s.text("grade", "paper-fog"));
  if (!named) return navigation::Error{"imu.grade: " + named.error().message};
  specification = named.value();
  constexpr double kAny = 1e12;
  for (const navigation::ImuSpecificationField& field : navigation::imuSpecificationFields()) {
    specification.*field.value = s.number(field.key, specification.*field.value, -kAny, kAny);
  }
  if (auto done = s.finish(); !done) return done;
  return navigation::validate(specification);
}

/// The [drive] section: crane control's drive, as its commissioning knows it.
navigation::Result<navigation::Success> readOdometer(const Config& config,
                                                     navigation::OdometerConfig& c) {
  Section s = config.section("drive");
  c.enabled = s.flag("odometer", c.enabled);
  c.metres_per_count = s.number("metres_per_count", c.metres_per_count, 1e-6, 1);
  c.scale_sigma = s.number("scale_sigma", c.scale_sigma, 1e-6, 0.2);
  c.scale_variance_per_m = s.number("scale_variance_per_m", c.scale_variance_per_m, 0, 1e-4);
  c.creep_sigma_per_mps2 = s.number("creep_sigma_per_mps2", c.creep_sigma_per_mps2, 0, 0.1);
  c.window_s = s.number("window_s", c.window_s, 0.01, 5);
  c.speed_sigma_mps = s.number("speed_sigma_mps", c.speed_sigma_mps, 1e-5, 1);
  c.slip_fraction = s.number("slip_fraction", c.slip_fraction, 0, 0.5);
  c.slip_per_mps2 = s.number("slip_per_mps2", c.slip_per_mps2, 0, 1);
  c.latency_s = s.number("latency_s", c.latency_s, 0, 1);
  c.delay_s = s.number("delay_s", c.delay_s, 0, 2);
  c.lost_after_s = s.number("lost_after_s", c.lost_after_s, 0.05, 10);
  c.fault_after_s = s.number("fault_after_s", c.fault_after_s, 0, 10);
  c.rejoin_after_s = s.number("rejoin_after_s", c.rejoin_after_s, 0, 600);
  if (auto done = s.finish(); !done) return done;
  if (auto valid = navigation::validate(c); !valid) {
    return navigation::Error{"drive." + valid.error().message};
  }
  return navigation::Success{};
}

}  // namespace

Section Config::section(const std::string& name) const {
  return Section(document_, name);
}

std::string Config::resolve(const std::string& path) const {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(path_).parent_path() / path).lexically_normal().string();
}

namespace {

/// FNV-1a, 64 bits: a checksum of the configuration, not a defence against forgery.
void fold(std::uint64_t& hash, std::string_view bytes) {
  for (const char c : bytes) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 0x100000001b3ULL;
  }
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

std::uint64_t navigationFingerprint(const Config& config) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char* name : {"navigation", "imu", "drive", "sins", "fusion"}) {
    const toml::table* section = config.document_->section(name);
    toml::table values = section == nullptr ? toml::table{} : *section;
    for (const char* key : {"track_csv", "tags_csv", "checkpoint_file", "correction_timeout_s"})
      values.erase(key);
    std::ostringstream text;
    text << name << '\n' << toml::toml_formatter(values, toml::format_flags::none) << '\n';
    fold(hash, text.str());
  }
  Section navigation = config.section("navigation");
  for (const char* file : {"track_csv", "tags_csv"}) {
    fold(hash, fileBytes(config.resolve(navigation.text(file, ""))));
  }
  return hash;
}

std::string Config::text() const {
  std::ostringstream out;
  out << toml::toml_formatter(document_->table);
  return out.str();
}

navigation::Result<ServiceSettings> readServiceSettings(const Config& config) {
  Section section = config.section("service");
  ServiceSettings settings;
  settings.crane_id = section.text("crane_id", "");
  settings.domain_id = static_cast<int>(section.integer("domain_id", 0, 0, 230));
  settings.dds_config = section.text("dds_config", "");
  settings.log_level = section.text("log_level", "info");
  if (auto done = section.finish(); !done) return done.error();
  if (spdlog::level::from_str(settings.log_level) == spdlog::level::off &&
      settings.log_level != "off") {
    return navigation::Error{"service.log_level: expected trace, debug, info, warn, error or off"};
  }
  if (!settings.dds_config.empty() && settings.dds_config.find('<') == std::string::npos &&
      settings.dds_config.rfind("file://", 0) != 0) {
    settings.dds_config = "file://" + config.resolve(settings.dds_config);
  }
  return settings;
}

navigation::Result<std::optional<dds::SecurityFiles>> readSecuritySettings(const Config& config) {
  Section section = config.section("security");
  const bool enabled = section.flag("enabled", false);
  // Absolute: Cyclone takes them as file: URIs, read wherever the process runs.
  const auto file = [&](const std::string& key) {
    const std::string path = section.text(key, "");
    return path.empty() ? path : std::filesystem::absolute(config.resolve(path)).string();
  };
  dds::SecurityFiles files{file("identity_ca"), file("identity_certificate"),
                           file("private_key"), file("permissions_ca"),
                           file("governance"),  file("permissions")};
  if (auto done = section.finish(); !done) return done.error();
  if (!enabled) return std::optional<dds::SecurityFiles>();
  const std::pair<const char*, const std::string*> named[] = {
      {"identity_ca", &files.identity_ca}, {"identity_certificate", &files.identity_certificate},
      {"private_key", &files.private_key}, {"permissions_ca", &files.permissions_ca},
      {"governance", &files.governance},   {"permissions", &files.permissions}};
  for (const auto& [key, path] : named) {
    if (path->empty())
      return navigation::Error{std::string("security.") + key + ": needed when enabled"};
  }
  return std::optional<dds::SecurityFiles>(files);
}

navigation::Result<navigation::TrackNavigatorConfig::Compensation> compensationNamed(
    const std::string& name) {
  if (name == "interpolated") return navigation::TrackNavigatorConfig::Compensation::kInterpolated;
  if (name == "paper") return navigation::TrackNavigatorConfig::Compensation::kPaper;
  return navigation::Error{"expected interpolated or paper, got '" + name + "'"};
}

navigation::Result<NavigationSettings> readNavigationSettings(const Config& config) {
  Section s = config.section("navigation");
  NavigationSettings settings;
  settings.track_csv = config.resolve(s.text("track_csv", ""));
  settings.tags_csv = config.resolve(s.text("tags_csv", ""));
  navigation::TrackNavigatorConfig& n = settings.navigator;
  n.init_chainage_m = s.number("init_chainage_m", n.init_chainage_m, -1e6, 1e6);
  n.init_chainage_sigma_m = s.number("init_chainage_sigma_m", n.init_chainage_sigma_m, 0, 100);
  n.align_s = s.number("align_s", n.align_s, 0, 3600);
  n.hang_m = s.number("hang_m", n.hang_m, 0, 5);
  const std::string compensation = s.text("compensation", "interpolated");
  n.lookahead = static_cast<int>(s.integer("lookahead", n.lookahead, 1, 8));
  n.subsamples = static_cast<int>(s.integer("subsamples", n.subsamples, 1, 6));
  n.pass.antenna_offset_m = s.number("antenna_offset_m", n.pass.antenna_offset_m, -10, 10);
  n.pass.read_zone_m = s.number("read_zone_m", n.pass.read_zone_m, 0.05, 20);
  n.bias_margin = s.number("bias_margin", n.bias_margin, 1, 10);
  n.slowest_creep_mps = s.number("slowest_creep_mps", n.slowest_creep_mps, 1e-3, 1);
  n.integrity.risk = s.number("integrity_risk", n.integrity.risk, 1e-9, 0.1);
  n.integrity.sigma_inflation = s.number("sigma_inflation", n.integrity.sigma_inflation, 1, 10);
  n.integrity.allowance_m = s.number("protection_allowance_m", n.integrity.allowance_m, 0, 10);
  if (auto done = s.finish(); !done) return done.error();
  auto named = compensationNamed(compensation);
  if (!named) return navigation::Error{"navigation.compensation: " + named.error().message};
  n.compensation = named.value();
  if (auto imu = readImuSpecification(config, n.imu); !imu) return imu.error();
  if (auto drive = readOdometer(config, n.odometer); !drive) return drive.error();
  if (settings.track_csv.empty() || settings.tags_csv.empty()) {
    return navigation::Error{"navigation.track_csv and navigation.tags_csv are required"};
  }
  if (auto valid = navigation::validate(n); !valid) {
    return navigation::Error{"navigation." + valid.error().message};
  }
  return settings;
}

Status::Status(const dds::Participant& participant, std::string service, std::string crane_id,
               Heartbeat heartbeat)
    : service_(std::move(service)), crane_id_(std::move(crane_id)) {
  // Fleet-wide: every status in one partition.
  if (heartbeat == Heartbeat::kPublished) writer_.emplace(participant, "");
}

void Status::setState(monorail_ServiceState state) {
  if (state == state_) return;
  state_ = state;
  publish();
}

void Status::beat() {
  if (degraded != published_degraded_ ||
      std::chrono::steady_clock::now() - last_beat_ >= std::chrono::seconds(1)) {
    publish();
  }
}

void Status::publish() {
  last_beat_ = std::chrono::steady_clock::now();
  if (!writer_) return;
  monorail_ServiceStatus sample{};
  static_cast<void>(dds::copyKey(sample.service, sizeof sample.service, service_, "service"));
  if (!crane_id_.empty()) {
    static_cast<void>(dds::copyKey(sample.crane_id, sizeof sample.crane_id, crane_id_, "crane"));
  }
  published_degraded_ = degraded;
  sample.state =
      state_ == monorail_SERVICE_RUNNING && degraded ? monorail_SERVICE_DEGRADED : state_;
  sample.samples_in = samples_in;
  sample.samples_out = samples_out;
  sample.bytes_out = bytes_out;
  sample.samples_rejected = samples_rejected;
  sample.samples_lost = samples_lost + wire.samples_lost;
  sample.deadlines_missed = wire.deadlines_missed;
  sample.liveliness_lost = wire.liveliness_lost;
  const std::string error = lastError().substr(0, sizeof sample.last_error - 1);
  std::copy(error.begin(), error.end(), sample.last_error);
  if (const std::string failed = writer_->write(sample); !failed.empty()) {
    spdlog::error("{}", failed);
  }
}

void Status::logTotals() const {
  spdlog::info(
      "stopping: {} samples in, {} out, {} rejected, {} lost (by their numbers, or dropped), {} "
      "lost by DDS's count, {} held back at their writers by a full reader, {} deadlines "
      "missed, {} liveliness lost",
      samples_in, samples_out, samples_rejected, samples_lost, wire.samples_lost,
      wire.samples_rejected, wire.deadlines_missed, wire.liveliness_lost);
}

void setUpLogging(const std::string& service, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(service);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %n %l: %v");
  spdlog::set_level(spdlog::level::from_str(level));
}

void listenGuarded(std::optional<dds::DataListener>& slot, dds_entity_t reader, std::mutex& guard,
                   Status& status, const std::string& what, std::function<void()> on_data) {
  slot.emplace(
      reader,
      [&guard, on_data = std::move(on_data)] {
        const std::lock_guard lock(guard);
        on_data();
      },
      [&guard, &status, what](const std::string& failure) {
        const std::lock_guard lock(guard);
        status.error("handling " + what + ": " + failure);
      });
}

}  // namespace monorail::service
