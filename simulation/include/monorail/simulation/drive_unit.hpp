#pragma once
// The crane's drive as crane control sees it: friction wheels pressed against the steel beam,
// an encoder on them, and the brakes. The wheel creeps ahead of the rail when it pulls
// (accelerating, climbing) and behind when it brakes, slips or slides outright now and then on
// a wet or greasy beam, and counts long by its wear; the encoder counts whole steps and is read
// a little late. Faults: an encoder stuck at its count, one that runs away, a stream that stops.
#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "monorail/navigation/drive_reading.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_motion.hpp"
#include "monorail/simulation/imu_error_model.hpp"
#include "monorail/simulation/track_geometry.hpp"

namespace monorail::simulation {

enum class DriveFault { kNone, kStuck, kRunaway, kDropped };
navigation::Result<DriveFault> driveFaultNamed(const std::string& name);

struct DriveUnitConfig {
  bool enabled = true;             ///< crane control reports the drive
  double rate_hz = 50.0;           ///< readings per second
  double metres_per_count = 1e-3;  ///< the encoder's step on a new wheel
  bool reports_speed = false;      ///< a drive that reports wheel speed instead of counts
  double speed_noise_mps = 2e-3;   ///< of a reported speed, 1 sigma
  /// Wear: each run's wheel counts long by a share drawn uniformly from this range.
  double scale_error_min = 1e-3;
  double scale_error_max = 1e-2;
  double latency_s = 5e-3;  ///< from the latch to the reading's time stamp
  /// Creep: the wheel's slip as a share of the speed, per m/s^2 of traction (acceleration
  /// along the rail with gravity's share on the grade); ahead when pulling, behind braking.
  double creep_per_mps2 = 2e-3;
  /// Slip and slide events on a wet or greasy beam: how often (per metre travelled), how far
  /// the wheel goes wrong in one (exponential, mean), and over how long.
  double slip_events_per_m = 0.0;
  double slip_event_m = 0.05;
  double slip_event_s = 0.5;
  double brake_delay_s = 0.5;  ///< crane control applies the brakes this long after standing
  DriveFault fault = DriveFault::kNone;
  double fault_at_s = 60.0;  ///< sensor time of the fault
  double runaway_mps = 3.0;  ///< what a runaway count adds
};

navigation::Result<navigation::Success> validate(const DriveUnitConfig& config);

class DriveUnitModel {
 public:
  /// `config` must be valid.
  DriveUnitModel(const DriveUnitConfig& config, std::uint64_t seed);

  std::int64_t period_ns() const { return period_ns_; }
  double scaleError() const { return scale_error_; }
  /// The reading stamped t_ns (readings in order, every period), from the drive unit's motion
  /// up to its latch, t_ns - latency; none when the stream has dropped.
  std::optional<navigation::DriveReading> read(std::int64_t t_ns,
                                               const navigation::TrackMotion& motion,
                                               const TrackGeometry& geometry, double commanded_mps);

 private:
  /// How far the wheel slips between two latches, beyond the rail's distance.
  double slipBetween(double from_s, double to_s, const navigation::TrackMotion& motion,
                     const TrackGeometry& geometry);
  double uniform();

  DriveUnitConfig config_;
  std::mt19937_64 engine_;
  GaussianSource gaussian_;
  std::int64_t period_ns_;
  double scale_error_ = 0.0;
  std::uint32_t first_count_ = 0;
  double latched_s_ = 0.0;        ///< the last latch
  double rail_m_ = 0.0;           ///< chainage at the last latch
  double wheel_m_ = 0.0;          ///< the wheel's travel to it, slip included
  double event_left_s_ = 0.0;     ///< of a slip or slide under way
  double event_speed_mps_ = 0.0;  ///< its slip speed, signed
  std::optional<double> at_rest_since_s_;
  bool started_ = false;
  std::optional<navigation::DriveReading> stuck_;  ///< what a stuck encoder keeps saying
};

}  // namespace monorail::simulation
