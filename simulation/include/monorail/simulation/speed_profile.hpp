#pragma once
// The crane's planned motion along the rail: stand, accelerate, cruise, brake, stand. The
// acceleration and braking phases are raised cosines, so acceleration and jerk are continuous:
// a real drive ramps its torque, and the IMU's increments stay smooth.
#include "monorail/navigation/jet.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_motion.hpp"

namespace monorail::simulation {

struct SpeedProfileConfig {
  double start_chainage_m = 10.0;
  double start_dwell_s = 10.0;
  double cruise_speed_mps = 2.0;        ///< the paper's case
  double peak_acceleration_mps2 = 0.3;  ///< hydraulic drive of a loaded train
  double peak_deceleration_mps2 = 0.5;  ///< service braking
  double cruise_distance_m = 200.0;
  double end_dwell_s = 10.0;
};

navigation::Result<navigation::Success> validate(const SpeedProfileConfig& config);

class SpeedProfile final : public navigation::TrackMotion {
 public:
  explicit SpeedProfile(const SpeedProfileConfig& config);  ///< config must be valid
  /// Chainage at time t with speed and acceleration as its derivatives.
  navigation::Jet chainage(double t_s) const override;
  double duration_s() const { return end_dwell_start_s_ + config_.end_dwell_s; }
  double end_chainage_m() const;

 private:
  SpeedProfileConfig config_;
  double accelerate_s_;
  double cruise_start_s_;
  double brake_start_s_;
  double brake_s_;
  double end_dwell_start_s_;
};

}  // namespace monorail::simulation
