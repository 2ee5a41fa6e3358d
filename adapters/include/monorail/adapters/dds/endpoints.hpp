#pragma once
// Typed topics, writers and readers over the generated C types, and the status counters a
// service reports: deadlines missed, liveliness lost, samples lost or rejected.
#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "monorail/adapters/dds/entity.hpp"
#include "monorail/adapters/dds/topics.hpp"

namespace monorail::dds {

/// The topic of T in the participant. Each writer and reader holds its own: Cyclone gives every
/// dds_create_topic of the same name and type its own handle to the one topic.
template <typename T>
class Topic {
 public:
  explicit Topic(const Participant& participant) {
    const Qos qos = topicQos(TopicTraits<T>::kKind);
    topic_ = Entity(check(dds_create_topic(participant.handle(), TopicTraits<T>::descriptor(),
                                           TopicTraits<T>::kName, qos.get(), nullptr),
                          std::string("creating topic ") + TopicTraits<T>::kName));
  }
  dds_entity_t handle() const { return topic_.handle(); }

 private:
  Entity topic_;
};

/// The QoS of a reader or writer of the topic in `partition`. A crane's services read and
/// write in the partition named by its crane id, so a domain serving a fleet delivers each
/// crane's samples only to that crane's processes; "" is the default partition (the
/// fleet-wide ServiceStatus), "*" matches every crane's.
Qos endpointQos(TopicKind kind, const std::string& partition);
/// endpointQos, for a reader: a keep-all topic's bounded (kReaderHeldSamples).
Qos readerQos(TopicKind kind, const std::string& partition);

/// What went wrong on the wire, as counted by a reader's or writer's status.
struct StatusCounts {
  std::uint64_t deadlines_missed = 0;
  std::uint64_t liveliness_lost = 0;  ///< writers that stopped asserting their liveliness
  std::uint64_t samples_lost = 0;
  std::uint64_t samples_rejected = 0;
  int alive_writers = 0;      ///< readers: matched writers alive now
  int matched_endpoints = 0;  ///< matched readers (of a writer) or writers (of a reader)
};

/// How long a write waits while a reliable writer's history is full of what its readers have
/// not acknowledged: the topic's 10 s, or not at all (a writer of Cyclone's receive thread,
/// which is the thread that takes the acknowledgements in).
enum class WriteWait { kTopics, kNever };
enum class WriteOutcome { kWritten, kHistoryFull, kFailed };

template <typename T>
class Writer {
 public:
  using Sample = T;
  Writer(const Participant& participant, const std::string& partition,
         WriteWait wait = WriteWait::kTopics)
      : topic_(participant) {
    const Qos qos = endpointQos(TopicTraits<T>::kKind, partition);
    if (wait == WriteWait::kNever) dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, 0);
    writer_ =
        Entity(check(dds_create_writer(participant.handle(), topic_.handle(), qos.get(), nullptr),
                     std::string("creating a writer of ") + TopicTraits<T>::kName +
                         " in partition '" + partition + "'"));
  }
  /// Writes one sample; the error text names the topic, and a timeout what it waited for.
  std::string write(const T& sample) {
    const dds_return_t code = dds_write(writer_.handle(), &sample);
    if (code == DDS_RETCODE_TIMEOUT) {
      return std::string("writing ") + TopicTraits<T>::kName +
             ": its readers acknowledged too little for the writer's whole wait, and this "
             "sample is not sent";
    }
    return code < 0 ? describe(std::string("writing ") + TopicTraits<T>::kName, code) : "";
  }
  /// Writes one sample, telling a full history (the sample not written: a writer that never
  /// waits gives up at once) from a failure, whose text goes to `error`.
  WriteOutcome tryWrite(const T& sample, std::string& error) {
    const dds_return_t code = dds_write(writer_.handle(), &sample);
    if (code == DDS_RETCODE_TIMEOUT) return WriteOutcome::kHistoryFull;
    if (code >= 0) return WriteOutcome::kWritten;
    error = describe(std::string("writing ") + TopicTraits<T>::kName, code);
    return WriteOutcome::kFailed;
  }
  /// Waits up to `timeout` for every reader to acknowledge what was written; false on timeout.
  bool waitForAcks(dds_duration_t timeout) {
    return dds_wait_for_acks(writer_.handle(), timeout) == DDS_RETCODE_OK;
  }
  std::string dispose(const T& sample) {
    const dds_return_t code = dds_dispose(writer_.handle(), &sample);
    return code < 0 ? describe(std::string("disposing ") + TopicTraits<T>::kName, code) : "";
  }
  int matchedReaders() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(writer_.handle(), &status),
          std::string("publication matched status of ") + TopicTraits<T>::kName);
    return static_cast<int>(status.current_count);
  }
  dds_entity_t handle() const { return writer_.handle(); }

 private:
  Topic<T> topic_;  ///< first: it outlives the writer
  Entity writer_;
};

/// Reader status of interest, enabled on every reader: the waitset wakes on each.
inline constexpr std::uint32_t kReaderStatusMask =
    DDS_DATA_AVAILABLE_STATUS | DDS_REQUESTED_DEADLINE_MISSED_STATUS |
    DDS_LIVELINESS_CHANGED_STATUS | DDS_SAMPLE_LOST_STATUS | DDS_SAMPLE_REJECTED_STATUS |
    DDS_SUBSCRIPTION_MATCHED_STATUS;

/// Reads the reader's communication status into `counts` (adding to the totals). Returns
/// the statuses that changed, as a mask.
std::uint32_t updateReaderStatus(dds_entity_t reader, const char* topic, StatusCounts& counts);

template <typename T>
class Reader {
 public:
  Reader(const Participant& participant, const std::string& partition) : topic_(participant) {
    const Qos qos = readerQos(TopicTraits<T>::kKind, partition);
    reader_ =
        Entity(check(dds_create_reader(participant.handle(), topic_.handle(), qos.get(), nullptr),
                     std::string("creating a reader of ") + TopicTraits<T>::kName +
                         " in partition '" + partition + "'"));
    check(dds_set_status_mask(reader_.handle(), kReaderStatusMask),
          std::string("status mask of the reader of ") + TopicTraits<T>::kName);
  }

  /// Takes every sample there is and hands each to `on_sample(const T&, const
  /// dds_sample_info_t&)`; invalid samples (disposes, unregisters) go with valid_data false.
  template <typename F>
  int takeAll(F&& on_sample) {
    constexpr int kBatch = 32;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    int total = 0;
    for (;;) {
      const dds_return_t n = check(dds_take(reader_.handle(), samples, infos, kBatch, kBatch),
                                   std::string("taking ") + TopicTraits<T>::kName);
      for (int i = 0; i < n; ++i) on_sample(*static_cast<const T*>(samples[i]), infos[i]);
      if (n > 0) {
        check(dds_return_loan(reader_.handle(), samples, n),
              std::string("returning the loan of ") + TopicTraits<T>::kName);
      }
      total += n;
      if (n < kBatch) return total;
    }
  }

  /// The reader's status, added to the totals in `counts`.
  std::uint32_t updateStatus(StatusCounts& counts) const {
    return updateReaderStatus(reader_.handle(), TopicTraits<T>::kName, counts);
  }
  dds_entity_t handle() const { return reader_.handle(); }

 private:
  Topic<T> topic_;  ///< first: it outlives the reader
  Entity reader_;
};

}  // namespace monorail::dds
