#pragma once
// What every service shares: its configuration file (TOML, checked at start and printed
// once), logging, the DDS participant and waitset with shutdown on SIGINT and SIGTERM, and the
// ServiceStatus heartbeat with its counters.
#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "../nodes/report.hpp"
#include "monorail/adapters/dds/endpoints.hpp"
#include "monorail/adapters/dds/listener.hpp"
#include "monorail/adapters/dds/waitset.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_navigator_config.hpp"

namespace monorail::service {

/// The parsed file (toml++), kept out of this header: toml++ is a heavy header.
struct TomlDocument;

/// Reads one section of the configuration, and fails on keys it was not asked for.
class Section {
 public:
  Section(std::shared_ptr<const TomlDocument> document, std::string name)
      : document_(std::move(document)), name_(std::move(name)) {}
  double number(const std::string& key, double fallback, double min, double max);
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  std::string text(const std::string& key, const std::string& fallback);
  bool flag(const std::string& key, bool fallback);
  using Matrix3 = std::array<std::array<double, 3>, 3>;
  /// Three rows of three numbers, [[a, b, c], [d, e, f], [g, h, i]].
  Matrix3 matrix3(const std::string& key, const Matrix3& fallback);
  /// The first problem: a wrong type, a value out of range or a key not known.
  navigation::Result<navigation::Success> finish() const;

 private:
  /// The key's value: nullopt when the key is absent, an empty inner value when it has
  /// another type.
  template <typename T>
  std::optional<std::optional<T>> value(const std::string& key);
  std::shared_ptr<const TomlDocument> document_;
  std::string name_;
  std::set<std::string> known_;
  std::optional<std::string> error_;
};

class Config;
std::uint64_t navigationFingerprint(const Config& config);

class Config {
 public:
  static navigation::Result<Config> load(const std::string& path);
  Section section(const std::string& name) const;
  /// A path in the file, relative to the file's folder.
  std::string resolve(const std::string& path) const;
  std::string text() const;
  const std::string& path() const { return path_; }

 private:
  friend std::uint64_t navigationFingerprint(const Config& config);
  std::string path_;
  std::shared_ptr<const TomlDocument> document_;
};

struct ServiceSettings {
  std::string crane_id;
  int domain_id = 0;
  std::string dds_config;  ///< URI or file; empty: CYCLONEDDS_URI
  std::string log_level = "info";
};
navigation::Result<ServiceSettings> readServiceSettings(const Config& config);

/// The [security] section: DDS Security's credentials, paths relative to the file
/// (deploy/security/make-pki writes one per identity). Nothing when the section is absent or
/// `enabled` is false; every file named when it is true.
navigation::Result<std::optional<dds::SecurityFiles>> readSecuritySettings(const Config& config);

/// The [navigation] section: the map files, the stand and the navigation's settings.
struct NavigationSettings {
  std::string track_csv;
  std::string tags_csv;
  navigation::TrackNavigatorConfig navigator;
};
/// With the [imu] section, the IMU's datasheet: `grade` (paper-fog, the default, or
/// tactical-mems) picks a unit, and each field given replaces its figure.
navigation::Result<NavigationSettings> readNavigationSettings(const Config& config);
/// What the navigation's state depends on, as one number a checkpoint carries: the sections
/// [navigation], [imu], [drive], [sins] and [fusion] as values (comments, spacing and the
/// order of keys aside), without the keys that do not shape the state (the files' paths, the
/// checkpoints' own, wall-clock timeouts), and the track's and tags' files byte for byte.
std::uint64_t navigationFingerprint(const Config& config);
/// The coning and sculling compensation by its name in a configuration or on a command line.
navigation::Result<navigation::TrackNavigatorConfig::Compensation> compensationNamed(
    const std::string& name);

/// Counters and state reported on ServiceStatus.
class Status : public nodes::Report {
 public:
  /// Whether the heartbeat is published: a secure recorder's permissions let it write nothing.
  enum class Heartbeat { kPublished, kCountedOnly };
  Status(const dds::Participant& participant, std::string service, std::string crane_id,
         Heartbeat heartbeat = Heartbeat::kPublished);
  std::uint64_t bytes_out = 0;  ///< monorail-record: bytes written to the capture
  dds::StatusCounts wire;       ///< the readers' statuses, summed
  /// Writes one sample and counts it; one not written is counted lost, and logged.
  template <typename T>
  void send(dds::Writer<T>& writer, const T& sample) {
    if (const std::string failed = writer.write(sample); !failed.empty()) return lost(1, failed);
    ++samples_out;
  }
  void setState(monorail_ServiceState state);
  /// Publishes the heartbeat once a second of wall time, and at once after a change of state
  /// (degraded included).
  void beat();
  /// The counters, into the log: the last word of a service that stops.
  void logTotals() const;

 private:
  void publish();
  std::optional<dds::Writer<monorail_ServiceStatus>> writer_;
  std::string service_;
  std::string crane_id_;
  monorail_ServiceState state_ = monorail_SERVICE_STARTING;
  bool published_degraded_ = false;
  std::chrono::steady_clock::time_point last_beat_{};
};

/// Starts `slot`'s listener on `reader`: its callback holds `guard` while it calls `on_data`,
/// and a failure becomes `status`'s last error, naming `what` the reader takes.
void listenGuarded(std::optional<dds::DataListener>& slot, dds_entity_t reader, std::mutex& guard,
                   Status& status, const std::string& what, std::function<void()> on_data);

/// The loop of a service: waits on its readers, calls `on_wake` with what woke it (empty on a
/// timeout) until a shutdown signal, beating the heartbeat on the way. It holds `guard` while it
/// works, as the service's dds::DataListener callbacks do, so that the node and the status see
/// one thread at a time.
/// After each turn, and once more at the end, `unguarded` runs without the guard (what may wait
/// on the readers).
template <typename OnWake, typename Unguarded>
void runLoop(dds::WaitSet& waitset, Status& status, std::mutex& guard, OnWake&& on_wake,
             Unguarded&& unguarded) {
  {
    const std::lock_guard lock(guard);
    status.setState(monorail_SERVICE_RUNNING);
  }
  while (!waitset.stopping()) {
    const std::vector<dds_entity_t> woken = waitset.wait(DDS_MSECS(100));
    {
      const std::lock_guard lock(guard);
      on_wake(woken);
      status.beat();
    }
    unguarded();
  }
  unguarded();
  const std::lock_guard lock(guard);
  status.setState(monorail_SERVICE_STOPPING);
  status.logTotals();
}

/// A few seconds for `writer`'s readers to be matched, for a source that starts at once (a
/// file): what is written before is lost to them.
template <typename T>
void waitForReaders(const dds::Writer<T>& writer, const dds::WaitSet& stopping) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (writer.matchedReaders() == 0 && !stopping.stopping() &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Waits until `until` or a shutdown signal, the heartbeat going on meanwhile: a device's
/// acquisition backing off between tries to reach it.
inline void waitBeating(std::chrono::steady_clock::time_point until, const dds::WaitSet& stopping,
                        Status& status) {
  while (!stopping.stopping() && std::chrono::steady_clock::now() < until) {
    status.beat();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void setUpLogging(const std::string& service, const std::string& level);

}  // namespace monorail::service
