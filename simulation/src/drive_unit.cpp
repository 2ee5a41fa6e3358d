#include "monorail/simulation/drive_unit.hpp"

#include <algorithm>
#include <cmath>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/strapdown.hpp"
#include "monorail/navigation/validation.hpp"

namespace monorail::simulation {

namespace {

/// Below this the crane is taken to stand: no slip event starts.
constexpr double kMovingSpeed_mps = 0.05;
/// A slip event of a braking wheel (decelerating faster than this) slides; otherwise it spins.
constexpr double kBrakingDeceleration_mps2 = 0.05;

}  // namespace

navigation::Result<DriveFault> driveFaultNamed(const std::string& name) {
  if (name == "none") return DriveFault::kNone;
  if (name == "stuck") return DriveFault::kStuck;
  if (name == "runaway") return DriveFault::kRunaway;
  if (name == "dropped") return DriveFault::kDropped;
  return navigation::Error{"drive.fault: expected none, stuck, runaway or dropped, got '" + name +
                           "'"};
}

navigation::Result<navigation::Success> validate(const DriveUnitConfig& c) {
  using navigation::requireInRange;
  for (auto check : {
           requireInRange("drive.rate_hz", c.rate_hz, 1.0, 1000.0),
           requireInRange("drive.metres_per_count", c.metres_per_count, 1e-6, 1.0),
           requireInRange("drive.speed_noise_mps", c.speed_noise_mps, 0.0, 1.0),
           requireInRange("drive.scale_error_min", c.scale_error_min, -0.1, 0.1),
           requireInRange("drive.scale_error_max", c.scale_error_max, c.scale_error_min, 0.1),
           requireInRange("drive.latency_s", c.latency_s, 0.0, 1.0),
           requireInRange("drive.creep_per_mps2", c.creep_per_mps2, 0.0, 0.5),
           requireInRange("drive.slip_events_per_m", c.slip_events_per_m, 0.0, 1.0),
           requireInRange("drive.slip_event_m", c.slip_event_m, 0.0, 10.0),
           requireInRange("drive.slip_event_s", c.slip_event_s, 0.01, 10.0),
           requireInRange("drive.brake_delay_s", c.brake_delay_s, 0.0, 60.0),
           requireInRange("drive.fault_at_s", c.fault_at_s, 0.0, 1e6),
           requireInRange("drive.runaway_mps", c.runaway_mps, 0.01, 100.0),
       }) {
    if (!check) return check;
  }
  return navigation::Success{};
}

DriveUnitModel::DriveUnitModel(const DriveUnitConfig& config, std::uint64_t seed)
    : config_(config),
      engine_(seed),
      gaussian_(seed ^ 0x5DEECE66DULL),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / config.rate_hz))) {
  scale_error_ =
      config.scale_error_min + uniform() * (config.scale_error_max - config.scale_error_min);
  // Crane control's register holds whatever it counted before: wraps happen anywhere.
  first_count_ = static_cast<std::uint32_t>(engine_() >> 32);
}

double DriveUnitModel::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

std::optional<navigation::DriveReading> DriveUnitModel::read(std::int64_t t_ns,
                                                             const navigation::TrackMotion& motion,
                                                             const TrackGeometry& geometry,
                                                             double commanded_mps) {
  const double t_s = navigation::secondsFromNanoseconds(t_ns);
  const bool faulty = config_.fault != DriveFault::kNone && t_s >= config_.fault_at_s;
  if (faulty && config_.fault == DriveFault::kDropped) return std::nullopt;
  const double latch_s = std::max(0.0, t_s - config_.latency_s);
  const navigation::Jet rail = motion.chainage(latch_s);
  if (!started_) {
    started_ = true;
    rail_m_ = rail.value;
    latched_s_ = latch_s;
  }
  const double slip = slipBetween(latched_s_, latch_s, motion, geometry);
  wheel_m_ += rail.value - rail_m_ + slip;
  rail_m_ = rail.value;
  const double interval_s = latch_s - latched_s_;
  latched_s_ = latch_s;

  navigation::DriveReading reading;
  reading.t_ns = t_ns;
  reading.commanded_speed_mps = commanded_mps;
  const double counted_m = wheel_m_ * (1.0 + scale_error_);
  if (config_.reports_speed) {
    const double wheel_speed = interval_s > 0.0 ? (rail.first + slip / interval_s) : rail.first;
    reading.wheel_speed_mps =
        wheel_speed * (1.0 + scale_error_) + config_.speed_noise_mps * gaussian_.next();
  } else {
    const auto steps = static_cast<std::int64_t>(std::floor(counted_m / config_.metres_per_count));
    reading.encoder_count =
        static_cast<std::uint32_t>(first_count_ + static_cast<std::uint64_t>(steps));
  }
  if (faulty && config_.fault == DriveFault::kStuck) {
    if (!stuck_) stuck_ = reading;
    reading.encoder_count = stuck_->encoder_count;
    reading.wheel_speed_mps = stuck_->wheel_speed_mps;
  }
  if (faulty && config_.fault == DriveFault::kRunaway) {
    const double extra_m = config_.runaway_mps * (t_s - config_.fault_at_s);
    if (reading.encoder_count) {
      reading.encoder_count = static_cast<std::uint32_t>(
          *reading.encoder_count +
          static_cast<std::uint64_t>(std::floor(extra_m / config_.metres_per_count)));
    } else {
      *reading.wheel_speed_mps += config_.runaway_mps;
    }
  }
  // Crane control applies the brakes once the crane has stood a moment with no speed asked.
  if (rail.first == 0.0 && commanded_mps == 0.0) {
    if (!at_rest_since_s_) at_rest_since_s_ = t_s;
  } else {
    at_rest_since_s_.reset();
  }
  const bool braked = at_rest_since_s_ && t_s - *at_rest_since_s_ >= config_.brake_delay_s;
  reading.brake = braked ? navigation::BrakeState::kApplied : navigation::BrakeState::kReleased;
  reading.mode = braked ? navigation::DriveMode::kStopped : navigation::DriveMode::kAutomatic;
  return reading;
}

double DriveUnitModel::slipBetween(double from_s, double to_s,
                                   const navigation::TrackMotion& motion,
                                   const TrackGeometry& geometry) {
  const double dt_s = to_s - from_s;
  if (dt_s <= 0.0) return 0.0;
  const navigation::Jet middle = motion.chainage(0.5 * (from_s + to_s));
  const double speed = middle.first;
  // Gravity's pull along the rail where the drive is, from the rail's rise over a metre.
  const double s = std::clamp(middle.value, 0.5, geometry.length_m() - 0.5);
  const double sine_grade = (geometry.position_a(s + 0.5) - geometry.position_a(s - 0.5)).z();
  const double traction = middle.second + navigation::kStandardGravity_mps2 * sine_grade;
  double slip = config_.creep_per_mps2 * traction * speed * dt_s;

  if (event_left_s_ <= 0.0 && speed > kMovingSpeed_mps &&
      uniform() < config_.slip_events_per_m * speed * dt_s) {
    const double distance = -config_.slip_event_m * std::log(1.0 - uniform());
    const double sign = middle.second < -kBrakingDeceleration_mps2 ? -1.0 : 1.0;
    event_speed_mps_ = sign * distance / config_.slip_event_s;
    event_left_s_ = config_.slip_event_s;
  }
  if (event_left_s_ > 0.0) {
    const double share_s = std::min(dt_s, event_left_s_);
    event_left_s_ -= dt_s;
    slip += event_speed_mps_ * share_s;
  }
  // A sliding wheel stops turning; it does not turn backwards. The driver model never reverses
  // the crane, so the speed here is never negative.
  return std::max(slip, -speed * dt_s);
}

}  // namespace monorail::simulation
