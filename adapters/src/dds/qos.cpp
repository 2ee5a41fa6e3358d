#include "monorail/adapters/dds/endpoints.hpp"

namespace monorail::dds {

namespace {

struct TopicQos {
  int history_depth;  ///< 0: keep all, and a writer waits for a slow reader rather than drop
  bool transient_local;
  /// A transient-local writer's history for readers that join late: with keep all, its last
  /// this many samples; 0 with keep last (the history itself).
  int late_joiner_depth;
  dds_duration_t deadline;  ///< DDS_INFINITY: none
  dds_duration_t lease;     ///< of automatic liveliness; DDS_INFINITY: none
};

/// What the navigation's inputs keep for a SINS or fusion restarting from its checkpoint:
/// 2000 samples (at 100 Hz, 200 s of batches of 10, 20 s of updates), over the 1 s between
/// checkpoints and a restart's few seconds.
constexpr int kRestartHistory = 2000;

/// The fusion's corrections: the SINS waits for each, so one is outstanding; a restarted SINS
/// is answered a second's worth at once. Not keep all: a killed SINS's reader, until DDS
/// notices it gone (its participant's lease), acknowledges nothing, and a keep-all writer
/// would stop at Cyclone's watermark of unacknowledged bytes (30 kB at first, measured as the
/// restarted SINS's corrections held back for 9 s).
constexpr int kCorrectionHistory = 100;

/// The table of idl/monorail.idl. Why the figures: the deadline is ten IMU samples' worth at
/// the slowest rate; the lease twice that, so a dead process is noticed within two seconds;
/// the inputs of the navigation are kept whole
/// (keep all): a simulated clock running faster than real time waits for the navigation.
TopicQos qosOf(TopicKind kind) {
  const dds_duration_t none = DDS_INFINITY;
  switch (kind) {
    case TopicKind::kImuBatch:
    case TopicKind::kNavState:
      return {0, true, kRestartHistory, DDS_SECS(1), DDS_SECS(2)};
    case TopicKind::kDriveState:
      return {0, false, 0, DDS_SECS(1), DDS_SECS(2)};
    case TopicKind::kNavCorrection:
      return {kCorrectionHistory, false, 0, none, DDS_SECS(2)};
    case TopicKind::kRfidRead:
      return {0, true, kRestartHistory, none, none};
    case TopicKind::kRailFix:
    case TopicKind::kCraneTruth:
      return {64, false, 0, none, none};
    case TopicKind::kFusedPose:
    case TopicKind::kStopAdvisory:
      return {64, false, 0, DDS_SECS(1), DDS_SECS(2)};
    case TopicKind::kStopTarget:
    case TopicKind::kCheckpoint:
      return {1, true, 0, none, none};
    case TopicKind::kServiceStatus:
      return {1, true, 0, DDS_SECS(3), DDS_SECS(3)};
  }
  return {1, false, 0, none, none};
}

}  // namespace

Qos topicQos(TopicKind kind) {
  const TopicQos table = qosOf(kind);
  Qos qos;
  // A writer waits up to 10 s for room at a reader that is busy (the SINS while it aligns)
  // before its write fails: samples of the navigation's inputs are never dropped.
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (table.history_depth == 0) {
    // Bounded at the reader (readerQos) and at the writer (Cyclone's watermark of bytes not
    // acknowledged, deploy/cyclonedds-*.xml), not here: a writer's resource limits would count
    // the late joiners' history too.
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, table.history_depth);
  }
  dds_qset_durability(
      qos.get(), table.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (table.late_joiner_depth > 0) {
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, table.late_joiner_depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  if (table.deadline != DDS_INFINITY) dds_qset_deadline(qos.get(), table.deadline);
  if (table.lease != DDS_INFINITY) {
    dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, table.lease);
  }
  return qos;
}

Qos endpointQos(TopicKind kind, const std::string& partition) {
  Qos qos = topicQos(kind);
  if (!partition.empty()) dds_qset_partition1(qos.get(), partition.c_str());
  return qos;
}

Qos readerQos(TopicKind kind, const std::string& partition) {
  Qos qos = endpointQos(kind, partition);
  if (qosOf(kind).history_depth == 0) boundReaderHistory(qos, kReaderHeldSamples);
  return qos;
}

void boundReaderHistory(const Qos& qos, int samples) {
  dds_qset_resource_limits(qos.get(), samples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
}

}  // namespace monorail::dds
