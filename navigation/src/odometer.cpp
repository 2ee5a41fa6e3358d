#include "monorail/navigation/odometer.hpp"

#include <cmath>
#include <string>

#include "monorail/navigation/strapdown.hpp"
#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

namespace {

std::int64_t nanoseconds(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * kNanosecondsPerSecond));
}

/// Counts from `from` to `to` across a wrap: the encoder's register is 32 bits.
std::int64_t countsBetween(std::uint32_t from, std::uint32_t to) {
  return static_cast<std::int32_t>(to - from);
}

}  // namespace

Result<Success> validate(const OdometerConfig& c) {
  for (auto check : {
           requireInRange("metres_per_count", c.metres_per_count, 1e-6, 1.0),
           requireInRange("scale_sigma", c.scale_sigma, 1e-6, 0.2),
           requireInRange("scale_variance_per_m", c.scale_variance_per_m, 0.0, 1e-4),
           requireInRange("creep_sigma_per_mps2", c.creep_sigma_per_mps2, 0.0, 0.1),
           requireInRange("window_s", c.window_s, 0.01, 5.0),
           requireInRange("speed_sigma_mps", c.speed_sigma_mps, 1e-5, 1.0),
           requireInRange("slip_fraction", c.slip_fraction, 0.0, 0.5),
           requireInRange("slip_per_mps2", c.slip_per_mps2, 0.0, 1.0),
           requireInRange("latency_s", c.latency_s, 0.0, 1.0),
           requireInRange("delay_s", c.delay_s, 0.0, 2.0),
           requireInRange("lost_after_s", c.lost_after_s, 0.05, 10.0),
           requireInRange("fault_after_s", c.fault_after_s, 0.0, 10.0),
           requireInRange("rejoin_after_s", c.rejoin_after_s, 0.0, 600.0),
       }) {
    if (!check) return check;
  }
  if (c.lost_after_s <= c.window_s) {
    return Error{"lost_after_s: expected more than window_s (" + std::to_string(c.window_s) +
                 " s), got " + std::to_string(c.lost_after_s)};
  }
  return Success{};
}

const char* toString(OdometerStatus status) {
  switch (status) {
    case OdometerStatus::kAbsent:
      return "absent";
    case OdometerStatus::kInUse:
      return "in-use";
    case OdometerStatus::kDisagrees:
      return "disagrees";
    case OdometerStatus::kStuck:
      return "stuck";
    case OdometerStatus::kRunaway:
      return "runaway";
    case OdometerStatus::kLost:
      return "lost";
    case OdometerStatus::kFaultReported:
      return "fault-reported";
  }
  return "unknown";
}

bool excluded(OdometerStatus status) {
  return status == OdometerStatus::kStuck || status == OdometerStatus::kRunaway ||
         status == OdometerStatus::kLost || status == OdometerStatus::kFaultReported;
}

Odometer::Odometer(const OdometerConfig& config) : config_(config) {}

Result<Success> Odometer::add(const DriveReading& reading) {
  if (!config_.enabled) return Success{};
  const std::string at = "drive reading at " + std::to_string(reading.t_ns) + " ns: ";
  if (last_ && reading.t_ns <= last_->t_ns) {
    return Error{at + "not after the last one, at " + std::to_string(last_->t_ns) + " ns"};
  }
  if (!std::isfinite(reading.commanded_speed_mps)) {
    return Error{at + "commanded_speed_mps is not finite"};
  }
  if (reading.wheel_speed_mps && !std::isfinite(*reading.wheel_speed_mps)) {
    return Error{at + "wheel_speed_mps is not finite"};
  }
  const bool gap = last_ && reading.t_ns - last_->t_ns > nanoseconds(config_.lost_after_s);
  const std::optional<DriveReading> previous = last_;
  last_ = reading;
  if (!reading.encoder_count && !reading.wheel_speed_mps) return Success{};  // brakes only
  if ((reading.fault_flags & kDriveFaultEncoder) != 0) {
    status_ = OdometerStatus::kFaultReported;
    agreeing_since_ns_.reset();
    window_start_.reset();
    return Success{};
  }
  if (status_ == OdometerStatus::kAbsent) status_ = OdometerStatus::kInUse;
  const bool same_kind =
      window_start_ && previous &&
      window_start_->encoder_count.has_value() == reading.encoder_count.has_value() &&
      previous->encoder_count.has_value() == reading.encoder_count.has_value();
  if (gap || !same_kind) {
    startWindow(reading);
    return Success{};
  }
  extendWindow(*previous, reading);
  const double window_s = secondsFromNanoseconds(reading.t_ns - window_start_->t_ns);
  if (window_s >= config_.window_s - 1e-9) closeWindow(reading, window_s);
  return Success{};
}

void Odometer::extendWindow(const DriveReading& previous, const DriveReading& reading) {
  if (reading.wheel_speed_mps) {
    const double dt_s = secondsFromNanoseconds(reading.t_ns - previous.t_ns);
    window_distance_m_ +=
        0.5 * (*reading.wheel_speed_mps + previous.wheel_speed_mps.value_or(0.0)) * dt_s;
  }
  ++window_readings_;
  const bool turned = reading.encoder_count
                          ? *reading.encoder_count != *previous.encoder_count
                          : std::abs(*reading.wheel_speed_mps) > 3.0 * config_.speed_sigma_mps;
  if (turned) last_turn_ns_ = reading.t_ns;
}

void Odometer::closeWindow(const DriveReading& reading, double window_s) {
  WheelSpeed speed;
  speed.start_ns = window_start_->t_ns;
  speed.end_ns = reading.t_ns;
  speed.middle_ns = window_start_->t_ns + (reading.t_ns - window_start_->t_ns) / 2 -
                    nanoseconds(config_.latency_s);
  const double timing = config_.speed_sigma_mps * config_.speed_sigma_mps;
  if (reading.encoder_count) {
    const double distance =
        static_cast<double>(countsBetween(*window_start_->encoder_count, *reading.encoder_count)) *
        config_.metres_per_count;
    speed.speed_mps = distance / window_s;
    // Either end of the window is off by up to a count, uniformly.
    const double resolution = config_.metres_per_count / window_s;
    speed.variance_m2ps2 = 2.0 * resolution * resolution / 12.0 + timing;
  } else {
    speed.speed_mps = window_distance_m_ / window_s;
    speed.variance_m2ps2 = timing / window_readings_;
  }
  closed_ = speed;
  startWindow(reading);
}

void Odometer::startWindow(const DriveReading& reading) {
  window_start_ = reading;
  window_distance_m_ = 0.0;
  window_readings_ = 0;
}

std::optional<WheelSpeed> Odometer::takeSpeed() {
  std::optional<WheelSpeed> speed;
  speed.swap(closed_);
  return speed;
}

void Odometer::judge(const WheelSpeed& speed, bool agreed, double navigation_speed_mps) {
  if (excluded(status_)) return judgeExcluded(speed, agreed);
  if (agreed) {
    disagreeing_since_ns_.reset();
    status_ = OdometerStatus::kInUse;
    return;
  }
  if (!disagreeing_since_ns_) disagreeing_since_ns_ = speed.start_ns;
  status_ = OdometerStatus::kDisagrees;
  // Slip and slide pass within a fraction of a second; an odometer that disagrees for longer
  // is not counting the crane's motion.
  if (speed.end_ns - *disagreeing_since_ns_ >= nanoseconds(config_.fault_after_s) - 1) {
    status_ = std::abs(speed.speed_mps) < std::abs(navigation_speed_mps) ? OdometerStatus::kStuck
                                                                         : OdometerStatus::kRunaway;
    disagreeing_since_ns_.reset();
    agreeing_since_ns_.reset();
  }
}

void Odometer::judgeExcluded(const WheelSpeed& speed, bool agreed) {
  if (!agreed) {
    agreeing_since_ns_.reset();
    return;
  }
  if (!agreeing_since_ns_) agreeing_since_ns_ = speed.start_ns;
  if (speed.end_ns - *agreeing_since_ns_ >= nanoseconds(config_.rejoin_after_s) - 1) {
    status_ = OdometerStatus::kInUse;
    agreeing_since_ns_.reset();
  }
}

void Odometer::checkStream(std::int64_t t_ns) {
  if (status_ == OdometerStatus::kAbsent || !last_) return;
  if (t_ns - last_->t_ns <= nanoseconds(config_.lost_after_s)) return;
  status_ = OdometerStatus::kLost;
  disagreeing_since_ns_.reset();
  agreeing_since_ns_.reset();
  window_start_.reset();
}

bool Odometer::brakeHolds(std::int64_t t_ns, double still_s) const {
  if (!last_ || last_->brake != BrakeState::kApplied) return false;
  if ((last_->fault_flags & kDriveFaultBrake) != 0) return false;
  if (t_ns - last_->t_ns > nanoseconds(config_.lost_after_s)) return false;
  // An odometer that counts is believed over the brake: a braked crane that slides moves.
  const bool counts = status_ == OdometerStatus::kInUse || status_ == OdometerStatus::kDisagrees;
  return !counts || t_ns - last_turn_ns_ >= nanoseconds(still_s);
}

}  // namespace monorail::navigation
