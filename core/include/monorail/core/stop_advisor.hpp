#pragma once
// The parking-stop advisor: from the fused solution and a target chainage with its tolerance,
// the speed crane control should drive at, so that the crane comes to rest at the target, and
// whether it is there. It brakes on a curve drawn from the crane's reaction delay and service
// deceleration down to a creep speed a little before the target, then stops where the creeping
// crane's stopping distance runs out. It claims "held in tolerance" only when the crane stands
// and the filter's 95 % interval lies inside the tolerance.
#include <cstdint>
#include <optional>
#include <string>

#include "monorail/core/result.hpp"
#include "monorail/core/track_map.hpp"
#include "monorail/core/track_navigator.hpp"

namespace monorail::core {

struct StopTarget {
  std::string id;
  double chainage_m = 0.0;
  double tolerance_m = 0.1;  ///< the crane is in place within +- this
};

struct StopAdvisorConfig {
  double cruise_speed_mps = 2.0;
  double creep_speed_mps = 0.1;
  double search_speed_mps = 0.5;     ///< on to the next tag when the solution is too loose
  double creep_distance_m = 1.0;     ///< reach creep speed this far before the target
  double braking_mps2 = 0.3;         ///< planned deceleration, within the drive's 0.5
  double stop_braking_mps2 = 0.1;    ///< the drive's deceleration into a stop from creep
  double reaction_delay_s = 0.8;     ///< from advice to the drive acting on it
  double jerk_limit_mps3 = 0.5;      ///< the drive ramps its braking at this rate
  double approach_margin_m = 20.0;   ///< the approach starts this far before braking
  double standing_speed_mps = 0.01;  ///< below this the crane stands
  double interval_z = 1.96;          ///< the 95 % interval, two-sided
};

Result<Success> validate(const StopAdvisorConfig& config);

enum class StopPhase {
  kIdle,       ///< no target
  kCruise,     ///< far from the target
  kApproach,   ///< the braking point is near
  kBrake,      ///< on the braking curve
  kCreep,      ///< creeping up to the target
  kStop,       ///< the stop is commanded, or the crane stands unconfirmed at the target
  kHeld,       ///< standing, and the 95 % interval lies inside the tolerance
  kOvershoot,  ///< beyond the target by more than the tolerance
  kUncertain,  ///< the localisation cannot be trusted: creep on to the next tag
  kNoPose,     ///< no fused solution comes: stand still until it returns
};
const char* toString(StopPhase phase);

struct StopAdvisory {
  std::int64_t t_ns = 0;
  std::string target_id;
  StopPhase phase = StopPhase::kIdle;
  double distance_to_go_m = 0.0;   ///< target less chainage
  double advised_speed_mps = 0.0;  ///< along increasing chainage
  double confidence = 0.0;         ///< probability that the crane is within the tolerance
  bool in_tolerance = false;       ///< the claim: held, with the 95 % interval inside
  /// With kUncertain, the next tag ahead, where a fix will restore the solution.
  std::optional<double> next_tag_chainage_m;
};

class StopAdvisor {
 public:
  /// `map` must outlive the advisor; `config` must be valid.
  StopAdvisor(const TrackMap& map, const StopAdvisorConfig& config);

  void setTarget(const StopTarget& target);
  void cancelTarget();
  StopAdvisory advise(const FusedState& state);
  /// The safe state when the fused solution stopped coming (its producer died or stalled):
  /// stop and claim nothing; the stop goes on where it was once solutions return.
  StopAdvisory withoutPose(std::int64_t t_ns);

  /// The distance the crane needs to come to rest from `speed_mps` once told to stop:
  /// reaction, the braking ramp, then braking at `braking_mps2`.
  double stoppingDistance_m(double speed_mps, double braking_mps2) const;
  /// The highest speed from which the crane stops within `distance_m`.
  double speedToStopWithin(double distance_m, double braking_mps2) const;

 private:
  StopAdvisory moving(const FusedState& state, StopAdvisory advisory);
  std::optional<double> nextTag(double chainage_m) const;

  const TrackMap& map_;
  StopAdvisorConfig config_;
  std::optional<StopTarget> target_;
  bool stop_commanded_ = false;
};

}  // namespace monorail::core
