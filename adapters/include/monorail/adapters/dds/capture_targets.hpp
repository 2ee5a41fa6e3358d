#pragma once
// When a crane's stop advisor took each stop target of a capture, relative to its poses: what
// reprocessing feeds the advisor in that order and replay sends in that order. The target, its
// dispose or its unregister reaches the advisor between two poses; the recorded advice shows
// which two (it changes target at the pose after), and where it does not, the recorder's own
// order of targets and poses stands in for the advisor's.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "monorail/adapters/dds/raw_cdr.hpp"
#include "monorail/adapters/mcap.hpp"

namespace monorail::dds {

struct TimedTarget {
  const mcap::Message* message;
  SampleKind kind;
  std::optional<std::int64_t> after_pose_ns;  ///< the last recorded pose received before it
  std::optional<std::int64_t> at_pose_ns;     ///< the pose its change of advice shows
  /// Whether the advisor had it by the pose of time `pose_ns`.
  bool dueAt(std::int64_t pose_ns) const {
    if (at_pose_ns) return pose_ns >= *at_pose_ns;
    return !after_pose_ns || *after_pose_ns < pose_ns;
  }
};

/// The crane's targets (its partition's StopTarget channels: data, disposes and unregisters),
/// in the order recorded, each timed by the crane's recorded poses and advice. Advisories of
/// standing for want of poses (STOP_NO_POSE) come from the advisor's wall clock and do not
/// count.
std::vector<TimedTarget> timedTargets(const mcap::Contents& capture, const std::string& crane);

/// A recorded FusedPose's time, and the last IMU sample it reflects: the IMU batch that ends
/// there (or after) led to it.
struct RecordedPose {
  std::int64_t t_ns;
  std::int64_t input_t_ns;
};
/// The crane's recorded FusedPoses, in the order recorded.
std::vector<RecordedPose> recordedPoses(const mcap::Contents& capture, const std::string& crane);

}  // namespace monorail::dds
