// monorail-replay: puts a capture's samples back on DDS, byte for byte, with their source
// timestamps and their writers' QoS and partitions, paced by their log times (or as fast as the
// readers take them). Disposes and unregisters go out as such, from the writer of the data.
// A damaged capture is replayed as far as it is intact; what was wrong is said with offsets.
// Replayed with the IMU into fresh services, stop targets go in step with the services' poses
// (TargetsInStep), so that the services publish what was recorded.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/capture_channels.hpp"
#include "monorail/adapters/dds/capture_schemas.hpp"
#include "targets_in_step.hpp"

namespace monorail {
namespace {

struct ReplayOptions {
  std::string file;
  double rate = 1.0;
  bool as_fast_as_possible = false;
  std::vector<std::string> topics;  ///< DDS topic names; empty: all
  double start_offset_s = 0;
  bool loop = false;
  double wait_for_readers_s = 5.0;
  int readers = 1;                   ///< each writer waits for this many readers
  bool targets_as_recorded = false;  ///< at their log times, not in step with the poses
  service::BusOptions bus;
};

using Recorded = mcap::Contents;

/// A channel as replay sends it: which topic, which writer, which kind of sample.
struct Route {
  const dds::RawTopic* topic = nullptr;
  dds_entity_t writer = 0;
  dds::SampleKind kind = dds::SampleKind::kData;
};

class Replayer {
 public:
  Replayer(const ReplayOptions& options, const Recorded& recorded, dds::Participant& participant)
      : options_(options), recorded_(recorded), participant_(participant) {}

  /// Topics and writers for every channel selected; an error names the channel.
  navigation::Result<navigation::Success> setUp() {
    for (const auto& [id, channel] : recorded_.channels) {
      const std::string topic = dds::ddsTopicOf(channel);
      if (!options_.topics.empty() && std::find(options_.topics.begin(), options_.topics.end(),
                                                topic) == options_.topics.end()) {
        continue;
      }
      const auto schema = recorded_.schemas.find(channel.schema_id);
      if (schema == recorded_.schemas.end() || channel.message_encoding != "cdr") {
        return navigation::Error{"channel " + std::to_string(id) + " '" + channel.topic +
                                 "': not CDR with a schema, so not a DDS sample"};
      }
      auto kind = dds::sampleKindOf(channel);
      if (!kind)
        return navigation::Error{"channel '" + channel.topic + "': " + kind.error().message};
      // A dispose or unregister channel's schema may be the key holder: the writer is the
      // data's, of the type the key holder holds the key of.
      auto writer = writerFor(topic, dds::ddsTypeOfSchema(schema->second.name), channel.metadata);
      if (!writer)
        return navigation::Error{"channel '" + channel.topic + "': " + writer.error().message};
      routes_[id] = {topics_.at(topic).get(), writer.value(), kind.value()};
    }
    if (routes_.empty()) return navigation::Error{"no channel of the capture is selected"};
    return navigation::Success{};
  }

  /// Waits until every writer has `readers` readers, at most wait_for_readers_s.
  void waitForReaders(dds::WaitSet& waitset) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(options_.wait_for_readers_s);
    for (;;) {
      std::vector<std::string> alone;
      for (const auto& [key, writer] : writers_) {
        dds_publication_matched_status_t status{};
        dds::check(dds_get_publication_matched_status(writer.handle(), &status), "matched status");
        if (static_cast<int>(status.current_count) < options_.readers) {
          alone.push_back(key.first + " (" + key.second + ")");
        }
      }
      if (alone.empty() || waitset.stopping()) {
        // A writer sees a reader before the reader has seen the writer; what is written in
        // between, a volatile reader never gets. Discovery on one network settles well within
        // this.
        if (!writers_.empty()) waitset.wait(DDS_MSECS(500));
        return;
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        for (const std::string& name : alone) {
          spdlog::warn("fewer than {} readers of {}: replaying anyway", options_.readers, name);
        }
        return;
      }
      waitset.wait(DDS_MSECS(50));
    }
  }

  /// One pass over the capture from the start offset; false when stopped by a signal.
  bool replayOnce(dds::WaitSet& waitset) {
    const auto first =
        std::find_if(recorded_.messages.begin(), recorded_.messages.end(),
                     [&](const mcap::Message& m) { return routes_.contains(m.channel_id); });
    if (first == recorded_.messages.end()) return true;
    const std::uint64_t from =
        first->log_time_ns + static_cast<std::uint64_t>(options_.start_offset_s * 1e9);
    auto started = std::chrono::steady_clock::now();
    for (const mcap::Message& m : recorded_.messages) {
      if (waitset.stopping()) return false;
      if (!routes_.contains(m.channel_id) || m.log_time_ns < from) continue;
      if (in_step_ && in_step_->sentInStep(m)) continue;
      if (!options_.as_fast_as_possible) {
        const auto due = started + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                       static_cast<double>(m.log_time_ns - from) / options_.rate));
        while (!waitset.stopping()) {
          const auto left = due - std::chrono::steady_clock::now();
          if (left <= std::chrono::nanoseconds(0)) break;
          waitset.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
        }
      }
      // The time a target held the IMU back shifts the pace of all that follows.
      if (in_step_)
        started += in_step_->sendDueBefore(
            m, [&](const auto& t) { sendAcked(t); }, waitset);
      send(m);
    }
    return true;
  }

  /// Stop targets in step with the poses of the services replayed into, where the IMU and the
  /// targets are replayed and the poses are not (the services compute them anew).
  void holdTargetsInStep() {
    std::set<std::uint16_t> targets, imu;
    bool poses_replayed = false;
    for (const auto& [id, route] : routes_) {
      const std::string topic = dds::ddsTopicOf(recorded_.channels.at(id));
      if (topic == "StopTarget") targets.insert(id);
      if (topic == "ImuBatch" && route.kind == dds::SampleKind::kData) imu.insert(id);
      poses_replayed = poses_replayed || topic == "FusedPose";
    }
    // From an offset, the batch a target is due before may be left out: at log times then.
    if (targets.empty() || imu.empty() || poses_replayed || options_.start_offset_s > 0) return;
    in_step_ = std::make_unique<TargetsInStep>(recorded_, targets, imu, participant_);
    spdlog::info(
        "{} stop target samples go in step with the services' poses, as the recorded "
        "advice took them",
        in_step_->held());
  }

  /// Waits until the readers have acknowledged everything sent, at most 10 s.
  void drain() {
    for (const auto& [key, writer] : writers_) {
      if (dds_wait_for_acks(writer.handle(), DDS_SECS(10)) < 0) {
        spdlog::warn("{}: not every reader acknowledged within 10 s", key.first);
      }
    }
  }

  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }

 private:
  bool send(const mcap::Message& m) {
    const Route& route = routes_.at(m.channel_id);
    const std::string failed = route.topic->forward(route.writer, m.data, route.kind,
                                                    static_cast<std::int64_t>(m.publish_time_ns));
    if (failed.empty()) {
      ++sent_;
      return true;
    }
    if (++failed_ <= 10)
      spdlog::error("message {} of channel {}: {}", m.sequence, m.channel_id, failed);
    return false;
  }
  void sendAcked(const mcap::Message& m) {
    if (send(m) && dds_wait_for_acks(routes_.at(m.channel_id).writer, DDS_SECS(5)) < 0) {
      spdlog::warn("message {} of channel {}: not every reader acknowledged it within 5 s",
                   m.sequence, m.channel_id);
    }
  }

  navigation::Result<dds_entity_t> writerFor(const std::string& topic, const std::string& type,
                                             const std::map<std::string, std::string>& metadata) {
    const std::string partition = metadata.contains("partition") ? metadata.at("partition") : "";
    const auto key = std::make_pair(topic, partition);
    if (const auto it = writers_.find(key); it != writers_.end()) return it->second.handle();
    auto qos = dds::qosFromMetadata(metadata);
    if (!qos) return qos.error();
    if (!topics_.contains(topic)) {
      const int keys = dds::keyStringsOf(type);
      if (keys == 0) spdlog::warn("type {} is not the project's: replayed without a key", type);
      topics_[topic] = std::make_unique<dds::RawTopic>(participant_, topic, type, keys, nullptr);
    }
    dds::Entity writer(
        dds::check(dds_create_writer(participant_.handle(), topics_[topic]->handle(),
                                     qos.value().get(), nullptr),
                   "creating the replay writer of " + topic + " in partition '" + partition + "'"));
    const dds_entity_t handle = writer.handle();
    writers_.emplace(key, std::move(writer));
    return handle;
  }

  const ReplayOptions& options_;
  const Recorded& recorded_;
  dds::Participant& participant_;
  std::map<std::string, std::unique_ptr<dds::RawTopic>> topics_;
  std::map<std::pair<std::string, std::string>, dds::Entity> writers_;
  std::map<std::uint16_t, Route> routes_;
  std::unique_ptr<TargetsInStep> in_step_;
  std::uint64_t sent_ = 0, failed_ = 0;
};

int replay(const ReplayOptions& options, dds::ShutdownSignals& signals) {
  auto recorded = mcap::readAll(options.file);
  if (!recorded) {
    std::fprintf(stderr, "monorail-replay: %s\n", recorded.error().message.c_str());
    return 2;
  }
  const auto& summary = recorded.value().summary;
  if (!summary.problems.empty()) {
    std::fprintf(stderr, "monorail-replay: %s",
                 mcap::describe(options.file, summary.problems).c_str());
    spdlog::warn("{}: replaying the {} messages of its {} intact chunks ({} damaged, left out)",
                 options.file, summary.messages, summary.chunks, summary.chunks_skipped);
  }
  service::ExpiryWatch expiry(options.bus.security);
  dds::Participant participant(options.bus.domain, options.bus.dds_config,
                               service::filesOf(options.bus.security));
  Replayer replayer(options, recorded.value(), participant);
  if (auto ready = replayer.setUp(); !ready) {
    std::fprintf(stderr, "monorail-replay: %s: %s\n", options.file.c_str(),
                 ready.error().message.c_str());
    return 2;
  }
  if (!options.targets_as_recorded) replayer.holdTargetsInStep();
  dds::WaitSet waitset(participant);
  signals.notify(waitset);
  replayer.waitForReaders(waitset);
  const auto started = std::chrono::steady_clock::now();
  while (replayer.replayOnce(waitset) && options.loop) {
  }
  replayer.drain();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  spdlog::info("replayed {} samples in {:.3f} s ({} failed)", replayer.sent(), seconds,
               replayer.failed());
  if (replayer.failed() != 0) return 1;
  return expiry.expired() ? 2 : 0;
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  dds::ShutdownSignals signals;  // first: before any thread starts
  ReplayOptions options;
  CLI::App app("monorail-replay: publishes a capture's samples again, as recorded");
  app.add_option("file", options.file, "capture file (.mcap)")->required();
  auto* rate =
      app.add_option("--rate", options.rate, "times recorded speed")->check(CLI::PositiveNumber);
  auto* fast = app.add_flag("--as-fast-as-possible", options.as_fast_as_possible,
                            "no pacing: as fast as the readers take them");
  rate->excludes(fast);
  app.add_option("--topics", options.topics, "DDS topics to replay, comma separated")
      ->delimiter(',');
  app.add_option("--start-offset", options.start_offset_s, "skip this much of the capture, s")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--loop", options.loop, "start again at the end, until a signal");
  app.add_option("--wait-for-readers", options.wait_for_readers_s,
                 "wait this long for every writer to meet a reader, s")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--readers", options.readers, "readers each writer waits for (default 1)")
      ->check(CLI::Range(1, 100));
  app.add_flag("--targets-as-recorded", options.targets_as_recorded,
               "stop targets at their log times, not in step with the services' poses");
  service::addBusOptions(app, options.bus);
  if (auto done = service::startTool(app, argc, argv, "monorail-replay", options.bus)) return *done;
  try {
    return replay(options, signals);
  } catch (const dds::DdsError& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
