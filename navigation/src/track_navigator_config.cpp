#include "monorail/navigation/track_navigator_config.hpp"

#include "monorail/navigation/strapdown.hpp"
#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

Result<Success> validate(const TrackNavigatorConfig& c) {
  for (auto check : {
           requireInRange("init_chainage_sigma_m", c.init_chainage_sigma_m, 1e-4, 100.0),
           requireInRange("align_s", c.align_s, 1.0, 3600.0),
           requireInRange("standing_sway_sigma_mps", c.standing_sway_sigma_mps, 1e-6, 1.0),
           requireInRange("standing_sway_sigma_m", c.standing_sway_sigma_m, 1e-6, 1.0),
           requireInRange("subsamples", c.subsamples, 1.0, kMaxSubsamples),
           requireInRange("lookahead", c.lookahead, 1.0, kMaxLookahead),
           requireInRange("hang_m", c.hang_m, 0.0, 5.0),
           requireInRange("bias_margin", c.bias_margin, 1.0, 10.0),
           requireInRange("vibration_bias_walk", c.vibration_bias_walk, 0.0, 1.0),
           requireInRange("cross_track_sigma_m", c.cross_track_sigma_m, 1e-4, 10.0),
           requireInRange("vertical_sigma_m", c.vertical_sigma_m, 1e-4, 10.0),
           requireInRange("across_velocity_sigma_mps", c.across_velocity_sigma_mps, 1e-5, 10.0),
           requireInRange("vertical_velocity_sigma_mps", c.vertical_velocity_sigma_mps, 1e-5, 10.0),
           requireInRange("constraint_interval_s", c.constraint_interval_s, 0.0, 60.0),
           requireInRange("still_window_s", c.still_window_s, 0.05, 10.0),
           requireInRange("slowest_creep_mps", c.slowest_creep_mps, 1e-3, 1.0),
           requireInRange("still_acceleration_mps2", c.still_acceleration_mps2, 1e-4, 1.0),
           requireInRange("zero_velocity_sigma_mps", c.zero_velocity_sigma_mps, 1e-6, 1.0),
           requireInRange("fix_gate", c.fix_gate, 1.0, 1e6),
           requireInRange("integrity_rejections", c.integrity_rejections, 1.0, 100.0),
       }) {
    if (!check) return check;
  }
  if (auto imu = validate(c.imu); !imu) return imu;
  if (auto integrity = validate(c.integrity); !integrity) return integrity;
  if (auto pass = validate(c.pass); !pass) return Error{"pass." + pass.error().message};
  if (auto odometer = validate(c.odometer); !odometer) {
    return Error{"odometer." + odometer.error().message};
  }
  return Success{};
}

ImuNoise filterNoise(const TrackNavigatorConfig& config) {
  ImuNoise noise = siUnits(config.imu);
  const double margin = config.bias_margin;
  noise.gyro_turn_on_radps *= margin;
  noise.accel_turn_on_mps2 *= margin;
  noise.gyro_instability_radps *= margin;
  noise.accel_instability_mps2 *= margin;
  return noise;
}

}  // namespace monorail::navigation
