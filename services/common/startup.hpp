#pragma once
// The start of every service's main: SIGINT and SIGTERM caught before any thread starts, the
// command line (--config, --crane, --security, and the service's own options), the
// configuration and the DDS Security credentials checked, logging set up, and the run with its
// DDS errors turned into an exit code. Exit codes: 0 stopped cleanly, 1 a DDS failure, 2 bad
// command line, configuration or credentials (also when they expire while it runs).
#include <CLI/CLI.hpp>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "service.hpp"

namespace monorail::service {

/// A participant's DDS Security credentials, checked, and when the first of them expires.
struct Credentials {
  dds::SecurityFiles files;
  std::time_t expires = 0;
  std::string expiring;  ///< the file that expires first
};

/// The credentials of `security_file`'s [security] section (which must turn security on), or
/// else of `config`'s (none without either), checked at the wall clock's now for `domain`: an
/// error that names the file and the reason when a key is bad, a file is missing, expired,
/// tampered with, not signed by its CA, or grants nothing on the domain.
navigation::Result<std::optional<Credentials>> loadSecurity(const std::string& security_file,
                                                            const Config* config, int domain);

/// The files of the credentials, for the participant.
std::optional<dds::SecurityFiles> filesOf(const std::optional<Credentials>& credentials);

/// Logs the identity the process joins with; warns 30 days before its credentials expire (at
/// once when that is past), and stops the process when they expire, as a SIGTERM would, with
/// a message that says so: Cyclone would otherwise drop the participant without a word and
/// leave the process running deaf and mute. A restart then refuses with exit code 2, naming
/// the file.
class ExpiryWatch {
 public:
  explicit ExpiryWatch(const std::optional<Credentials>& credentials);
  ~ExpiryWatch();
  ExpiryWatch(const ExpiryWatch&) = delete;
  ExpiryWatch& operator=(const ExpiryWatch&) = delete;
  bool expired() const { return expired_.load(); }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::atomic<bool> expired_{false};
  std::thread thread_;
};

/// The surveyed track of [navigation].
navigation::Result<navigation::TrackMap> loadMap(const NavigationSettings& navigation);

class Startup {
 public:
  Startup(std::string name, const std::string& description);

  /// Add the service's own options before start().
  CLI::App& app() { return app_; }
  /// Parses, loads the configuration and its [service] section, and sets up logging. False
  /// when the service is to end at once, with exitCode().
  bool start(int argc, char** argv);
  int exitCode() const { return exit_code_; }
  /// A problem found after start(): printed with the configuration's path; exit code 2.
  int fail(const std::string& message) const;
  /// Logs the configuration, once.
  void announce() const;

  const std::string& name() const { return name_; }
  const Config& config() const { return *config_; }
  const ServiceSettings& settings() const { return settings_; }
  dds::ShutdownSignals& signals() { return signals_; }

  /// Runs `body(participant)`; a DDS failure is logged and gives exit code 1, credentials
  /// that expire meanwhile exit code 2.
  template <typename Body>
  int run(Body&& body) {
    ExpiryWatch expiry(security_);
    try {
      dds::Participant participant(settings_.domain_id, settings_.dds_config, filesOf(security_));
      body(participant);
    } catch (const dds::DdsError& e) {
      spdlog::critical("{}", e.what());
      // Cyclone deletes an expired participant at the moment the watch fires: the entities'
      // failure then is the expiry's.
      return expiry.expired() ? 2 : 1;
    }
    if (expiry.expired()) return 2;
    spdlog::info("stopped");
    return 0;
  }

 private:
  dds::ShutdownSignals signals_;  ///< first: before any thread starts
  std::string name_;
  CLI::App app_;
  std::string config_path_;
  std::string crane_id_;
  std::string security_path_;
  std::optional<Config> config_;
  ServiceSettings settings_;
  std::optional<Credentials> security_;
  int exit_code_ = 0;
};

/// The run of a crane's navigation service (SINS, fusion, advisor) after start(): its own
/// settings (`read_settings(config, crane_id)`), [navigation] and the surveyed map, each problem
/// an exit code 2 naming the key; the configuration logged; then a `Service(settings, map,
/// participant)` on the bus, woken on what it attach()es to a waitset, until a shutdown signal.
template <typename Service, typename ReadSettings>
int runNavigationService(Startup& startup, ReadSettings read_settings) {
  auto settings = read_settings(startup.config(), startup.settings().crane_id);
  if (!settings) return startup.fail(settings.error().message);
  auto navigation = readNavigationSettings(startup.config());
  if (!navigation) return startup.fail(navigation.error().message);
  auto map = loadMap(navigation.value());
  if (!map) return startup.fail(map.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    // The waitset first: it outlives the service, whose listener may wake it to the end.
    dds::WaitSet waitset(participant);
    Service service(settings.value(), map.value(), participant);
    service.attach(waitset);
    startup.signals().notify(waitset);
    runLoop(
        waitset, service.status(), service.guard(), [&](const auto&) { service.onWake(); },
        [&] {
          if constexpr (requires { service.drainOutboxes(); }) service.drainOutboxes();
        });
  });
}

/// How a fleet-wide tool without a crane configuration (record, replay) joins the bus.
struct BusOptions {
  int domain = 0;
  std::string dds_config;  ///< file: URI or XML; empty: CYCLONEDDS_URI
  std::string log_level = "info";
  std::string security_file;            ///< a TOML file with a [security] section; empty: plain DDS
  std::optional<Credentials> security;  ///< read from it by startTool
};
void addBusOptions(CLI::App& app, BusOptions& options);

/// Parses the command line of such a tool, takes its credentials and sets up its logging; an
/// exit code when it is to end at once (help, a bad option, bad credentials).
std::optional<int> startTool(CLI::App& app, int argc, char** argv, const std::string& name,
                             BusOptions& options);

}  // namespace monorail::service
