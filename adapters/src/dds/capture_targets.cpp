#include "monorail/adapters/dds/capture_targets.hpp"

#include <algorithm>
#include <map>

#include "monorail.h"
#include "monorail/adapters/dds/capture_channels.hpp"
#include "monorail/adapters/dds/cdr.hpp"

namespace monorail::dds {
namespace {

/// The crane's data channels of `topic`.
std::vector<std::uint16_t> dataChannels(const mcap::Contents& capture, const std::string& crane,
                                        const std::string& topic) {
  std::vector<std::uint16_t> ids;
  for (const auto& [id, channel] : capture.channels) {
    const auto kind = sampleKindOf(channel);
    if (partitionOf(channel) == crane && ddsTopicOf(channel) == topic && kind &&
        kind.value() == SampleKind::kData) {
      ids.push_back(id);
    }
  }
  return ids;
}

bool isOn(const mcap::Message& m, const std::vector<std::uint16_t>& channels) {
  return std::find(channels.begin(), channels.end(), m.channel_id) != channels.end();
}

/// The poses at which the recorded advice changed target: (pose time, new target id).
std::vector<std::pair<std::int64_t, std::string>> targetChanges(const mcap::Contents& capture,
                                                                const std::string& crane) {
  const auto channels = dataChannels(capture, crane, "StopAdvisory");
  std::vector<std::pair<std::int64_t, std::string>> changes;
  std::string current;
  for (const mcap::Message& m : capture.messages) {
    if (!isOn(m, channels)) continue;
    auto advisory = decode<monorail_StopAdvisory>(m.data);
    if (!advisory || advisory.value()->phase == monorail_STOP_NO_POSE ||
        advisory.value()->target_id == current) {
      continue;
    }
    current = advisory.value()->target_id;
    changes.emplace_back(advisory.value()->t_ns, current);
  }
  return changes;
}

/// Places each target at the recorded change of advice it caused, in order.
void timeByAdvice(std::vector<TimedTarget>& targets,
                  const std::vector<std::pair<std::int64_t, std::string>>& changes) {
  std::size_t next = 0;
  for (TimedTarget& target : targets) {
    const auto key = leadingStrings(target.message->data, 2);
    if (!key) continue;
    const std::string becomes = target.kind == SampleKind::kData ? (*key)[1] : "";
    for (std::size_t i = next; i < changes.size(); ++i) {
      if (changes[i].second != becomes) continue;
      target.at_pose_ns = changes[i].first;
      next = i + 1;
      break;
    }
  }
}

}  // namespace

std::vector<TimedTarget> timedTargets(const mcap::Contents& capture, const std::string& crane) {
  std::map<std::uint16_t, SampleKind> target_channels;
  for (const auto& [id, channel] : capture.channels) {
    const auto kind = sampleKindOf(channel);
    if (partitionOf(channel) == crane && ddsTopicOf(channel) == "StopTarget" && kind) {
      target_channels[id] = kind.value();
    }
  }
  const auto pose_channels = dataChannels(capture, crane, "FusedPose");
  std::vector<TimedTarget> targets;
  std::optional<std::int64_t> last_pose_ns;
  for (const mcap::Message& m : capture.messages) {
    if (isOn(m, pose_channels)) {
      if (auto pose = decode<monorail_FusedPose>(m.data)) last_pose_ns = pose.value()->t_ns;
    } else if (const auto target = target_channels.find(m.channel_id);
               target != target_channels.end()) {
      targets.push_back({&m, target->second, last_pose_ns, std::nullopt});
    }
  }
  timeByAdvice(targets, targetChanges(capture, crane));
  return targets;
}

std::vector<RecordedPose> recordedPoses(const mcap::Contents& capture, const std::string& crane) {
  const auto channels = dataChannels(capture, crane, "FusedPose");
  std::vector<RecordedPose> poses;
  for (const mcap::Message& m : capture.messages) {
    if (!isOn(m, channels)) continue;
    if (auto pose = decode<monorail_FusedPose>(m.data)) {
      poses.push_back({pose.value()->t_ns, pose.value()->input_t_ns});
    }
  }
  return poses;
}

}  // namespace monorail::dds
