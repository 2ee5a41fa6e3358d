#pragma once
// A capture's stop targets sent in step with the poses of the services it is replayed into, so
// that their advisor takes each target between the same two poses as the recorded advisor did
// (the recorded advice shows which: dds::timedTargets). Sent at its log time instead, a target
// races the poses that the services compute anew, and the advice after it can differ.
//
// A target goes out once the services have published the pose before it (and the advisor has
// had a moment to take that pose), and the IMU batch that leads to the pose after it only once
// every reader of the target has acknowledged it. The advisor takes its targets before its
// poses, so it takes the target between the two.
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "monorail.h"
#include "monorail/adapters/dds/endpoints.hpp"
#include "monorail/adapters/dds/waitset.hpp"
#include "monorail/adapters/mcap.hpp"

namespace monorail {

class TargetsInStep {
 public:
  /// Sends a message and waits until its readers have acknowledged it.
  using Send = std::function<void(const mcap::Message&)>;
  /// The targets on `target_channels` that the recorded advice shows, held to the IMU batches
  /// on `imu_channels` that lead to the poses the advice changed at.
  TargetsInStep(const mcap::Contents& capture, const std::set<std::uint16_t>& target_channels,
                const std::set<std::uint16_t>& imu_channels, dds::Participant& participant);
  /// Whether `m` is a target sent in step, not at its log time.
  bool sentInStep(const mcap::Message& m) const { return in_step_.contains(&m); }
  /// Sends the targets due before `m`, each once the services' poses have come to it; returns
  /// how long that held `m` back.
  std::chrono::nanoseconds sendDueBefore(const mcap::Message& m, const Send& send,
                                         dds::WaitSet& waitset);
  std::size_t held() const { return in_step_.size(); }

 private:
  struct Held {
    const mcap::Message* target;
    std::string crane;
    std::optional<std::int64_t> pose_before_ns;  ///< to wait for; none where there is none
  };
  void holdCrane(const mcap::Contents& capture, const std::string& crane,
                 const std::set<std::uint16_t>& target_channels,
                 const std::set<std::uint16_t>& imu_channels);
  bool waitForPose(const std::string& crane, std::int64_t t_ns, dds::WaitSet& waitset);
  void takePoses();

  std::map<std::string, dds::Reader<monorail_FusedPose>> poses_;  ///< by crane
  std::map<std::string, std::int64_t> last_pose_ns_;              ///< the services', by crane
  std::map<const mcap::Message*, std::vector<Held>> due_before_;  ///< by IMU batch
  std::set<const mcap::Message*> in_step_;
};

}  // namespace monorail
