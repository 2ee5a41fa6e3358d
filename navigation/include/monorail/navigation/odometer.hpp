#pragma once
// The drive's odometer as the fusion takes it: crane control's readings turned into the mean
// speed of the drive wheel over short windows, the brake state, and the odometer's health. A
// friction wheel on a steel beam slips and slides; the fusion checks every window against the
// IMU, and an odometer that keeps disagreeing, stops counting or goes silent is excluded until
// it agrees again for a while.
#include <cstdint>
#include <optional>

#include "monorail/navigation/drive_reading.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::navigation {

/// What the crane's commissioning knows of its drive (crane.toml [drive]).
struct OdometerConfig {
  bool enabled = true;             ///< take the odometer when readings come
  double metres_per_count = 1e-3;  ///< of the encoder on a new wheel, m
  /// The wheel's scale error before the tags calibrate it, 1 sigma: wear makes a wheel count
  /// 0.1 to 1 % long.
  double scale_sigma = 0.01;
  /// How fast that scale changes as the crane goes (wear, the beam's surface): the variance it
  /// gains per metre travelled, 1/m.
  double scale_variance_per_m = 1e-10;
  /// The wheel's creep on a grade before the IMU and the tags calibrate it, 1 sigma: a
  /// friction wheel that pulls up a grade runs ahead of the rail, by about 0.1 to 0.5 % per
  /// m/s^2 of gravity's pull along it, and behind going down.
  double creep_sigma_per_mps2 = 3e-3;
  double window_s = 0.2;          ///< a mean speed is taken over at least this long
  double speed_sigma_mps = 2e-3;  ///< timing jitter, and a speed-reporting drive's noise
  /// Slip: a friction wheel that pulls creeps ahead of the rail, and behind when it brakes. As
  /// a share of the speed, always and per m/s^2 of traction (acceleration along the rail,
  /// gravity's share on a grade included).
  double slip_fraction = 2e-3;
  double slip_per_mps2 = 3e-3;
  double latency_s = 0.0;  ///< from the encoder's latch to the reading's time stamp, s
  /// Readings are taken this long after their time: one that reaches the fusion up to this
  /// late (crane control's network, a busy host) is fused as if it had come at once, so that
  /// the result does not depend on when it came.
  double delay_s = 0.2;
  double lost_after_s = 0.5;    ///< no reading this long: the stream is lost
  double fault_after_s = 0.4;   ///< disagreeing this long: the odometer is excluded
  double rejoin_after_s = 2.0;  ///< agreeing this long: it is taken again
};

Result<Success> validate(const OdometerConfig& config);

enum class OdometerStatus {
  kAbsent,         ///< no readings (IMU and tags alone)
  kInUse,          ///< its speed is fused
  kDisagrees,      ///< its last window disagreed with the IMU (slip or slide): not taken
  kStuck,          ///< counting slower than the crane moves, or not at all: excluded
  kRunaway,        ///< counting faster than the crane moves: excluded
  kLost,           ///< no reading for lost_after_s: excluded
  kFaultReported,  ///< the drive flags its encoder: excluded
};
const char* toString(OdometerStatus status);
/// A status in which the odometer is not taken until it agrees again.
bool excluded(OdometerStatus status);

/// The drive wheel's mean speed over one window, as counted (the wheel's scale not taken off).
struct WheelSpeed {
  std::int64_t start_ns = 0;   ///< its first reading's time stamp
  std::int64_t middle_ns = 0;  ///< the window's middle, the drive's latency taken off
  std::int64_t end_ns = 0;     ///< its last reading's time stamp
  double speed_mps = 0.0;
  double variance_m2ps2 = 0.0;  ///< the counts' resolution and timing, (m/s)^2
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, WheelSpeed& w) {
  a(w.start_ns, w.middle_ns, w.end_ns, w.speed_mps, w.variance_m2ps2);
}

class Odometer {
 public:
  explicit Odometer(const OdometerConfig& config);

  /// One reading, in time order; one not after the last is refused.
  Result<Success> add(const DriveReading& reading);
  /// The window that the last reading closed, once.
  std::optional<WheelSpeed> takeSpeed();

  /// The fusion's verdict on a window: whether it agreed with the IMU, and the IMU's speed
  /// along the rail then (the rail point's).
  void judge(const WheelSpeed& speed, bool agreed, double navigation_speed_mps);
  /// At every update: notices a stream that stopped.
  void checkStream(std::int64_t t_ns);

  OdometerStatus status() const { return status_; }
  /// The brakes applied, by a reading no older than lost_after_s, and (unless it is excluded)
  /// the wheel not turning over `still_s`.
  bool brakeHolds(std::int64_t t_ns, double still_s) const;
  bool brakeApplied() const { return last_ && last_->brake == BrakeState::kApplied; }

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(status_, last_, window_start_, window_distance_m_, window_readings_, closed_, last_turn_ns_,
      disagreeing_since_ns_, agreeing_since_ns_);
  }

 private:
  void startWindow(const DriveReading& reading);
  void extendWindow(const DriveReading& previous, const DriveReading& reading);
  /// The window that `reading` closes, `window_s` long, becomes the speed to take.
  void closeWindow(const DriveReading& reading, double window_s);
  void judgeExcluded(const WheelSpeed& speed, bool agreed);

  OdometerConfig config_;
  OdometerStatus status_ = OdometerStatus::kAbsent;
  std::optional<DriveReading> last_;
  std::optional<DriveReading> window_start_;
  double window_distance_m_ = 0.0;  ///< wheel speeds summed over the window, for speed drives
  int window_readings_ = 0;
  std::optional<WheelSpeed> closed_;
  std::int64_t last_turn_ns_ = 0;  ///< the wheel last turned then
  std::optional<std::int64_t> disagreeing_since_ns_;
  std::optional<std::int64_t> agreeing_since_ns_;  ///< while excluded
};

}  // namespace monorail::navigation
