#include "monorail/navigation/driver_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

Result<Success> validate(const DriverModelConfig& c) {
  for (const auto& check : {
           requireInRange("reaction_delay_s", c.reaction_delay_s, 0.0, 10.0),
           requireInRange("response_time_s", c.response_time_s, 0.05, 30.0),
           requireInRange("max_acceleration_mps2", c.max_acceleration_mps2, 0.01, 3.0),
           requireInRange("max_deceleration_mps2", c.max_deceleration_mps2, 0.01, 5.0),
           requireInRange("max_jerk_mps3", c.max_jerk_mps3, 0.01, 20.0),
           requireInRange("min_stop_deceleration_mps2", c.min_stop_deceleration_mps2, 0.001, 5.0),
       }) {
    if (!check) return check;
  }
  return Success{};
}

DriveState driveStep(const DriverModelConfig& config, const DriveState& state, double commanded_mps,
                     double h, double* jerk_mps3) {
  double wanted = (commanded_mps - state.v_mps) / config.response_time_s;
  if (commanded_mps <= 0.0 && state.v_mps > 0.0) {
    wanted = std::min(wanted, -config.min_stop_deceleration_mps2);
  }
  wanted = std::clamp(wanted, -config.max_deceleration_mps2, config.max_acceleration_mps2);
  const double jerk =
      std::clamp((wanted - state.a_mps2) / h, -config.max_jerk_mps3, config.max_jerk_mps3);
  if (jerk_mps3 != nullptr) *jerk_mps3 = jerk;
  DriveState next{state.s_m + state.v_mps * h + state.a_mps2 * h * h / 2 + jerk * h * h * h / 6,
                  state.v_mps + state.a_mps2 * h + jerk * h * h / 2, state.a_mps2 + jerk * h};
  if (next.v_mps <= 0.0 && commanded_mps <= 0.0) {
    // Standing: the brakes hold the crane; the last step ends exactly at rest (a jump in
    // acceleration on a knot, where the IMU's quadrature splits).
    next.v_mps = 0.0;
    next.a_mps2 = 0.0;
    next.s_m = std::max(state.s_m, next.s_m);
  }
  return next;
}

double stoppingDistance_m(const DriverModelConfig& config, double speed_mps) {
  constexpr double kStep_s = 0.01;
  constexpr double kHorizon_s = 120.0;  // from cruise speed the crane is at rest well within it
  DriveState state{0.0, speed_mps, 0.0};
  double t_s = 0.0;
  while (t_s < config.reaction_delay_s - 1e-9) {
    const double h = std::min(kStep_s, config.reaction_delay_s - t_s);
    state = driveStep(config, state, speed_mps, h);
    t_s += h;
  }
  while (state.v_mps > 0.0 && t_s < kHorizon_s - 1e-9) {
    const double h = std::min(kStep_s, kHorizon_s - t_s);
    state = driveStep(config, state, 0.0, h);
    t_s += h;
  }
  return state.s_m;
}

DriverModel::DriverModel(const DriverModelConfig& config, double start_chainage_m)
    : config_(config), steps_{Step{start_chainage_m, 0.0, 0.0, 0.0}} {}

void DriverModel::command(double t_s, double speed_mps) {
  pending_.push_back({t_s + config_.reaction_delay_s, std::max(0.0, speed_mps)});
}

void DriverModel::advanceTo(double t_s) {
  while (drivenUntil_s() < t_s) {
    const double now = drivenUntil_s();
    while (!pending_.empty() && pending_.front().effective_s <= now + 1e-12) {
      commanded_mps_ = pending_.front().speed_mps;
      pending_.pop_front();
    }
    Step& step = steps_.back();
    const DriveState next = driveStep(config_, {step.s_m, step.v_mps, step.a_mps2}, commanded_mps_,
                                      kStep_s, &step.jerk_mps3);
    steps_.push_back({next.s_m, next.v_mps, next.a_mps2, 0.0});
  }
}

Jet DriverModel::chainage(double t_s) const {
  const double position = std::clamp(t_s / kStep_s, 0.0, static_cast<double>(steps_.size() - 1));
  const auto k = std::min(static_cast<std::size_t>(position), steps_.size() - 1);
  const Step& step = steps_[k];
  const double tau = (position - static_cast<double>(k)) * kStep_s;
  if (k + 1 == steps_.size()) {
    return {step.s_m, step.v_mps, step.a_mps2};
  }
  return {step.s_m + step.v_mps * tau + step.a_mps2 * tau * tau / 2 +
              step.jerk_mps3 * tau * tau * tau / 6,
          step.v_mps + step.a_mps2 * tau + step.jerk_mps3 * tau * tau / 2,
          step.a_mps2 + step.jerk_mps3 * tau};
}

}  // namespace monorail::navigation
