// monorail-record: captures the project's topics into MCAP, as the CDR bytes received, never
// deserialised. A channel per topic, writer partition and kind of sample (data, or the key of a
// dispose or unregister), with the writer's QoS in its metadata; the schema is the IDL text,
// with the type's key holder for a dispose or unregister (capture_schemas.hpp).
// Log time is the wall clock at reception; publish time the sample's source timestamp. A chunk
// is closed, and synced to the disk, every half second (--chunk-seconds): a crash or a power
// loss loses at most the last second.
// Reports on ServiceStatus (monorail-record, fleet-wide): samples in and out, bytes, losses;
// not with DDS Security, where the recorder writes nothing.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/capture_schemas.hpp"
#include "monorail/adapters/mcap.hpp"

namespace monorail {
namespace {

struct RecordOptions {
  std::string out;
  std::vector<std::string> topics;
  std::vector<std::string> attach;  ///< NAME=FILE: files kept in every part of the capture
  bool all = false;
  double split_mb = 0;         ///< 0: one file
  double split_seconds = 0;    ///< 0: one file
  double chunk_seconds = 0.5;  ///< a chunk is closed once this old (wall), s
  std::string compression = "zstd";
  double seconds = 0;  ///< 0: until SIGINT or SIGTERM
  service::BusOptions bus;
};

/// One topic being recorded: its reader and what is known of the writers seen on it.
struct RecordedTopic {
  dds::TopicInfo info;
  dds::Entity topic;
  dds::Entity reader;
  /// Per writer: its QoS as metadata (with its partition), looked up at its first sample.
  std::map<dds_instance_handle_t, std::map<std::string, std::string>> writers;
};

/// The capture files: one, or a new one at each split, with their channels made as samples
/// of a new (topic, partition, kind) come.
class Capture {
 public:
  Capture(const RecordOptions& options, std::vector<mcap::Attachment> attachments)
      : options_(options), attachments_(std::move(attachments)) {}

  navigation::Result<navigation::Success> write(
      const RecordedTopic& topic, const std::map<std::string, std::string>& writer_qos,
      const dds::RawSample& sample, std::uint64_t log_time_ns) {
    if (!writer_ || splitDue()) {
      if (auto opened = openNext(); !opened) return opened;
    }
    auto channel = channelOf(topic, writer_qos, sample.kind);
    if (!channel) return channel.error();
    if (writer_->chunkBytesOpen() == 0) chunk_opened_ = std::chrono::steady_clock::now();
    const auto publish_time =
        static_cast<std::uint64_t>(std::max<std::int64_t>(0, sample.source_time_ns));
    return writer_->write(channel.value(), log_time_ns, publish_time, sample.cdr);
  }

  /// Closes the open chunk once it is chunk_seconds old.
  navigation::Result<navigation::Success> closeOldChunk() {
    if (!writer_ || writer_->chunkBytesOpen() == 0) return navigation::Success{};
    if (std::chrono::steady_clock::now() - chunk_opened_ <
        std::chrono::duration<double>(options_.chunk_seconds)) {
      return navigation::Success{};
    }
    return writer_->closeChunk();
  }

  navigation::Result<navigation::Success> finish() {
    if (!writer_) return navigation::Success{};
    auto done = writer_->finish();
    finished_bytes_ += writer_->bytesWritten();
    spdlog::info("{}: {} messages, {} bytes", writer_->path(), writer_->messages(),
                 writer_->bytesWritten());
    writer_.reset();
    return done;
  }

  /// Written so far, to every file of the capture.
  std::uint64_t bytes() const { return finished_bytes_ + (writer_ ? writer_->bytesWritten() : 0); }
  int files() const { return files_; }

 private:
  bool splitDue() const {
    const bool by_size = options_.split_mb > 0 &&
                         static_cast<double>(writer_->bytesWritten()) >= options_.split_mb * 1e6;
    const bool by_time =
        options_.split_seconds > 0 && std::chrono::steady_clock::now() - opened_ >=
                                          std::chrono::duration<double>(options_.split_seconds);
    return by_size || by_time;
  }

  /// FILE.mcap, or FILE_000.mcap, FILE_001.mcap, ... when the capture is split.
  std::string nextPath() const {
    if (options_.split_mb <= 0 && options_.split_seconds <= 0) return options_.out;
    std::string stem = options_.out;
    if (stem.size() > 5 && stem.ends_with(".mcap")) stem.resize(stem.size() - 5);
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%03d.mcap", files_);
    return stem + suffix;
  }

  navigation::Result<navigation::Success> openNext() {
    if (auto done = finish(); !done) return done;
    mcap::WriterOptions options;
    options.compression =
        options_.compression == "none" ? mcap::Compression::kNone : mcap::Compression::kZstd;
    auto writer = mcap::Writer::open(nextPath(), options);
    if (!writer) return writer.error();
    writer_ = std::move(writer).value();
    for (mcap::Attachment attachment : attachments_) {
      attachment.log_time_ns = static_cast<std::uint64_t>(dds_time());
      if (auto attached = writer_->addAttachment(attachment); !attached) return attached;
    }
    opened_ = std::chrono::steady_clock::now();
    schemas_.clear();
    channels_.clear();
    ++files_;
    spdlog::info("recording into {}", writer_->path());
    return navigation::Success{};
  }

  navigation::Result<std::uint16_t> channelOf(const RecordedTopic& topic,
                                              const std::map<std::string, std::string>& writer_qos,
                                              dds::SampleKind kind) {
    const std::string partition =
        writer_qos.contains("partition") ? writer_qos.at("partition") : "";
    const auto key = std::make_tuple(std::string(topic.info.name), partition, kind);
    if (const auto it = channels_.find(key); it != channels_.end()) return it->second;
    auto schema = schemaOf(topic.info, kind);
    if (!schema) return schema.error();
    std::map<std::string, std::string> metadata = writer_qos;
    metadata["dds_topic"] = topic.info.name;
    metadata["monorail.sample"] = dds::toString(kind);
    // A dispose or unregister carries the key only: a channel of its own, so that readers
    // decoding the whole type do not meet it on the data's topic.
    const std::string mcap_topic = kind == dds::SampleKind::kData
                                       ? std::string(topic.info.name)
                                       : std::string(topic.info.name) + "/" + dds::toString(kind);
    auto channel = writer_->addChannel(schema.value(), mcap_topic, "cdr", metadata);
    if (!channel) return channel.error();
    channels_[key] = channel.value();
    return channel.value();
  }

  /// The schema of the topic's samples of `kind`, added to the file at its first channel.
  navigation::Result<std::uint16_t> schemaOf(const dds::TopicInfo& topic, dds::SampleKind kind) {
    auto schema = dds::channelSchemaOf(topic, kind);
    if (!schema) return schema.error();
    if (const auto it = schemas_.find(schema.value().name); it != schemas_.end()) {
      return it->second;
    }
    auto id = writer_->addSchema(schema.value().name, "omgidl", schema.value().idl);
    if (id) schemas_[schema.value().name] = id.value();
    return id;
  }

  RecordOptions options_;
  std::vector<mcap::Attachment> attachments_;
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::tuple<std::string, std::string, dds::SampleKind>, std::uint16_t> channels_;
  std::chrono::steady_clock::time_point opened_{}, chunk_opened_{};
  std::uint64_t finished_bytes_ = 0;  ///< of the files closed
  int files_ = 0;
};

/// The writer's QoS, from discovery; the topic's own where the writer is gone already.
std::map<std::string, std::string> writerQos(RecordedTopic& topic, dds_instance_handle_t writer) {
  if (const auto it = topic.writers.find(writer); it != topic.writers.end()) return it->second;
  std::map<std::string, std::string> metadata;
  if (dds_builtintopic_endpoint_t* endpoint =
          dds_get_matched_publication_data(topic.reader.handle(), writer)) {
    metadata = dds::qosToMetadata(endpoint->qos);
    dds_builtintopic_free_endpoint(endpoint);
  } else {
    const dds::Qos qos = dds::topicQos(topic.info.kind);
    metadata = dds::qosToMetadata(qos.get());
    metadata["publication"] = "unknown: its writer was gone before it was looked up";
  }
  topic.writers[writer] = metadata;
  return metadata;
}

navigation::Result<std::vector<dds::TopicInfo>> selectTopics(const RecordOptions& options) {
  std::vector<dds::TopicInfo> selected;
  for (const dds::TopicInfo& info : dds::projectTopics()) {
    if (options.all || std::find(options.topics.begin(), options.topics.end(), info.name) !=
                           options.topics.end()) {
      selected.push_back(info);
    }
  }
  for (const std::string& name : options.topics) {
    const auto known = std::find_if(selected.begin(), selected.end(),
                                    [&](const dds::TopicInfo& i) { return name == i.name; });
    if (known == selected.end()) {
      return navigation::Error{"--topics: '" + name + "' is not one of the project's topics"};
    }
  }
  return selected;
}

/// The files to attach, read now: a capture that cannot carry them is not started.
navigation::Result<std::vector<mcap::Attachment>> readAttachments(
    const std::vector<std::string>& specs) {
  std::vector<mcap::Attachment> attachments;
  for (const std::string& spec : specs) {
    const std::size_t equals = spec.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == spec.size()) {
      return navigation::Error{"--attach '" + spec + "': expected NAME=FILE"};
    }
    const std::string path = spec.substr(equals + 1);
    std::ifstream in(path, std::ios::binary);
    if (!in) return navigation::Error{"--attach: cannot read " + path};
    mcap::Attachment a;
    a.name = spec.substr(0, equals);
    a.data.assign(std::istreambuf_iterator<char>(in), {});
    a.media_type = path.ends_with(".toml")  ? "application/toml"
                   : path.ends_with(".csv") ? "text/csv"
                   : path.ends_with(".xml") ? "application/xml"
                                            : "application/octet-stream";
    attachments.push_back(std::move(a));
  }
  return attachments;
}

int record(const RecordOptions& options, dds::ShutdownSignals& signals) {
  auto selected = selectTopics(options);
  if (!selected) {
    std::fprintf(stderr, "monorail-record: %s\n", selected.error().message.c_str());
    return 2;
  }
  auto attachments = readAttachments(options.attach);
  if (!attachments) {
    std::fprintf(stderr, "monorail-record: %s\n", attachments.error().message.c_str());
    return 2;
  }
  service::ExpiryWatch expiry(options.bus.security);
  dds::Participant participant(options.bus.domain, options.bus.dds_config,
                               service::filesOf(options.bus.security));
  // Secure, the recorder's permissions let it write nothing: its health is its log and exit.
  service::Status status(participant, "monorail-record", "",
                         options.bus.security ? service::Status::Heartbeat::kCountedOnly
                                              : service::Status::Heartbeat::kPublished);
  dds::WaitSet waitset(participant);
  std::vector<RecordedTopic> topics;
  for (const dds::TopicInfo& info : selected.value()) {
    RecordedTopic t{info, {}, {}, {}};
    const dds::Qos topic_qos = dds::topicQos(info.kind);
    t.topic = dds::Entity(dds::check(dds_create_topic(participant.handle(), info.descriptor,
                                                      info.name, topic_qos.get(), nullptr),
                                     std::string("creating topic ") + info.name));
    // Every crane's partition, and the default one; the topic's own QoS, but the whole history:
    // a recorder behind the writers must not drop the topics kept to the last 64 (FusedPose,
    // StopAdvisory) from its own queue unseen. A reliable writer's own history still bounds
    // what it can resend; what it cannot, DDS reports as lost, and the recorder counts it.
    // Bounded ten times deeper than a service's reader (25 s of eight cranes' poses at
    // 200 Hz): a recorder behind by more (its disk) holds the keep-all writers back, as a slow
    // service would, and loses from the keep-last ones what their histories no longer hold.
    const dds::Qos reader_qos = dds::endpointQos(info.kind, "*");
    dds_qset_history(reader_qos.get(), DDS_HISTORY_KEEP_ALL, 0);
    dds::boundReaderHistory(reader_qos, 10 * dds::kReaderHeldSamples);
    t.reader = dds::Entity(dds::check(
        dds_create_reader(participant.handle(), t.topic.handle(), reader_qos.get(), nullptr),
        std::string("creating a reader of ") + info.name));
    dds::check(dds_set_status_mask(t.reader.handle(), dds::kReaderStatusMask),
               std::string("status mask of the reader of ") + info.name);
    waitset.attach(t.reader.handle());
    topics.push_back(std::move(t));
  }
  signals.notify(waitset);
  Capture capture(options, std::move(attachments).value());
  const auto started = std::chrono::steady_clock::now();
  status.setState(monorail_SERVICE_RUNNING);
  while (!waitset.stopping()) {
    waitset.wait(DDS_MSECS(100));
    for (RecordedTopic& topic : topics) {
      dds::updateReaderStatus(topic.reader.handle(), topic.info.name, status.wire);
      auto taken = dds::takeRaw(topic.reader.handle(), topic.info.name);
      if (!taken) {
        status.error(taken.error().message);
        continue;
      }
      const auto log_time = static_cast<std::uint64_t>(dds_time());
      for (const dds::RawSample& sample : taken.value()) {
        ++status.samples_in;
        auto written = capture.write(topic, writerQos(topic, sample.publication), sample, log_time);
        if (!written) {
          ++status.samples_lost;
          status.error(written.error().message);
          continue;
        }
        ++status.samples_out;
      }
    }
    if (auto closed = capture.closeOldChunk(); !closed) status.error(closed.error().message);
    status.bytes_out = capture.bytes();
    status.beat();
    if (options.seconds > 0 && std::chrono::steady_clock::now() - started >=
                                   std::chrono::duration<double>(options.seconds)) {
      break;
    }
  }
  status.setState(monorail_SERVICE_STOPPING);
  auto finished = capture.finish();
  if (!finished) status.error(finished.error().message);
  spdlog::info("recorded {} samples into {} file(s), {} bytes; {} lost", status.samples_out,
               capture.files(), capture.bytes(), status.samples_lost + status.wire.samples_lost);
  if (!finished) return 1;
  return expiry.expired() ? 2 : 0;
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  dds::ShutdownSignals signals;  // first: before any thread starts
  RecordOptions options;
  CLI::App app("monorail-record: captures the project's DDS topics into MCAP");
  app.add_option("--out", options.out, "capture file (.mcap)")->required();
  auto* topics = app.add_option("--topics", options.topics, "topics to record, comma separated")
                     ->delimiter(',');
  auto* all = app.add_flag("--all", options.all, "record every topic of the project");
  topics->excludes(all);
  app.add_option("--attach", options.attach,
                 "NAME=FILE: keep a file in the capture (a crane's configuration and survey, "
                 "as CRANE/crane.toml, CRANE/track.csv, CRANE/tags.csv, for reprocessing)");
  app.add_option("--split-size", options.split_mb, "start a new file after this many MB")
      ->check(CLI::PositiveNumber);
  app.add_option("--split-seconds", options.split_seconds, "start a new file after this long, s")
      ->check(CLI::PositiveNumber);
  app.add_option("--chunk-seconds", options.chunk_seconds,
                 "close and sync a chunk once this old, s: what a crash may lose")
      ->check(CLI::Range(0.01, 60.0));
  app.add_option("--compression", options.compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}));
  app.add_option("--seconds", options.seconds, "stop after this long (wall), s; 0: at a signal")
      ->check(CLI::NonNegativeNumber);
  service::addBusOptions(app, options.bus);
  if (auto done = service::startTool(app, argc, argv, "monorail-record", options.bus)) return *done;
  if (!options.all && options.topics.empty()) {
    std::fprintf(stderr, "monorail-record: give --topics LIST or --all\n");
    return 2;
  }
  try {
    return record(options, signals);
  } catch (const dds::DdsError& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
