#include "targets_in_step.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "monorail/adapters/dds/capture_channels.hpp"
#include "monorail/adapters/dds/capture_targets.hpp"
#include "monorail/adapters/dds/cdr.hpp"

namespace monorail {
namespace {

// The advisor takes a pose well within this once the services have published it; a target
// sent sooner could reach it in the same wake, and be taken first.
constexpr auto kPoseTaken = std::chrono::milliseconds(20);
constexpr auto kPoseWait = std::chrono::seconds(5);

/// An IMU batch of the crane and the times of its first and last increments.
struct Batch {
  const mcap::Message* message;
  std::int64_t first_ns, last_ns;
};

std::vector<Batch> batchesOf(const mcap::Contents& capture, const std::set<std::uint16_t>& imu,
                             const std::string& crane) {
  std::vector<Batch> batches;
  for (const mcap::Message& m : capture.messages) {
    if (!imu.contains(m.channel_id) || dds::partitionOf(capture.channels.at(m.channel_id)) != crane)
      continue;
    auto batch = dds::decode<monorail_ImuBatch>(m.data);
    if (!batch || batch.value()->samples._length == 0) continue;
    const auto& samples = batch.value()->samples;
    batches.push_back({&m, samples._buffer[0].t_ns, samples._buffer[samples._length - 1].t_ns});
  }
  return batches;
}

/// The recorded pose at `t_ns`, and the one before it.
std::pair<std::optional<dds::RecordedPose>, std::optional<dds::RecordedPose>> poseAndBefore(
    const std::vector<dds::RecordedPose>& poses, std::int64_t t_ns) {
  std::optional<dds::RecordedPose> at, before;
  for (const dds::RecordedPose& pose : poses) {
    if (pose.t_ns < t_ns) before = pose;
    if (pose.t_ns == t_ns && !at) at = pose;
  }
  return {at, before};
}

}  // namespace

TargetsInStep::TargetsInStep(const mcap::Contents& capture,
                             const std::set<std::uint16_t>& target_channels,
                             const std::set<std::uint16_t>& imu_channels,
                             dds::Participant& participant) {
  std::set<std::string> cranes;
  for (const std::uint16_t id : target_channels) {
    cranes.insert(dds::partitionOf(capture.channels.at(id)));
  }
  for (const std::string& crane : cranes) {
    holdCrane(capture, crane, target_channels, imu_channels);
    poses_.try_emplace(crane, participant, crane);
  }
}

void TargetsInStep::holdCrane(const mcap::Contents& capture, const std::string& crane,
                              const std::set<std::uint16_t>& target_channels,
                              const std::set<std::uint16_t>& imu_channels) {
  const std::vector<Batch> batches = batchesOf(capture, imu_channels, crane);
  const std::vector<dds::RecordedPose> poses = dds::recordedPoses(capture, crane);
  for (const dds::TimedTarget& target : dds::timedTargets(capture, crane)) {
    if (!target_channels.contains(target.message->channel_id) || !target.at_pose_ns) continue;
    const auto [at, before] = poseAndBefore(poses, *target.at_pose_ns);
    if (!at) continue;
    const auto leading = std::find_if(batches.begin(), batches.end(),
                                      [&](const Batch& b) { return b.last_ns >= at->input_t_ns; });
    if (leading == batches.end()) continue;
    std::optional<std::int64_t> wait_for;
    // A batch that leads to both poses gives no moment between them: the target goes first.
    if (before && leading->first_ns > before->input_t_ns) wait_for = before->t_ns;
    due_before_[leading->message].push_back({target.message, crane, wait_for});
    in_step_.insert(target.message);
  }
}

std::chrono::nanoseconds TargetsInStep::sendDueBefore(const mcap::Message& m, const Send& send,
                                                      dds::WaitSet& waitset) {
  const auto due = due_before_.find(&m);
  if (due == due_before_.end()) return std::chrono::nanoseconds(0);
  const auto started = std::chrono::steady_clock::now();
  for (const Held& held : due->second) {
    if (held.pose_before_ns && !waitForPose(held.crane, *held.pose_before_ns, waitset)) {
      const auto last = last_pose_ns_.find(held.crane);
      spdlog::warn(
          "crane {}: no pose at {} ns from the services within {} s (the last at {}): target "
          "sent anyway",
          held.crane, *held.pose_before_ns, kPoseWait.count(),
          last == last_pose_ns_.end() ? std::string("none") : std::to_string(last->second) + " ns");
    }
    send(*held.target);
  }
  return std::chrono::steady_clock::now() - started;
}

bool TargetsInStep::waitForPose(const std::string& crane, std::int64_t t_ns,
                                dds::WaitSet& waitset) {
  const auto deadline = std::chrono::steady_clock::now() + kPoseWait;
  for (;;) {
    takePoses();
    const auto last = last_pose_ns_.find(crane);
    if (last != last_pose_ns_.end() && last->second >= t_ns) break;
    if (waitset.stopping() || std::chrono::steady_clock::now() >= deadline) return false;
    waitset.wait(DDS_MSECS(1));
  }
  waitset.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(kPoseTaken).count());
  return true;
}

void TargetsInStep::takePoses() {
  for (auto& [crane, reader] : poses_) {
    reader.takeAll([&](const monorail_FusedPose& pose, const dds_sample_info_t& info) {
      if (info.valid_data) last_pose_ns_[crane] = pose.t_ns;
    });
  }
}

}  // namespace monorail
