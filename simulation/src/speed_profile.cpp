#include "monorail/simulation/speed_profile.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "monorail/navigation/validation.hpp"

namespace monorail::simulation {

namespace {

/// A raised-cosine speed change from 0 by `peak / 2 * duration`, at time tau into it:
/// a = peak (1 - cos(2 pi tau / T)) / 2.
navigation::Jet raisedCosine(double tau, double duration, double peak) {
  const double w = 2.0 * std::numbers::pi / duration;
  const double distance = 0.5 * peak * (0.5 * tau * tau - (1.0 - std::cos(w * tau)) / (w * w));
  const double speed = 0.5 * peak * (tau - std::sin(w * tau) / w);
  const double acceleration = 0.5 * peak * (1.0 - std::cos(w * tau));
  return {distance, speed, acceleration};
}

}  // namespace

navigation::Result<navigation::Success> validate(const SpeedProfileConfig& c) {
  for (const auto& check : {
           navigation::requireInRange("start_chainage_m", c.start_chainage_m, 0.0, 1e6),
           navigation::requireInRange("start_dwell_s", c.start_dwell_s, 0.0, 1e5),
           navigation::requireInRange("cruise_speed_mps", c.cruise_speed_mps, 0.01, 10.0),
           navigation::requireInRange("peak_acceleration_mps2", c.peak_acceleration_mps2, 0.01,
                                      3.0),
           navigation::requireInRange("peak_deceleration_mps2", c.peak_deceleration_mps2, 0.01,
                                      5.0),
           navigation::requireInRange("cruise_distance_m", c.cruise_distance_m, 0.0, 1e6),
           navigation::requireInRange("end_dwell_s", c.end_dwell_s, 0.0, 1e5),
       }) {
    if (!check) return check;
  }
  return navigation::Success{};
}

SpeedProfile::SpeedProfile(const SpeedProfileConfig& config) : config_(config) {
  // A raised cosine of peak a reaches speed v in 2 v / a.
  accelerate_s_ = 2.0 * config.cruise_speed_mps / config.peak_acceleration_mps2;
  brake_s_ = 2.0 * config.cruise_speed_mps / config.peak_deceleration_mps2;
  cruise_start_s_ = config.start_dwell_s + accelerate_s_;
  brake_start_s_ = cruise_start_s_ + config.cruise_distance_m / config.cruise_speed_mps;
  end_dwell_start_s_ = brake_start_s_ + brake_s_;
}

double SpeedProfile::end_chainage_m() const {
  return chainage(duration_s()).value;
}

navigation::Jet SpeedProfile::chainage(double t_s) const {
  const double v = config_.cruise_speed_mps;
  const double accelerate_distance = 0.5 * v * accelerate_s_;
  const double brake_distance = 0.5 * v * brake_s_;
  const double s0 = config_.start_chainage_m;
  if (t_s <= config_.start_dwell_s) {
    return {s0, 0.0, 0.0};
  }
  if (t_s < cruise_start_s_) {
    const navigation::Jet ramp =
        raisedCosine(t_s - config_.start_dwell_s, accelerate_s_, config_.peak_acceleration_mps2);
    return {s0 + ramp.value, ramp.first, ramp.second};
  }
  const double cruise_s0 = s0 + accelerate_distance;
  if (t_s < brake_start_s_) {
    return {cruise_s0 + v * (t_s - cruise_start_s_), v, 0.0};
  }
  const double brake_s0 = cruise_s0 + config_.cruise_distance_m;
  if (t_s < end_dwell_start_s_) {
    const double tau = t_s - brake_start_s_;
    const navigation::Jet ramp = raisedCosine(tau, brake_s_, config_.peak_deceleration_mps2);
    return {brake_s0 + v * tau - ramp.value, v - ramp.first, -ramp.second};
  }
  return {brake_s0 + brake_distance, 0.0, 0.0};
}

}  // namespace monorail::simulation
