#pragma once
// The crane's driver (or crane control) following speed commands as a person does: a command
// takes effect after a reaction delay, the speed approaches it with a first-order response,
// and acceleration, braking and jerk stay within the drive's limits. The crane never reverses.
#include <cstdint>
#include <deque>
#include <vector>

#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_motion.hpp"

namespace monorail::navigation {

struct DriverModelConfig {
  double reaction_delay_s = 0.8;       ///< a driver's brake reaction (0.7-1.5 s in the literature)
  double response_time_s = 1.5;        ///< of the speed towards the command
  double max_acceleration_mps2 = 0.3;  ///< hydraulic drive of a loaded train
  double max_deceleration_mps2 = 0.5;  ///< service braking
  double max_jerk_mps3 = 0.5;          ///< the drive ramps its torque
  /// A stop is braked at no less than this, so the crane comes to rest (and the brakes hold
  /// it) instead of creeping towards it for ever.
  double min_stop_deceleration_mps2 = 0.1;
};

Result<Success> validate(const DriverModelConfig& config);

/// The drive's motion at one instant.
struct DriveState {
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
};

/// A step of `h` seconds of crane control's law: the acceleration the driver wants towards
/// `commanded_mps`, within the drive's limits, reached within the jerk limit; at rest with a
/// stop commanded the brakes hold. DriverModel steps it every kStep_s; the stop advisor
/// predicts with it. `jerk_mps3`, when given, receives the jerk held over the step.
DriveState driveStep(const DriverModelConfig& config, const DriveState& state, double commanded_mps,
                     double h, double* jerk_mps3 = nullptr);

/// The distance a crane moving steadily at `speed_mps` runs on once told to stop: crane
/// control's reaction, then its braking, in steps of 10 ms (the stop advisor's prediction).
double stoppingDistance_m(const DriverModelConfig& config, double speed_mps);

class DriverModel final : public TrackMotion {
 public:
  static constexpr double kStep_s = 1e-3;  ///< the vibration's knots, so that jumps fall on them

  DriverModel(const DriverModelConfig& config, double start_chainage_m);

  /// A new speed command given at t_s (not before the last one); it acts from t_s + delay.
  void command(double t_s, double speed_mps);
  /// Drives up to t_s; times before it can then be asked.
  void advanceTo(double t_s);
  double drivenUntil_s() const { return static_cast<double>(steps_.size() - 1) * kStep_s; }

  Jet chainage(double t_s) const override;

 private:
  struct Step {
    double s_m;
    double v_mps;
    double a_mps2;
    double jerk_mps3;  ///< constant over the step that starts here
  };
  struct Command {
    double effective_s;
    double speed_mps;
  };
  DriverModelConfig config_;
  std::vector<Step> steps_;
  std::deque<Command> pending_;
  double commanded_mps_ = 0.0;
};

}  // namespace monorail::navigation
