#include "monorail/adapters/dds/topics.hpp"

namespace monorail::dds {

namespace {

struct TopicQos {
  int history_depth;  ///< 0: keep all, and a writer waits for a slow reader rather than drop
  bool transient_local;
  dds_duration_t deadline;  ///< DDS_INFINITY: none
  dds_duration_t lease;     ///< of automatic liveliness; DDS_INFINITY: none
};

/// The table of idl/monorail.idl. Why the figures: the deadline is ten IMU samples' worth at
/// the slowest rate; the lease twice that, so a dead process is noticed within two seconds;
/// the inputs of the navigation are kept whole
/// (keep all): a simulated clock running faster than real time waits for the navigation.
TopicQos qosOf(TopicKind kind) {
  const dds_duration_t none = DDS_INFINITY;
  switch (kind) {
    case TopicKind::kImuBatch:
    case TopicKind::kNavState:
    case TopicKind::kDriveState:
      return {0, false, DDS_SECS(1), DDS_SECS(2)};
    case TopicKind::kNavCorrection:
      return {0, false, none, DDS_SECS(2)};
    case TopicKind::kRfidRead:
      return {0, false, none, none};
    case TopicKind::kRailFix:
    case TopicKind::kCraneTruth:
      return {64, false, none, none};
    case TopicKind::kFusedPose:
    case TopicKind::kStopAdvisory:
      return {64, false, DDS_SECS(1), DDS_SECS(2)};
    case TopicKind::kStopTarget:
      return {1, true, none, none};
    case TopicKind::kServiceStatus:
      return {1, true, DDS_SECS(3), DDS_SECS(3)};
  }
  return {1, false, none, none};
}

}  // namespace

Qos topicQos(TopicKind kind) {
  const TopicQos table = qosOf(kind);
  Qos qos;
  // A writer waits up to 10 s for room at a reader that is busy (the SINS while it aligns)
  // before its write fails: samples of the navigation's inputs are never dropped.
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (table.history_depth == 0) {
    // Unbounded: bounding the queues (resource limits) was tried and stalled the lockstep of
    // the SINS and the fusion in write timeouts. A producer faster than its consumers queues.
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, table.history_depth);
  }
  dds_qset_durability(
      qos.get(), table.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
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

}  // namespace monorail::dds
