#pragma once
// The parking-stop advisor of one crane, without its DDS: FusedPose and StopTarget in,
// StopAdvisory out. Every pose goes through the advisor; its advice is published at rate_hz of
// sensor time, and at once when the phase or the claim changes or after poses stopped coming.
// monorail-stop-advisor hosts it on DDS and watches the poses' wall-clock timeout;
// reprocessing feeds it a FusionNode's poses and a capture's targets.
#include <cstdint>
#include <functional>
#include <string>

#include "monorail.h"
#include "monorail/navigation/stop_advisor.hpp"
#include "report.hpp"

namespace monorail::nodes {

struct AdvisorNodeSettings {
  std::string crane_id;
  navigation::StopAdvisorConfig advisor;
  double rate_hz = 50.0;  ///< advisories per second of sensor time, 1/s
};

class AdvisorNode {
 public:
  using Publish = std::function<void(const monorail_StopAdvisory&)>;
  AdvisorNode(const AdvisorNodeSettings& settings, const navigation::TrackMap& map, Report& report,
              Publish publish);
  /// A target, or (alive false) the end of one: disposed or its writer gone.
  void onTarget(const monorail_StopTarget& target, bool valid_data, bool alive);
  /// Returns whether the pose was the crane's and sound.
  bool onPose(const monorail_FusedPose& pose);
  /// Poses stopped coming (the host's wall-clock timeout): advises standing still.
  void onPoseTimeout();

 private:
  void publish(const navigation::StopAdvisory& advisory);
  void countPosesLost(const monorail_FusedPose& pose);

  std::string crane_id_;
  navigation::StopAdvisor advisor_;
  std::int64_t period_ns_;
  Report& report_;
  Publish publish_;
  std::string target_id_;
  std::int64_t last_pose_ns_ = 0;
  std::uint64_t pose_run_id_ = 0, pose_sequence_ = 0;  ///< of the last pose
  std::int64_t last_input_ns_ = 0;  ///< of the last pose: the advisory reflects it
  bool without_pose_ = true;        ///< at the start, as after an outage: the first is sent
  navigation::StopPhase last_phase_ = navigation::StopPhase::kIdle;
  bool last_claim_ = false;
  std::int64_t last_published_ns_ = 0;
};

}  // namespace monorail::nodes
