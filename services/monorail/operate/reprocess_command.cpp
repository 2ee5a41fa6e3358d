// monorail reprocess: runs one crane's SINS, fusion and stop advisor (the services' own nodes)
// offline on a capture's inputs, and compares what they compute with what the services
// published. The nodes depend only on their inputs and the inputs' timestamps, so on a sound
// capture the two agree bit for bit; a difference is a change of the numerics, or an input
// the services saw in another order than recorded.
//
// The SINS may have missed the first batches the recorder received (its reader matched the
// IMU's writer later, at start-up): reprocessing starts at the batch where the recorded SINS
// run started, whose id is the time of its first sample. A capture started after that batch
// (mid-run) starts from its first checkpoint that both the SINS and the fusion took (after
// the same update), and is compared from there; the stop advisor, which keeps no checkpoint,
// is then not compared.
//
// Order of the inputs, as the services see them: the IMU batches in the order received; a tag
// read before the first batch that reaches its time (the fusion takes reads at the first
// update at or after their time); a stop target between the two poses it came between at the
// recorder, or, where the recorded advice shows it, at the pose at which the advice changed
// target (the advisor's own order of the two, which a loaded machine can make differ from the
// recorder's). Advisories of standing still for want of poses (STOP_NO_POSE) come from the
// advisor's wall clock, not from the inputs: they are left out of the comparison.
#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "../common/node_settings.hpp"
#include "commands.hpp"
#include "monorail/adapters/dds/capture_channels.hpp"
#include "monorail/adapters/dds/capture_schemas.hpp"
#include "monorail/adapters/dds/capture_targets.hpp"
#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/adapters/track_files.hpp"

namespace monorail::tool {

namespace {

const char* const kInputs[] = {"ImuBatch", "RfidRead", "DriveState", "StopTarget"};
const char* const kOutputs[] = {"NavState", "NavCorrection", "FusedPose", "RailFix",
                                "StopAdvisory"};

/// A folder of its own under the temporary directory, removed with everything in it.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "monorail-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

bool isOneOf(const std::string& name, std::span<const char* const> names) {
  return std::any_of(names.begin(), names.end(), [&](const char* n) { return name == n; });
}

/// A reprocessed output: its CDR, and the log time of the input it came from.
struct Output {
  std::vector<std::uint8_t> cdr;
  std::uint64_t log_time_ns = 0;
};

struct Settings {
  std::string crane_id;
  std::uint64_t fingerprint = 0;  ///< of the configuration, which the checkpoints must match
  service::SinsSettings sins;
  nodes::FusionNodeSettings fusion;
  service::AdvisorSettings advisor;
  navigation::TrackMap map;
};

navigation::Result<Settings> loadSettings(const std::string& config_path,
                                          const std::string& crane_id) {
  auto config = service::Config::load(config_path);
  if (!config) return config.error();
  auto service = service::readServiceSettings(config.value());
  if (!service) return service.error();
  const std::string crane = crane_id.empty() ? service.value().crane_id : crane_id;
  auto sins = service::readSinsSettings(config.value(), crane);
  if (!sins) return sins.error();
  auto fusion = service::readFusionSettings(config.value(), crane);
  if (!fusion) return fusion.error();
  auto advisor = service::readAdvisorSettings(config.value(), crane);
  if (!advisor) return advisor.error();
  auto navigation = service::readNavigationSettings(config.value());
  if (!navigation) return navigation.error();
  auto map = adapters::loadTrackMap(navigation.value().track_csv, navigation.value().tags_csv);
  if (!map) return map.error();
  return Settings{crane,           service::navigationFingerprint(config.value()),
                  sins.value(),    fusion.value().node,
                  advisor.value(), std::move(map).value()};
}

/// The configuration a capture carries (monorail-record --attach CRANE/crane.toml=...): the
/// attachments of that crane, written into `folder`; the configuration's path there.
navigation::Result<std::string> attachedConfig(const mcap::Contents& capture,
                                               const std::string& crane_id,
                                               const std::filesystem::path& folder) {
  std::string crane = crane_id;
  if (crane.empty()) {
    for (const mcap::Attachment& a : capture.attachments) {
      if (!a.name.ends_with("/crane.toml")) continue;
      if (!crane.empty() && a.name != crane + "/crane.toml") {
        return navigation::Error{
            "the capture carries the configurations of several cranes: give --crane"};
      }
      crane = a.name.substr(0, a.name.size() - std::string("/crane.toml").size());
    }
  }
  if (crane.empty()) {
    return navigation::Error{
        "no --config, and the capture carries no CRANE/crane.toml (monorail-record "
        "--attach)"};
  }
  bool found = false;
  for (const mcap::Attachment& a : capture.attachments) {
    if (!a.name.starts_with(crane + "/")) continue;
    const std::string file = a.name.substr(crane.size() + 1);
    if (file.empty() || file.find('/') != std::string::npos || file == "..") {
      return navigation::Error{"attachment '" + a.name + "': not a plain file name"};
    }
    std::ofstream(folder / file, std::ios::binary) << a.data;
    found = found || file == "crane.toml";
  }
  if (!found) return navigation::Error{"the capture carries no " + crane + "/crane.toml"};
  return (folder / "crane.toml").string();
}

/// The crane's channels of a capture, by role.
struct Channels {
  std::map<std::uint16_t, std::string> inputs;  ///< id: DDS topic
  std::map<std::uint16_t, dds::SampleKind> kinds;
  std::map<std::uint16_t, std::string> outputs;                ///< data only
  std::map<std::string, const mcap::Channel*> output_channel;  ///< topic: its channel
};

Channels classify(const mcap::Contents& capture, const std::string& crane) {
  Channels channels;
  for (const auto& [id, channel] : capture.channels) {
    if (dds::partitionOf(channel) != crane) continue;
    const std::string topic = dds::ddsTopicOf(channel);
    const auto kind = dds::sampleKindOf(channel);
    if (!kind) continue;
    if (isOneOf(topic, kInputs)) {
      channels.inputs[id] = topic;
      channels.kinds[id] = kind.value();
    } else if (isOneOf(topic, kOutputs) && kind.value() == dds::SampleKind::kData) {
      channels.outputs[id] = topic;
      channels.output_channel[topic] = &channel;
    }
  }
  return channels;
}

/// Runs the three nodes of one crane as the services do, with the fusion answering the SINS
/// directly.
class Chain {
 public:
  explicit Chain(const Settings& settings)
      : sins_(
            settings.sins.node, settings.map, sins_report_,
            [this](const monorail_NavState& s) { onState(s); },
            [this](std::uint64_t sequence) { answer(sequence); }),
        fusion_(settings.fusion, settings.map, fusion_report_,
                {[this](const monorail_NavCorrection& c) {
                   record("NavCorrection", dds::encode(c));
                   pending_correction_ = c;
                 },
                 [this](const monorail_FusedPose& p) { onPose(p); },
                 [this](const monorail_RailFix& f) { record("RailFix", dds::encode(f)); }}),
        advisor_(
            settings.advisor.node, settings.map, advisor_report_,
            [this](const monorail_StopAdvisory& a) { record("StopAdvisory", dds::encode(a)); }) {}

  /// Takes up a checkpoint pair of the SINS and the fusion; the reads and batches before it
  /// are then skipped as seen.
  navigation::Result<navigation::Success> restore(const nodes::Checkpoint& sins,
                                                  const nodes::Checkpoint& fusion) {
    if (auto restored = sins_.restore(sins); !restored) return restored;
    return fusion_.restore(fusion);
  }
  void setReads(std::vector<dds::Decoded<monorail_RfidRead>> reads) { reads_ = std::move(reads); }
  void setDrive(std::vector<dds::Decoded<monorail_DriveState>> drive) { drive_ = std::move(drive); }
  void setTargets(std::vector<dds::TimedTarget> targets) { targets_ = std::move(targets); }

  void onBatch(const monorail_ImuBatch& batch, std::uint64_t log_time_ns) {
    log_time_ns_ = log_time_ns;
    while (next_read_ < reads_.size() && reads_[next_read_]->t_ns <= batch.sensor_t_ns) {
      fusion_.onRead(*reads_[next_read_++]);
    }
    while (next_drive_ < drive_.size() && drive_[next_drive_]->t_ns <= batch.sensor_t_ns) {
      fusion_.onDrive(*drive_[next_drive_++]);
    }
    sins_.onBatch(batch);
  }

  const std::map<std::string, std::vector<Output>>& outputs() const { return outputs_; }
  std::uint64_t rejected() const {
    return sins_report_.samples_rejected + fusion_report_.samples_rejected +
           advisor_report_.samples_rejected;
  }

 private:
  void record(const std::string& topic, std::vector<std::uint8_t> cdr) {
    outputs_[topic].push_back({std::move(cdr), log_time_ns_});
  }
  void onState(const monorail_NavState& state) {
    record("NavState", dds::encode(state));
    fusion_.onState(state);
  }
  void answer(std::uint64_t sequence) {
    if (!pending_correction_) return;
    static_cast<void>(sins_.takeCorrection(*pending_correction_, sequence));
    pending_correction_.reset();
  }
  void onPose(const monorail_FusedPose& pose) {
    record("FusedPose", dds::encode(pose));
    // The targets that reached the advisor before this pose: after the pose received before.
    while (next_target_ < targets_.size() && targets_[next_target_].dueAt(pose.t_ns)) {
      applyTarget(targets_[next_target_++]);
    }
    advisor_.onPose(pose);
  }
  void applyTarget(const dds::TimedTarget& target) {
    if (target.kind == dds::SampleKind::kData) {
      auto decoded = dds::decode<monorail_StopTarget>(target.message->data);
      if (!decoded) return advisor_report_.rejected(decoded.error().message);
      return advisor_.onTarget(*decoded.value(), true, true);
    }
    // A dispose or unregister: the key only, as the advisor's reader would hand it over.
    const auto key = dds::leadingStrings(target.message->data, 2);
    if (!key)
      return advisor_report_.rejected("StopTarget " + std::string(dds::toString(target.kind)) +
                                      ": not a key of crane and target id");
    monorail_StopTarget ended{};
    std::snprintf(ended.crane_id, sizeof ended.crane_id, "%s", (*key)[0].c_str());
    std::snprintf(ended.target_id, sizeof ended.target_id, "%s", (*key)[1].c_str());
    advisor_.onTarget(ended, false, false);
  }

  nodes::Report sins_report_, fusion_report_, advisor_report_;
  nodes::SinsNode sins_;
  nodes::FusionNode fusion_;
  nodes::AdvisorNode advisor_;
  std::optional<monorail_NavCorrection> pending_correction_;
  std::vector<dds::Decoded<monorail_RfidRead>> reads_;
  std::size_t next_read_ = 0;
  std::vector<dds::Decoded<monorail_DriveState>> drive_;
  std::size_t next_drive_ = 0;
  std::vector<dds::TimedTarget> targets_;
  std::size_t next_target_ = 0;
  std::uint64_t log_time_ns_ = 0;
  std::map<std::string, std::vector<Output>> outputs_;
};

/// Where reprocessing starts: at the SINS's run's first batch, or at a checkpoint pair.
struct Start {
  std::optional<std::uint64_t> first_run_id;
  std::optional<std::pair<nodes::Checkpoint, nodes::Checkpoint>> checkpoints;  ///< SINS, fusion
};

bool isNoPose(const std::vector<std::uint8_t>& cdr) {
  auto advisory = dds::decode<monorail_StopAdvisory>(cdr);
  return advisory && advisory.value()->phase == monorail_STOP_NO_POSE;
}

/// Whether a recorded output came after the checkpoint reprocessing started from: a state,
/// correction or pose by its update's number, a fix by the update that judged it.
bool afterCheckpoint(const std::string& topic, const mcap::Message& m, const Start& start) {
  if (!start.checkpoints) return true;
  const nodes::Checkpoint& at = start.checkpoints->first;
  const auto later = [&](std::uint64_t run, std::uint64_t sequence) {
    return run != at.run_id || sequence > at.sequence;
  };
  if (topic == "NavState") {
    auto s = dds::decode<monorail_NavState>(m.data);
    return s && later(s.value()->run_id, s.value()->sequence_number);
  }
  if (topic == "NavCorrection") {
    auto c = dds::decode<monorail_NavCorrection>(m.data);
    return c && later(c.value()->run_id, c.value()->sequence_number);
  }
  if (topic == "FusedPose") {
    auto p = dds::decode<monorail_FusedPose>(m.data);
    return p && later(p.value()->run_id, p.value()->sequence_number);
  }
  auto f = dds::decode<monorail_RailFix>(m.data);
  return f && f.value()->applied_t_ns > at.t_ns;
}

/// The recorded outputs of the crane, by topic, in the order received; from a checkpoint,
/// those after it, and no advisories (the advisor starts afresh there).
std::map<std::string, std::vector<const mcap::Message*>> recordedOutputs(
    const mcap::Contents& capture, const Channels& channels, const Start& start) {
  std::map<std::string, std::vector<const mcap::Message*>> recorded;
  for (const mcap::Message& m : capture.messages) {
    const auto it = channels.outputs.find(m.channel_id);
    if (it == channels.outputs.end()) continue;
    if (it->second == "StopAdvisory" && (isNoPose(m.data) || start.checkpoints)) continue;
    if (!afterCheckpoint(it->second, m, start)) continue;
    recorded[it->second].push_back(&m);
  }
  return recorded;
}

/// Prints, per topic, how many outputs agree byte for byte; returns whether all do.
bool compare(const std::map<std::string, std::vector<const mcap::Message*>>& recorded,
             const std::map<std::string, std::vector<Output>>& reprocessed, const Start& start) {
  bool same = true;
  for (const char* topic : kOutputs) {
    if (start.checkpoints && std::string(topic) == "StopAdvisory") {
      std::printf("%-14s not compared: the advisor keeps no checkpoint\n", topic);
      continue;
    }
    const auto r = recorded.find(topic);
    const auto p = reprocessed.find(topic);
    const std::size_t n_recorded = r == recorded.end() ? 0 : r->second.size();
    const std::size_t n_reprocessed = p == reprocessed.end() ? 0 : p->second.size();
    std::size_t equal = 0;
    std::optional<std::size_t> first_difference;
    for (std::size_t i = 0; i < std::min(n_recorded, n_reprocessed); ++i) {
      if (r->second[i]->data == p->second[i].cdr) {
        ++equal;
      } else if (!first_difference) {
        first_difference = i;
      }
    }
    const bool topic_same = equal == n_recorded && n_recorded == n_reprocessed;
    same = same && topic_same;
    std::printf("%-14s recorded %7zu  reprocessed %7zu  identical %7zu", topic, n_recorded,
                n_reprocessed, equal);
    if (first_difference) {
      std::printf("  first difference at #%zu (recorded log time %llu ns)", *first_difference,
                  static_cast<unsigned long long>(r->second[*first_difference]->log_time_ns));
    }
    std::printf("%s\n", topic_same ? "" : "  DIFFERENT");
  }
  return same;
}

/// The schema an input channel is written with: the recorded one, but for a dispose or
/// unregister recorded with the whole type's (before key holders), which decodes none of its
/// messages: the key holder then.
navigation::Result<dds::ChannelSchema> inputSchema(const mcap::Schema& recorded,
                                                   const std::string& topic, dds::SampleKind kind) {
  if (dds::schemaFitsKind(recorded.name, kind))
    return dds::ChannelSchema{recorded.name, recorded.data};
  const dds::TopicInfo* info = dds::projectTopicNamed(topic);
  if (info == nullptr)
    return navigation::Error{"'" + topic + "' is not one of the project's topics"};
  return dds::channelSchemaOf(*info, kind);
}

/// The capture's inputs of the crane and the reprocessed outputs, with the recorded channels'
/// metadata where there were any, and the crane's attachments.
navigation::Result<navigation::Success> writeOutput(
    const std::string& path, const mcap::Contents& capture, const Channels& channels,
    const std::string& crane, const std::map<std::string, std::vector<Output>>& outputs) {
  mcap::WriterOptions options;
  options.sync_chunks = false;
  auto opened = mcap::Writer::open(path, options);
  if (!opened) return opened.error();
  mcap::Writer& writer = *opened.value();
  std::map<std::string, std::uint16_t> schemas;
  const auto schemaOf = [&](const std::string& type,
                            const std::string& idl) -> navigation::Result<std::uint16_t> {
    if (const auto it = schemas.find(type); it != schemas.end()) return it->second;
    auto id = writer.addSchema(type, "omgidl", idl);
    if (id) schemas[type] = id.value();
    return id;
  };
  for (const mcap::Attachment& a : capture.attachments) {
    if (!a.name.starts_with(crane + "/")) continue;
    if (auto attached = writer.addAttachment(a); !attached) return attached;
  }
  std::map<std::uint16_t, std::uint16_t> input_channels;  // recorded id: written id
  for (const auto& [id, topic] : channels.inputs) {
    const mcap::Channel& channel = capture.channels.at(id);
    auto schema = inputSchema(capture.schemas.at(channel.schema_id), topic, channels.kinds.at(id));
    if (!schema) return schema.error();
    auto schema_id = schemaOf(schema.value().name, schema.value().idl);
    if (!schema_id) return schema_id.error();
    auto written = writer.addChannel(schema_id.value(), channel.topic, "cdr", channel.metadata);
    if (!written) return written.error();
    input_channels[id] = written.value();
  }
  // Every message in log-time order, as a recorder writes them, so that a copy cut short holds
  // the outputs of the inputs it holds; at one time an input before the outputs it caused.
  struct Pending {
    std::uint64_t log_time_ns;
    std::uint64_t publish_time_ns;
    std::uint16_t channel;
    const std::vector<std::uint8_t>* data;
  };
  std::vector<Pending> pending;
  for (const mcap::Message& m : capture.messages) {
    const auto it = input_channels.find(m.channel_id);
    if (it != input_channels.end()) {
      pending.push_back({m.log_time_ns, m.publish_time_ns, it->second, &m.data});
    }
  }
  for (const auto& [topic, messages] : outputs) {
    std::map<std::string, std::string> metadata;
    if (const auto c = channels.output_channel.find(topic); c != channels.output_channel.end()) {
      metadata = c->second->metadata;
    } else {
      metadata["dds_topic"] = topic;
      metadata["partition"] = crane;
      metadata["monorail.sample"] = "data";
    }
    metadata["monorail.reprocessed"] = "true";
    auto schema = dds::channelSchemaOf(*dds::projectTopicNamed(topic), dds::SampleKind::kData);
    if (!schema) return schema.error();
    auto schema_id = schemaOf(schema.value().name, schema.value().idl);
    if (!schema_id) return schema_id.error();
    auto channel = writer.addChannel(schema_id.value(), topic, "cdr", metadata);
    if (!channel) return channel.error();
    for (const Output& o : messages) {
      pending.push_back({o.log_time_ns, o.log_time_ns, channel.value(), &o.cdr});
    }
  }
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  for (const Pending& p : pending) {
    if (auto w = writer.write(p.channel, p.log_time_ns, p.publish_time_ns, *p.data); !w)
      return w.error();
  }
  return writer.finish();
}

/// Says what is wrong with the first ten input messages that do not decode; counts them all.
class BadInputs {
 public:
  void note(const std::string& topic, const mcap::Message& m, const navigation::Error& e) {
    if (++count_ > kSaid) return;
    std::fprintf(stderr, "monorail reprocess: %s message %u (log time %llu ns): %s\n",
                 topic.c_str(), m.sequence, static_cast<unsigned long long>(m.log_time_ns),
                 e.message.c_str());
  }
  std::uint64_t count() const { return count_; }

 private:
  static constexpr std::uint64_t kSaid = 10;
  std::uint64_t count_ = 0;
};

/// Whether the message is a data sample of the crane's input `topic`.
bool isDataInput(const Channels& channels, const mcap::Message& m, const std::string& topic) {
  const auto in = channels.inputs.find(m.channel_id);
  return in != channels.inputs.end() && in->second == topic &&
         channels.kinds.at(m.channel_id) == dds::SampleKind::kData;
}

/// The run id of the first recorded NavState that decodes: the time of the first sample of
/// the recorded SINS run, where reprocessing starts.
std::optional<std::uint64_t> firstRunId(const mcap::Contents& capture, const Channels& channels) {
  for (const mcap::Message& m : capture.messages) {
    const auto out = channels.outputs.find(m.channel_id);
    if (out == channels.outputs.end() || out->second != "NavState") continue;
    if (auto state = dds::decode<monorail_NavState>(m.data)) return state.value()->run_id;
  }
  return std::nullopt;
}

/// The crane's recorded samples of an input topic (tag reads, the drive), in the order
/// received.
template <typename T>
std::vector<dds::Decoded<T>> recordedInputs(const mcap::Contents& capture, const Channels& channels,
                                            const char* topic, BadInputs& bad) {
  std::vector<dds::Decoded<T>> samples;
  for (const mcap::Message& m : capture.messages) {
    if (!isDataInput(channels, m, topic)) continue;
    auto sample = dds::decode<T>(m.data);
    if (sample)
      samples.push_back(std::move(sample).value());
    else
      bad.note(topic, m, sample.error());
  }
  return samples;
}

/// Whether a recorded batch of the crane holds the sample the SINS's run started with.
bool holdsRunStart(const mcap::Contents& capture, const Channels& channels, std::uint64_t run_id) {
  for (const mcap::Message& m : capture.messages) {
    if (!isDataInput(channels, m, "ImuBatch")) continue;
    auto batch = dds::decode<monorail_ImuBatch>(m.data);
    if (!batch) continue;
    const monorail_ImuBatch& b = *batch.value();
    for (std::uint32_t i = 0; i < b.samples._length; ++i) {
      if (b.samples._buffer[i].t_ns == static_cast<std::int64_t>(run_id)) return true;
    }
  }
  return false;
}

/// The crane's recorded checkpoints that fit its configuration, in the order received.
struct RecordedCheckpoints {
  std::vector<nodes::Checkpoint> sins, fusion;
  std::size_t refused = 0;
  std::string last_refusal;
};

RecordedCheckpoints recordedCheckpoints(const mcap::Contents& capture, const std::string& crane,
                                        std::uint64_t fingerprint) {
  RecordedCheckpoints found;
  for (const mcap::Message& m : capture.messages) {
    const auto channel = capture.channels.find(m.channel_id);
    if (channel == capture.channels.end() || dds::ddsTopicOf(channel->second) != "Checkpoint" ||
        dds::partitionOf(channel->second) != crane) {
      continue;
    }
    auto sample = dds::decode<monorail_Checkpoint>(m.data);
    if (!sample) continue;  // a dispose, or damaged
    const monorail_Checkpoint& s = *sample.value();
    auto checkpoint = nodes::decodeCheckpoint(
        std::vector<std::uint8_t>(s.data._buffer, s.data._buffer + s.data._length));
    navigation::Result<navigation::Success> fits =
        checkpoint
            ? nodes::checkFits(checkpoint.value(), checkpoint.value().kind, crane, fingerprint)
            : navigation::Result<navigation::Success>(checkpoint.error());
    if (!fits) {
      ++found.refused;
      found.last_refusal = fits.error().message;
      continue;
    }
    auto& list =
        checkpoint.value().kind == nodes::CheckpointKind::kSins ? found.sins : found.fusion;
    list.push_back(std::move(checkpoint).value());
  }
  return found;
}

/// What of the crane a capture holds from its start: the first sensor time of crane control's
/// drive and of the tag reads, the first update numbers of the states, corrections and poses.
struct Coverage {
  std::optional<std::int64_t> first_drive_ns, first_read_ns;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> first_update;  ///< run, number
};

Coverage coverageOf(const mcap::Contents& capture, const Channels& channels) {
  Coverage coverage;
  const auto note = [&](const char* topic, std::uint64_t run, std::uint64_t sequence) {
    coverage.first_update.emplace(topic, std::make_pair(run, sequence));
  };
  for (const mcap::Message& m : capture.messages) {
    if (isDataInput(channels, m, "DriveState") && !coverage.first_drive_ns) {
      if (auto d = dds::decode<monorail_DriveState>(m.data))
        coverage.first_drive_ns = d.value()->t_ns;
    } else if (isDataInput(channels, m, "RfidRead") && !coverage.first_read_ns) {
      if (auto r = dds::decode<monorail_RfidRead>(m.data)) coverage.first_read_ns = r.value()->t_ns;
    }
    const auto out = channels.outputs.find(m.channel_id);
    if (out == channels.outputs.end() || coverage.first_update.contains(out->second)) continue;
    if (out->second == "NavState") {
      if (auto s = dds::decode<monorail_NavState>(m.data))
        note("NavState", s.value()->run_id, s.value()->sequence_number);
    } else if (out->second == "NavCorrection") {
      if (auto c = dds::decode<monorail_NavCorrection>(m.data))
        note("NavCorrection", c.value()->run_id, c.value()->sequence_number);
    } else if (out->second == "FusedPose") {
      if (auto p = dds::decode<monorail_FusedPose>(m.data))
        note("FusedPose", p.value()->run_id, p.value()->sequence_number);
    }
  }
  return coverage;
}

/// Whether the capture holds everything that came after a checkpoint pair: the drive's
/// readings the fusion had not yet had (it takes each `delay_s` after its time, so it had those
/// older than that), the reads after the update, and every state, correction and pose after it.
bool continuesFrom(const Coverage& coverage, const nodes::Checkpoint& at, double delay_s) {
  const auto delay_ns = static_cast<std::int64_t>(delay_s * 1e9);
  if (coverage.first_drive_ns && *coverage.first_drive_ns > at.t_ns - delay_ns) return false;
  if (coverage.first_read_ns && *coverage.first_read_ns > at.t_ns) return false;
  for (const char* topic : {"NavState", "NavCorrection", "FusedPose"}) {
    const auto first = coverage.first_update.find(topic);
    if (first == coverage.first_update.end()) return false;
    if (first->second.first == at.run_id && first->second.second > at.sequence + 1) return false;
  }
  return true;
}

/// Where reprocessing starts: the recorded SINS run's first batch when the capture holds it,
/// else the first checkpoint pair recorded once the capture had every continuous topic; an
/// error naming what is missing when neither is there.
navigation::Result<Start> startOf(const mcap::Contents& capture, const Channels& channels,
                                  const Settings& settings,
                                  std::optional<std::uint64_t> first_run_id) {
  const std::string& crane = settings.crane_id;
  if (!first_run_id || holdsRunStart(capture, channels, *first_run_id)) {
    return Start{first_run_id, std::nullopt};
  }
  const RecordedCheckpoints found = recordedCheckpoints(capture, crane, settings.fingerprint);
  const Coverage coverage = coverageOf(capture, channels);
  const double delay_s = settings.fusion.navigator.odometer.delay_s;
  for (const nodes::Checkpoint& sins : found.sins) {
    if (!continuesFrom(coverage, sins, delay_s)) continue;
    for (const nodes::Checkpoint& fusion : found.fusion) {
      if (fusion.run_id != sins.run_id || fusion.sequence != sins.sequence) continue;
      return Start{std::nullopt, std::make_pair(sins, fusion)};
    }
  }
  std::string why = "the capture starts after the SINS's run began (its first sample at " +
                    std::to_string(static_cast<double>(*first_run_id) * 1e-9) +
                    " s of sensor time is in no batch) and holds no checkpoint of both the SINS "
                    "and the fusion after one update with all that came after it (" +
                    std::to_string(found.sins.size()) + " of the SINS, " +
                    std::to_string(found.fusion.size()) + " of the fusion";
  if (found.refused > 0) {
    why += ", " + std::to_string(found.refused) + " refused: " + found.last_refusal;
  }
  return navigation::Error{why + "): nothing to start from; record the Checkpoint topic too"};
}

struct BatchesFed {
  std::size_t reprocessed = 0;
  std::size_t skipped = 0;  ///< before the recorded SINS run's first sample
};

/// Feeds the chain the crane's recorded IMU batches in the order received, from the one where
/// the recorded SINS run started.
BatchesFed feedBatches(const mcap::Contents& capture, const Channels& channels,
                       std::optional<std::uint64_t> first_run_id, Chain& chain, BadInputs& bad) {
  BatchesFed fed;
  for (const mcap::Message& m : capture.messages) {
    if (!isDataInput(channels, m, "ImuBatch")) continue;
    auto batch = dds::decode<monorail_ImuBatch>(m.data);
    if (!batch) {
      bad.note("ImuBatch", m, batch.error());
      continue;
    }
    if (first_run_id && batch.value()->sensor_t_ns < static_cast<std::int64_t>(*first_run_id)) {
      ++fed.skipped;
      continue;
    }
    chain.onBatch(*batch.value(), m.log_time_ns);
    ++fed.reprocessed;
  }
  return fed;
}

/// The crane's configuration and survey: the one given, or the one the capture carries,
/// written into `folder`.
navigation::Result<std::string> configPathOf(const ReprocessOptions& options,
                                             const mcap::Contents& capture,
                                             const std::filesystem::path& folder) {
  if (!options.config_path.empty()) return options.config_path;
  auto extracted = attachedConfig(capture, options.crane_id, folder);
  if (!extracted) return navigation::Error{options.capture_path + ": " + extracted.error().message};
  return extracted;
}

int refuse(const std::string& why) {
  std::fprintf(stderr, "monorail reprocess: %s\n", why.c_str());
  return kExitBadInput;
}

/// The last word and the exit code: a capture without the crane's IMU reprocesses nothing,
/// which --check counts as a difference.
int verdict(const ReprocessOptions& options, const std::string& crane, const BatchesFed& fed,
            bool same) {
  if (fed.reprocessed == 0) {
    std::fprintf(stderr, "monorail reprocess: %s: no ImuBatch of crane '%s'\n",
                 options.capture_path.c_str(), crane.c_str());
    return options.check ? kExitDifferent : kExitOk;
  }
  std::printf("%s\n",
              same ? "identical to the recorded outputs" : "DIFFERENT from the recorded outputs");
  return options.check && !same ? kExitDifferent : kExitOk;
}

}  // namespace

int runReprocess(const ReprocessOptions& options) {
  auto capture = mcap::readAll(options.capture_path);
  if (!capture) return refuse(capture.error().message);
  const auto& problems = capture.value().summary.problems;
  if (!problems.empty()) {
    std::fprintf(stderr, "monorail reprocess: %s",
                 mcap::describe(options.capture_path, problems).c_str());
  }
  TemporaryFolder attached;
  auto config_path = configPathOf(options, capture.value(), attached.path());
  if (!config_path) return refuse(config_path.error().message);
  auto settings = loadSettings(config_path.value(), options.crane_id);
  if (!settings) return refuse(config_path.value() + ": " + settings.error().message);
  const std::string& crane = settings.value().crane_id;
  const Channels channels = classify(capture.value(), crane);

  const auto first_run_id = firstRunId(capture.value(), channels);
  auto start = startOf(capture.value(), channels, settings.value(), first_run_id);
  if (!start) return refuse(options.capture_path + ": " + start.error().message);
  BadInputs bad;
  Chain chain(settings.value());
  if (const auto& pair = start.value().checkpoints) {
    if (auto restored = chain.restore(pair->first, pair->second); !restored) {
      return refuse(options.capture_path + ": " + restored.error().message);
    }
    std::printf(
        "crane %s: from the checkpoints after update %llu of run %llu (%.3f s of sensor "
        "time)\n",
        crane.c_str(), static_cast<unsigned long long>(pair->first.sequence),
        static_cast<unsigned long long>(pair->first.run_id),
        static_cast<double>(pair->first.t_ns) * 1e-9);
  }
  chain.setReads(recordedInputs<monorail_RfidRead>(capture.value(), channels, "RfidRead", bad));
  chain.setDrive(recordedInputs<monorail_DriveState>(capture.value(), channels, "DriveState", bad));
  chain.setTargets(dds::timedTargets(capture.value(), crane));
  const BatchesFed fed =
      feedBatches(capture.value(), channels, start.value().first_run_id, chain, bad);
  std::printf(
      "crane %s: %zu IMU batches reprocessed (%zu before the SINS's first run left out), "
      "%llu inputs undecodable, %llu rejected by the nodes\n",
      crane.c_str(), fed.reprocessed, fed.skipped, static_cast<unsigned long long>(bad.count()),
      static_cast<unsigned long long>(chain.rejected()));
  const bool same = compare(recordedOutputs(capture.value(), channels, start.value()),
                            chain.outputs(), start.value());
  if (!options.out_path.empty()) {
    auto written = writeOutput(options.out_path, capture.value(), channels, crane, chain.outputs());
    if (!written) return refuse(written.error().message);
  }
  return verdict(options, crane, fed, same);
}

}  // namespace monorail::tool
