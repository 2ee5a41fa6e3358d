#include "startup.hpp"

#include <cstdlib>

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

}  // namespace

Startup::Startup(std::string name, const std::string& description)
    : name_(std::move(name)), app_(name_ + ": " + description) {
  app_.add_option("--config", config_path_, "configuration file (TOML)")->required();
  app_.add_option("--crane", crane_id_, "crane id, instead of the file's service.crane_id");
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

void addBusOptions(CLI::App& app, BusOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-config", options.dds_config,
                 "Cyclone configuration (file: URI or XML); default CYCLONEDDS_URI");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
}

std::optional<int> startTool(CLI::App& app, int argc, char** argv, const std::string& name,
                             const BusOptions& options) {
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
  setUpLogging(name, options.log_level);
  return std::nullopt;
}

navigation::Result<navigation::TrackMap> loadMap(const NavigationSettings& navigation) {
  return adapters::loadTrackMap(navigation.track_csv, navigation.tags_csv);
}

}  // namespace monorail::service
