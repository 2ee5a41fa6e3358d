#pragma once
// The parking-stop advisor: from the fused solution and a target chainage with its tolerance,
// the speed crane control should drive at, so that the crane comes to rest at the target, and
// whether it is there. It predicts the crane's motion with crane control's law as commissioned
// (driver_model.hpp: reaction delay, response, drive and jerk limits) and the commands it gave
// that have not acted yet: it commands creep speed where the crane will then be down to it a
// little before the target, and the stop where the crane, told to stop, comes to rest on the
// target. It claims "held in tolerance" only when the fusion finds the crane standing and the
// protection level lies inside the tolerance.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "monorail/navigation/driver_model.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_map.hpp"
#include "monorail/navigation/track_navigator.hpp"

namespace monorail::navigation {

struct StopTarget {
  std::string id;
  double chainage_m = 0.0;
  double tolerance_m = 0.1;  ///< the crane is in place within +- this
};

struct StopAdvisorConfig {
  double cruise_speed_mps = 2.0;
  double creep_speed_mps = 0.1;
  double search_speed_mps = 0.5;     ///< on to the next tag when the solution is too loose
  double creep_distance_m = 1.0;     ///< be down to creep speed this far before the target
  double approach_margin_m = 20.0;   ///< the approach starts this far before braking
  double standing_speed_mps = 0.01;  ///< below this the crane stands
  double interval_z = 1.96;          ///< the 95 % interval, two-sided
  /// Creeping this long without the stop coming due, the crane has moved on far more than the
  /// solution shows: it is told to stand, and stays so until the next target.
  double max_creep_s = 60.0;
  /// How crane control answers a speed command, measured on the crane at commissioning. The
  /// stop's accuracy rests on it: a stop from creep speed moves a 0.1 s error in the reaction
  /// delay into 1 cm at the target. The reaction delay counts from the time of the pose the
  /// advice answers: the navigation's latency to crane control is part of it.
  DriverModelConfig crane;
};

Result<Success> validate(const StopAdvisorConfig& config);

enum class StopPhase {
  kIdle,       ///< no target
  kCruise,     ///< far from the target
  kApproach,   ///< the braking point is near
  kBrake,      ///< braking down to creep speed
  kCreep,      ///< creeping up to the target
  kStop,       ///< the stop is commanded, or the crane stands unconfirmed at the target, or it
               ///< crept for max_creep_s without arriving
  kHeld,       ///< standing, and the protection level lies inside the tolerance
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
  /// The solution's along-track protection level (FusedState), m.
  double protection_level_m = 0.0;
  /// The claim: standing (the fusion's zero velocity taken), with the protection level inside.
  bool in_tolerance = false;
  /// With kUncertain, the next tag ahead, where a fix will restore the solution.
  std::optional<double> next_tag_chainage_m;
};

class StopAdvisor {
 public:
  /// `map` must outlive the advisor; `config` must be valid.
  StopAdvisor(const TrackMap& map, const StopAdvisorConfig& config);

  /// A new or changed target starts the stop anew. The same target again (a dispatch that
  /// writes it once more, a late reader's transient-local copy) goes on with the stop as it was:
  /// a crane held at its target is not sent creeping again.
  void setTarget(const StopTarget& target);
  void cancelTarget();
  StopAdvisory advise(const FusedState& state);
  /// The safe state when the fused solution stopped coming (its producer died or stalled):
  /// stop and claim nothing; the stop goes on where it was once solutions return.
  StopAdvisory withoutPose(std::int64_t t_ns);

  /// The distance a crane moving steadily at `speed_mps` runs on once told to stop.
  double stoppingDistance_m(double speed_mps) const;

 private:
  /// A speed command given and not yet acting: crane control acts on it after its reaction.
  struct PendingCommand {
    double effective_s;
    double speed_mps;
  };
  /// The advisor's model of the crane: moved on with the commands, anchored to each solution.
  struct Drive {
    double t_s = 0.0;
    DriveState state;
    double commanded_mps = 0.0;
  };

  /// A new target, or none: what was commanded for the last one no longer holds.
  void forgetStop();
  StopAdvisory decide(const FusedState& state);
  StopAdvisory moving(const FusedState& state, StopAdvisory advisory);
  std::optional<double> nextTag(double chainage_m) const;
  /// Moves the model to the solution's time, and puts it where the solution is.
  void trackDrive(const FusedState& state);
  void recordCommand(double t_s, double speed_mps);
  /// Where the crane will be, given `speed_mps` now, once `reached` holds of its motion.
  template <typename Reached>
  double predictedChainage_m(double speed_mps, Reached reached) const;
  /// Whether braking or stopping may be near enough to be predicted at all.
  bool nearTarget(double to_go_m, double speed_mps) const;

  const TrackMap& map_;
  StopAdvisorConfig config_;
  std::optional<StopTarget> target_;
  bool stop_commanded_ = false;
  bool creep_commanded_ = false;
  double creep_since_s_ = 0.0;
  bool creep_expired_ = false;
  Drive drive_;
  bool drive_tracked_ = false;
  std::deque<PendingCommand> pending_;
  std::optional<double> last_command_mps_;
};

}  // namespace monorail::navigation
