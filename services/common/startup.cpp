#include "startup.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "monorail/adapters/track_files.hpp"

namespace monorail::service {
namespace {

// Never Cyclone's default configuration (multicast on every interface): the network is chosen
// on purpose, by the configuration file or the environment.
bool busChosen(const std::string& dds_config) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return !dds_config.empty() || (uri != nullptr && *uri != '\0');
}

const char* const kChooseTheBus =
    "name a Cyclone configuration, deploy/cyclonedds-loopback.xml on one machine or "
    "deploy/cyclonedds-mine.xml on the mine network";

// "YYYY-MM-DD HH:MM:SS UTC".
std::string utcText(std::time_t time) {
  std::tm tm{};
  gmtime_r(&time, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

// Weeks ahead: renewing takes a visit to the PKI's machine and a restart of each service.
constexpr std::time_t kWarnAhead = 30 * 24 * 3600;

void warnOfExpiry(const Credentials& credentials) {
  const std::time_t left = credentials.expires - std::time(nullptr);
  spdlog::warn("DDS Security: {} expires at {}, in {} days: renew it (docs/security.md)",
               credentials.expiring, utcText(credentials.expires),
               std::max<std::time_t>(left, 0) / 86400);
}

}  // namespace

Startup::Startup(std::string name, const std::string& description)
    : name_(std::move(name)), app_(name_ + ": " + description) {
  app_.add_option("--config", config_path_, "configuration file (TOML)")->required();
  app_.add_option("--crane", crane_id_, "crane id, instead of the file's service.crane_id");
  app_.add_option("--security", security_path_,
                  "a file whose [security] section replaces the configuration's (an identity)");
}

bool Startup::start(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code_ = app_.exit(e);
    return false;
  }
  auto config = Config::load(config_path_);
  if (!config) {
    std::fprintf(stderr, "%s: %s\n", name_.c_str(), config.error().message.c_str());
    exit_code_ = 2;
    return false;
  }
  config_ = std::move(config).value();
  auto settings = readServiceSettings(*config_);
  if (!settings) {
    exit_code_ = fail(settings.error().message);
    return false;
  }
  settings_ = settings.value();
  if (!crane_id_.empty()) settings_.crane_id = crane_id_;
  if (!busChosen(settings_.dds_config)) {
    exit_code_ =
        fail(std::string("service.dds_config and CYCLONEDDS_URI are both empty: ") + kChooseTheBus);
    return false;
  }
  // The IDL bounds the key (CraneId, string<32>); a longer one could not be sent.
  constexpr std::size_t kMaxCraneId = sizeof(monorail_CraneId) - 1;
  if (settings_.crane_id.empty() || settings_.crane_id.size() > kMaxCraneId) {
    exit_code_ = fail("service.crane_id (or --crane): needed, 1 to " + std::to_string(kMaxCraneId) +
                      " characters");
    return false;
  }
  auto security = loadSecurity(security_path_, &*config_, settings_.domain_id);
  if (!security) {
    std::fprintf(stderr, "%s: %s\n", name_.c_str(), security.error().message.c_str());
    exit_code_ = 2;
    return false;
  }
  security_ = std::move(security).value();
  setUpLogging(name_, settings_.log_level);
  return true;
}

int Startup::fail(const std::string& message) const {
  std::fprintf(stderr, "%s: %s: %s\n", name_.c_str(), config_path_.c_str(), message.c_str());
  return 2;
}

void Startup::announce() const {
  spdlog::info("crane '{}', configuration {}:\n{}", settings_.crane_id, config_path_,
               config_->text());
}

navigation::Result<std::optional<Credentials>> loadSecurity(const std::string& security_file,
                                                            const Config* config, int domain) {
  std::optional<Config> identity_file;
  if (!security_file.empty()) {
    auto loaded = Config::load(security_file);
    if (!loaded) return loaded.error();
    identity_file = std::move(loaded).value();
    config = &*identity_file;
  }
  if (config == nullptr) return std::optional<Credentials>();
  auto files = readSecuritySettings(*config);
  if (!files) return navigation::Error{config->path() + ": " + files.error().message};
  // An identity asked for on the command line and not given would join plain, unheard.
  if (!files.value() && identity_file)
    return navigation::Error{security_file + ": [security] with enabled = true needed"};
  if (!files.value()) return std::optional<Credentials>();
  if (auto problem = dds::pluginProblem()) return navigation::Error{*problem};
  const dds::CredentialCheck check =
      dds::checkCredentials(*files.value(), std::time(nullptr), domain);
  if (check.problem) return navigation::Error{"DDS Security: " + *check.problem};
  return std::optional<Credentials>(Credentials{*files.value(), check.expires, check.expiring});
}

std::optional<dds::SecurityFiles> filesOf(const std::optional<Credentials>& credentials) {
  if (!credentials) return std::nullopt;
  return credentials->files;
}

ExpiryWatch::ExpiryWatch(const std::optional<Credentials>& credentials) {
  if (!credentials) return;
  spdlog::info("DDS Security: identity {}, until {} ({})", credentials->files.identity_certificate,
               utcText(credentials->expires), credentials->expiring);
  thread_ = std::thread([this, credentials = *credentials] {
    std::unique_lock lock(mutex_);
    const auto until = [&](std::time_t t) {
      return wake_.wait_until(lock, std::chrono::system_clock::from_time_t(t),
                              [this] { return stopping_; });
    };
    if (until(credentials.expires - kWarnAhead)) return;
    warnOfExpiry(credentials);
    if (until(credentials.expires)) return;
    spdlog::critical(
        "DDS Security: {} expired at {}: stopping, the participant may no longer join "
        "(docs/security.md, \"Rotation and expiry\")",
        credentials.expiring, utcText(credentials.expires));
    expired_.store(true);
    // The process, not this thread: the shutdown's signal thread takes it (ShutdownSignals).
    ::kill(::getpid(), SIGTERM);
  });
}

ExpiryWatch::~ExpiryWatch() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void addBusOptions(CLI::App& app, BusOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-config", options.dds_config,
                 "Cyclone configuration (file: URI or XML); default CYCLONEDDS_URI");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--security", options.security_file,
                 "a file with a [security] section: the tool's DDS Security identity");
}

std::optional<int> startTool(CLI::App& app, int argc, char** argv, const std::string& name,
                             BusOptions& options) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!busChosen(options.dds_config)) {
    std::fprintf(stderr, "%s: --dds-config and CYCLONEDDS_URI are both empty: %s\n", name.c_str(),
                 kChooseTheBus);
    return 2;
  }
  auto security = loadSecurity(options.security_file, nullptr, options.domain);
  if (!security) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), security.error().message.c_str());
    return 2;
  }
  options.security = security.value();
  setUpLogging(name, options.log_level);
  return std::nullopt;
}

navigation::Result<navigation::TrackMap> loadMap(const NavigationSettings& navigation) {
  return adapters::loadTrackMap(navigation.track_csv, navigation.tags_csv);
}

}  // namespace monorail::service
