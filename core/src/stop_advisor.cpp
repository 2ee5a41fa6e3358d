#include "monorail/core/stop_advisor.hpp"

#include <algorithm>
#include <cmath>

#include "monorail/core/validation.hpp"

namespace monorail::core {

namespace {

/// Standard normal cumulative distribution.
double normalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

}  // namespace

Result<Success> validate(const StopAdvisorConfig& c) {
  for (auto check : {
           requireInRange("cruise_speed_mps", c.cruise_speed_mps, 0.05, 10.0),
           requireInRange("creep_speed_mps", c.creep_speed_mps, 0.01, c.cruise_speed_mps),
           requireInRange("search_speed_mps", c.search_speed_mps, c.creep_speed_mps,
                          c.cruise_speed_mps),
           requireInRange("creep_distance_m", c.creep_distance_m, 0.05, 100.0),
           requireInRange("braking_mps2", c.braking_mps2, 0.01, 5.0),
           requireInRange("stop_braking_mps2", c.stop_braking_mps2, 0.01, 5.0),
           requireInRange("reaction_delay_s", c.reaction_delay_s, 0.0, 10.0),
           requireInRange("jerk_limit_mps3", c.jerk_limit_mps3, 0.01, 50.0),
           requireInRange("approach_margin_m", c.approach_margin_m, 0.0, 1000.0),
           requireInRange("standing_speed_mps", c.standing_speed_mps, 1e-4, 0.5),
           requireInRange("interval_z", c.interval_z, 1.0, 5.0),
       }) {
    if (!check) return check;
  }
  return Success{};
}

const char* toString(StopPhase phase) {
  switch (phase) {
    case StopPhase::kIdle:
      return "idle";
    case StopPhase::kCruise:
      return "cruise";
    case StopPhase::kApproach:
      return "approach";
    case StopPhase::kBrake:
      return "brake";
    case StopPhase::kCreep:
      return "creep";
    case StopPhase::kStop:
      return "stop";
    case StopPhase::kHeld:
      return "held";
    case StopPhase::kOvershoot:
      return "overshoot";
    case StopPhase::kUncertain:
      return "uncertain";
    case StopPhase::kNoPose:
      return "no-pose";
  }
  return "unknown";
}

StopAdvisor::StopAdvisor(const TrackMap& map, const StopAdvisorConfig& config)
    : map_(map), config_(config) {}

StopAdvisory StopAdvisor::withoutPose(std::int64_t t_ns) {
  StopAdvisory advisory;
  advisory.t_ns = t_ns;
  if (target_) advisory.target_id = target_->id;
  advisory.phase = StopPhase::kNoPose;
  return advisory;
}

void StopAdvisor::setTarget(const StopTarget& target) {
  target_ = target;
  stop_commanded_ = false;
}

void StopAdvisor::cancelTarget() {
  target_.reset();
  stop_commanded_ = false;
}

double StopAdvisor::stoppingDistance_m(double speed_mps, double braking_mps2) const {
  const double v = std::max(speed_mps, 0.0);
  const double j = config_.jerk_limit_mps3;
  const double reaction = v * config_.reaction_delay_s;
  // The braking ramps up at the jerk limit; a slow crane stops within the ramp.
  const double ramp_s = braking_mps2 / j;
  const double ramp_speed_loss = 0.5 * j * ramp_s * ramp_s;
  if (v <= ramp_speed_loss) {
    const double t = std::sqrt(2.0 * v / j);
    return reaction + 2.0 / 3.0 * v * t;
  }
  const double ramp = v * ramp_s - j * ramp_s * ramp_s * ramp_s / 6.0;
  const double after = v - ramp_speed_loss;
  return reaction + ramp + after * after / (2.0 * braking_mps2);
}

double StopAdvisor::speedToStopWithin(double distance_m, double braking_mps2) const {
  // The stopping distance grows with speed: bisect.
  double low = 0.0;
  double high = 2.0 * config_.cruise_speed_mps;
  if (stoppingDistance_m(high, braking_mps2) <= distance_m) return high;
  for (int i = 0; i < 50; ++i) {
    const double middle = 0.5 * (low + high);
    (stoppingDistance_m(middle, braking_mps2) <= distance_m ? low : high) = middle;
  }
  return low;
}

std::optional<double> StopAdvisor::nextTag(double chainage_m) const {
  std::optional<double> next;
  for (const SurveyedTag& tag : map_.tags()) {
    if (tag.chainage_m > chainage_m && (!next || tag.chainage_m < *next)) next = tag.chainage_m;
  }
  return next;
}

StopAdvisory StopAdvisor::advise(const FusedState& state) {
  StopAdvisory advisory;
  advisory.t_ns = state.t_ns;
  if (!target_) return advisory;
  const StopTarget& target = *target_;
  advisory.target_id = target.id;
  const double to_go = target.chainage_m - state.chainage_m;
  advisory.distance_to_go_m = to_go;
  const double error = -to_go;
  const double sigma = std::max(state.sigma_chainage_m, 1e-9);
  advisory.confidence = normalCdf((target.tolerance_m - error) / sigma) -
                        normalCdf((-target.tolerance_m - error) / sigma);
  const bool interval_inside = std::abs(error) + config_.interval_z * sigma <= target.tolerance_m;

  if (state.status != NavigationStatus::kNavigating) {
    // Not to be trusted: creep on to the next tag, whose fix restores the solution.
    advisory.phase = StopPhase::kUncertain;
    advisory.advised_speed_mps = config_.creep_speed_mps;
    advisory.next_tag_chainage_m = nextTag(state.chainage_m);
    return advisory;
  }
  if (error > target.tolerance_m) {
    advisory.phase = StopPhase::kOvershoot;
    return advisory;
  }
  const bool standing = std::abs(state.speed_mps) < config_.standing_speed_mps;
  if (standing && stop_commanded_) {
    if (interval_inside) {
      advisory.phase = StopPhase::kHeld;
      advisory.in_tolerance = true;
      return advisory;
    }
    if (error + config_.interval_z * sigma < -target.tolerance_m) {
      stop_commanded_ = false;  // surely short of it: creep on
    } else {
      advisory.phase = StopPhase::kStop;  // at rest where it should be, but unconfirmed
      return advisory;
    }
  }
  return moving(state, advisory);
}

StopAdvisory StopAdvisor::moving(const FusedState& state, StopAdvisory advisory) {
  const double to_go = advisory.distance_to_go_m;
  const double speed = std::max(state.speed_mps, 0.0);
  // From creep speed the drive stops gently; faster (off the curve) it brakes in earnest.
  const double braking =
      speed > 1.5 * config_.creep_speed_mps ? config_.braking_mps2 : config_.stop_braking_mps2;
  if (stop_commanded_ || to_go <= stoppingDistance_m(speed, braking)) {
    stop_commanded_ = true;
    advisory.phase = StopPhase::kStop;
    return advisory;
  }
  const double braking_to_creep = to_go - config_.creep_distance_m;
  if (braking_to_creep <= 0.0) {
    advisory.phase = StopPhase::kCreep;
    advisory.advised_speed_mps = config_.creep_speed_mps;
    return advisory;
  }
  // The fastest speed that can still come down to creep speed by the creep point: reaction at
  // the present speed, then braking, v t_r + (v^2 - c^2) / 2a = d. Never below creep speed:
  // near the creep point the curve asks for less (a reaction at speed leaves no room), and a
  // crane crawling at 2 cm/s shakes no more than one standing, so its navigation took it for
  // standing, held its speed at zero, and lost metres.
  const double a = config_.braking_mps2;
  const double t_r = config_.reaction_delay_s;
  const double c = config_.creep_speed_mps;
  const double allowed =
      std::max(c, -a * t_r + std::sqrt(a * a * t_r * t_r + c * c + 2.0 * a * braking_to_creep));
  advisory.advised_speed_mps = std::min(config_.cruise_speed_mps, allowed);
  const double braking_distance =
      config_.cruise_speed_mps * t_r +
      (config_.cruise_speed_mps * config_.cruise_speed_mps - c * c) / (2.0 * a);
  if (allowed < config_.cruise_speed_mps) {
    advisory.phase = StopPhase::kBrake;
  } else if (braking_to_creep < braking_distance + config_.approach_margin_m) {
    advisory.phase = StopPhase::kApproach;
  } else {
    advisory.phase = StopPhase::kCruise;
  }
  // Near the target with a solution too loose to stop in tolerance: creep on to a tag before
  // the target, whose fix will tighten it.
  const double sigma = state.sigma_chainage_m;
  const std::optional<double> tag = nextTag(state.chainage_m);
  if (advisory.phase != StopPhase::kCruise && config_.interval_z * sigma > target_->tolerance_m &&
      tag && *tag < target_->chainage_m) {
    advisory.phase = StopPhase::kUncertain;
    advisory.advised_speed_mps = std::min(advisory.advised_speed_mps, config_.search_speed_mps);
    advisory.next_tag_chainage_m = tag;
  }
  return advisory;
}

}  // namespace monorail::core
