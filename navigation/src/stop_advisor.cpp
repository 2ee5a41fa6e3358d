#include "monorail/navigation/stop_advisor.hpp"

#include <algorithm>
#include <cmath>

#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

namespace {

/// Solutions further apart than this restart the advisor's model of the crane.
constexpr double kLongestModelGap_s = 1.0;
/// How far ahead the model runs at most: a crane from cruise speed is at rest well within it.
constexpr double kPredictionHorizon_s = 120.0;
/// The prediction's step: ten of crane control's. With 1 ms a closed-loop stop of 165 s took
/// 1.25 s against 0.19 s, and the live advisor fell behind at ten times real time; the rest
/// point of a crane stopped from creep speed moves by under 0.5 mm with 10 ms (tested).
constexpr double kPredictionStep_s = 0.01;
/// Within this share above creep speed the crane counts as down to it: its first-order
/// response never quite gets there.
constexpr double kCreepReached = 1.1;

bool atRest(const DriveState& d) {
  return d.v_mps <= 0.0;
}

/// Runs the model of the crane (`drive`: t_s, state, commanded_mps) up to `end_s`, or until
/// every pending command acts and `done` holds, in steps of at most `h_s`; a step ends where a
/// command begins to act, so that the prediction does not depend on the step.
template <typename Drive, typename Pending, typename Done>
void runDrive(const DriverModelConfig& crane, Drive& drive, Pending& pending, double end_s,
              double h_s, Done done) {
  for (;;) {
    while (!pending.empty() && pending.front().effective_s <= drive.t_s + 1e-9) {
      drive.commanded_mps = pending.front().speed_mps;
      pending.pop_front();
    }
    if (drive.t_s >= end_s - 1e-9 || (pending.empty() && done(drive.state))) return;
    double h = std::min(h_s, end_s - drive.t_s);
    if (!pending.empty()) h = std::min(h, pending.front().effective_s - drive.t_s);
    drive.state = driveStep(crane, drive.state, drive.commanded_mps, h);
    drive.t_s += h;
  }
}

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
           requireInRange("approach_margin_m", c.approach_margin_m, 0.0, 1000.0),
           requireInRange("standing_speed_mps", c.standing_speed_mps, 1e-4, 0.5),
           requireInRange("interval_z", c.interval_z, 1.0, 5.0),
           requireInRange("max_creep_s", c.max_creep_s, 1.0, 3600.0),
       }) {
    if (!check) return check;
  }
  if (auto crane = validate(c.crane); !crane) return Error{"crane." + crane.error().message};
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
  const bool same = target_ && target_->id == target.id &&
                    target_->chainage_m == target.chainage_m &&
                    target_->tolerance_m == target.tolerance_m;
  if (same) return;
  target_ = target;
  forgetStop();
}

void StopAdvisor::cancelTarget() {
  target_.reset();
  forgetStop();
}

void StopAdvisor::forgetStop() {
  stop_commanded_ = false;
  creep_commanded_ = false;
  creep_expired_ = false;
}

void StopAdvisor::trackDrive(const FusedState& state) {
  const double t_s = secondsFromNanoseconds(state.t_ns);
  const double speed = std::max(state.speed_mps, 0.0);
  // A first solution, a gap or time going back: start the model from a steady crane.
  if (!drive_tracked_ || t_s <= drive_.t_s || t_s - drive_.t_s > kLongestModelGap_s) {
    drive_ = {t_s, {state.chainage_m, speed, 0.0}, last_command_mps_.value_or(speed)};
    drive_tracked_ = true;
    return;
  }
  runDrive(config_.crane, drive_, pending_, t_s, DriverModel::kStep_s,
           [](const DriveState&) { return false; });
  drive_.t_s = t_s;
  // The acceleration stays the model's: the solution's speed is too noisy to differentiate.
  drive_.state.s_m = state.chainage_m;
  drive_.state.v_mps = speed;
}

void StopAdvisor::recordCommand(double t_s, double speed_mps) {
  if (last_command_mps_ == speed_mps) return;
  pending_.push_back({t_s + config_.crane.reaction_delay_s, speed_mps});
  last_command_mps_ = speed_mps;
}

template <typename Reached>
double StopAdvisor::predictedChainage_m(double speed_mps, Reached reached) const {
  Drive drive = drive_;
  std::deque<PendingCommand> pending = pending_;
  if (last_command_mps_ != speed_mps) {
    pending.push_back({drive.t_s + config_.crane.reaction_delay_s, speed_mps});
  }
  runDrive(config_.crane, drive, pending, drive.t_s + kPredictionHorizon_s, kPredictionStep_s,
           reached);
  return drive.state.s_m;
}

double StopAdvisor::stoppingDistance_m(double speed_mps) const {
  return navigation::stoppingDistance_m(config_.crane, speed_mps);
}

bool StopAdvisor::nearTarget(double to_go_m, double speed_mps) const {
  // Farther than a crane at cruise speed runs while reacting, responding and braking at its
  // gentlest, nothing needs predicting yet.
  const DriverModelConfig& crane = config_.crane;
  const double v = std::max(speed_mps, config_.cruise_speed_mps);
  const double reach = v * (crane.reaction_delay_s + crane.response_time_s + 1.0) +
                       v * v / (2.0 * crane.min_stop_deceleration_mps2);
  return to_go_m < reach + config_.approach_margin_m + config_.creep_distance_m;
}

std::optional<double> StopAdvisor::nextTag(double chainage_m) const {
  std::optional<double> next;
  for (const SurveyedTag& tag : map_.tags()) {
    if (tag.chainage_m > chainage_m && (!next || tag.chainage_m < *next)) next = tag.chainage_m;
  }
  return next;
}

StopAdvisory StopAdvisor::advise(const FusedState& state) {
  trackDrive(state);
  const StopAdvisory advisory = decide(state);
  recordCommand(secondsFromNanoseconds(state.t_ns), advisory.advised_speed_mps);
  return advisory;
}

StopAdvisory StopAdvisor::decide(const FusedState& state) {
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
  advisory.protection_level_m = state.protection_level_m;
  const bool protected_inside = std::abs(error) + state.protection_level_m <= target.tolerance_m;

  if (state.status != NavigationStatus::kNavigating) {
    // Not to be trusted: creep on to the next tag, whose fix restores the solution, but stop
    // where the solution puts the target: a tag beyond the loading point took the crane past
    // it by the way there, 64 m in the campaign (decision 0029). It stands claiming nothing.
    advisory.phase = StopPhase::kUncertain;
    advisory.next_tag_chainage_m = nextTag(state.chainage_m);
    if (!stop_commanded_ && predictedChainage_m(0.0, atRest) >= target.chainage_m) {
      stop_commanded_ = true;
    }
    advisory.advised_speed_mps = stop_commanded_ ? 0.0 : config_.creep_speed_mps;
    return advisory;
  }
  if (error > target.tolerance_m) {
    advisory.phase = StopPhase::kOvershoot;
    return advisory;
  }
  const bool standing = std::abs(state.speed_mps) < config_.standing_speed_mps;
  if (standing && stop_commanded_) {
    if (state.standing_still && protected_inside) {
      advisory.phase = StopPhase::kHeld;
      advisory.in_tolerance = true;
      return advisory;
    }
    if (!creep_expired_ && error + config_.interval_z * sigma < -target.tolerance_m) {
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
  const bool near = nearTarget(to_go, state.speed_mps);
  if (stop_commanded_ || (near && predictedChainage_m(0.0, atRest) >= target_->chainage_m)) {
    stop_commanded_ = true;
    advisory.phase = StopPhase::kStop;
    return advisory;
  }
  const double creep = config_.creep_speed_mps;
  const auto creeping = [creep](const DriveState& d) { return d.v_mps <= kCreepReached * creep; };
  const double creep_point = target_->chainage_m - config_.creep_distance_m;
  // Where the crane, told to creep now, is down to creep speed: only while that is undecided.
  const std::optional<double> down_to_creep =
      near && !creep_commanded_ ? std::optional(predictedChainage_m(creep, creeping))
                                : std::nullopt;
  const bool braking_near =
      creep_commanded_ ||
      (down_to_creep && *down_to_creep + config_.approach_margin_m >= creep_point);
  // Near the target with a solution too loose to stop in tolerance: on at search speed to a tag
  // before the target, whose fix will tighten it; braking waits for that fix.
  const std::optional<double> tag = nextTag(state.chainage_m);
  if (braking_near && config_.interval_z * state.sigma_chainage_m > target_->tolerance_m && tag &&
      *tag < target_->chainage_m) {
    creep_commanded_ = false;
    advisory.phase = StopPhase::kUncertain;
    advisory.advised_speed_mps = config_.search_speed_mps;
    advisory.next_tag_chainage_m = tag;
    return advisory;
  }
  const double t_s = secondsFromNanoseconds(state.t_ns);
  if (down_to_creep && *down_to_creep >= creep_point) {
    creep_commanded_ = true;
    creep_since_s_ = t_s;
  }
  if (creep_commanded_ && t_s - creep_since_s_ > config_.max_creep_s) {
    creep_expired_ = true;
    stop_commanded_ = true;
    advisory.phase = StopPhase::kStop;
    return advisory;
  }
  if (creep_commanded_) {
    advisory.advised_speed_mps = creep;
    advisory.phase =
        state.speed_mps > kCreepReached * creep ? StopPhase::kBrake : StopPhase::kCreep;
  } else {
    advisory.advised_speed_mps = config_.cruise_speed_mps;
    advisory.phase = braking_near ? StopPhase::kApproach : StopPhase::kCruise;
  }
  return advisory;
}

}  // namespace monorail::navigation
