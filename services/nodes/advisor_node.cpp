#include "advisor_node.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "monorail/adapters/dds/convert.hpp"

namespace monorail::nodes {

AdvisorNode::AdvisorNode(const AdvisorNodeSettings& settings, const navigation::TrackMap& map,
                         Report& report, Publish publish)
    : crane_id_(settings.crane_id),
      advisor_(map, settings.advisor),
      period_ns_(static_cast<std::int64_t>(1e9 / settings.rate_hz)),
      report_(report),
      publish_(std::move(publish)) {}

void AdvisorNode::onTarget(const monorail_StopTarget& target, bool valid_data, bool alive) {
  if (std::string(target.crane_id) != crane_id_) return;
  ++report_.samples_in;
  if (!valid_data) {
    if (!alive && std::string(target.target_id) == target_id_) {
      spdlog::info("target '{}' cancelled", target_id_);
      advisor_.cancelTarget();
      target_id_.clear();
    }
    return;
  }
  auto converted = dds::fromDds(target);
  if (!converted) return report_.rejected(converted.error().message);
  spdlog::info("target '{}' at {:.3f} m, tolerance {:.3f} m", converted.value().id,
               converted.value().chainage_m, converted.value().tolerance_m);
  target_id_ = converted.value().id;
  advisor_.setTarget(converted.value());
}

bool AdvisorNode::onPose(const monorail_FusedPose& pose) {
  if (std::string(pose.crane_id) != crane_id_) return false;
  ++report_.samples_in;
  countPosesLost(pose);
  auto state = dds::fromDds(pose);
  if (!state) {
    report_.rejected(state.error().message);
    return false;
  }
  last_pose_ns_ = state.value().t_ns;
  if (state.value().status == navigation::NavigationStatus::kAligning) return true;
  last_input_ns_ = pose.input_t_ns;
  const navigation::StopAdvisory advisory = advisor_.advise(state.value());
  if (advisory.phase != last_phase_ || advisory.in_tolerance != last_claim_ ||
      advisory.t_ns - last_published_ns_ >= period_ns_ || without_pose_) {
    publish(advisory);
  }
  return true;
}

// The reader keeps the last poses only, so that a stalled advisor never holds the fusion back;
// what it overwrote, or what never came, shows as a gap in the sequence of the SINS's run.
void AdvisorNode::countPosesLost(const monorail_FusedPose& pose) {
  const bool same_run = pose.run_id == pose_run_id_;
  const std::uint64_t last = std::exchange(pose_sequence_, pose.sequence_number);
  pose_run_id_ = pose.run_id;
  if (!same_run || pose.sequence_number <= last + 1) return;
  report_.lost(pose.sequence_number - last - 1, "FusedPose crane '" + crane_id_ + "' run " +
                                                    std::to_string(pose.run_id) + ": sequence " +
                                                    std::to_string(pose.sequence_number) +
                                                    " after " + std::to_string(last));
}

void AdvisorNode::onPoseTimeout() {
  without_pose_ = true;
  publish(advisor_.withoutPose(last_pose_ns_));
}

void AdvisorNode::publish(const navigation::StopAdvisory& advisory) {
  if (advisory.phase != navigation::StopPhase::kNoPose) without_pose_ = false;
  if (advisory.phase != last_phase_) {
    spdlog::info("{}: {:.3f} m to go, advised {:.2f} m/s, confidence {:.3f}",
                 navigation::toString(advisory.phase), advisory.distance_to_go_m,
                 advisory.advised_speed_mps, advisory.confidence);
    last_phase_ = advisory.phase;
  }
  last_claim_ = advisory.in_tolerance;
  last_published_ns_ = advisory.t_ns;
  monorail_StopAdvisory sample;
  dds::toDds(crane_id_, advisory, last_input_ns_, sample);
  publish_(sample);
}

}  // namespace monorail::nodes
