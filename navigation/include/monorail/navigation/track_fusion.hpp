#pragma once
// The fusion half of the track navigation, as the RFID fusion service runs it: the 15-state
// error filter propagated with each strapdown update (inertial_navigator.hpp), updated with
// the rail's constraints (the cab hangs below the rail and moves only along it), zero-velocity
// updates when the crane stands and fixes from the tags it passes, and fed back as a corrected
// state and calibration that the strapdown takes before its next update.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "monorail/navigation/alignment.hpp"
#include "monorail/navigation/drive_reading.hpp"
#include "monorail/navigation/inertial_navigator.hpp"
#include "monorail/navigation/integrity.hpp"
#include "monorail/navigation/odometer.hpp"
#include "monorail/navigation/rfid_pass.hpp"
#include "monorail/navigation/strapdown.hpp"
#include "monorail/navigation/track_filter.hpp"
#include "monorail/navigation/track_map.hpp"
#include "monorail/navigation/track_navigator_config.hpp"

namespace monorail::navigation {

enum class NavigationStatus {
  kAligning,       ///< standing, learning attitude and biases; no solution yet
  kNavigating,     ///< the fused solution, its sigma honest
  kIntegrityLost,  ///< consecutive fixes disagreed with it: do not trust the chainage
};
const char* toString(NavigationStatus status);

/// The fused solution after one strapdown update.
struct FusedState {
  std::int64_t t_ns = 0;
  NavigationStatus status = NavigationStatus::kAligning;
  bool standing_still = false;
  double chainage_m = 0.0;
  double speed_mps = 0.0;  ///< along the rail, positive towards increasing chainage
  double sigma_chainage_m = 0.0;
  /// Along the rail: the true chainage lies outside chainage_m +- this with at most the
  /// configured integrity risk.
  double protection_level_m = 0.0;
  double sigma_speed_mps = 0.0;
  OdometerStatus odometer = OdometerStatus::kAbsent;
  bool brake_applied = false;  ///< as the drive last reported it
                               /// The odometer's errors as estimated, and their sigmas.
  OdometerErrors odometer_errors;
  OdometerErrors sigma_odometer_errors;
  Geodetic position;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
};

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, FusedState& s) {
  a(s.t_ns, s.status, s.standing_still, s.chainage_m, s.speed_mps, s.sigma_chainage_m,
    s.protection_level_m, s.sigma_speed_mps, s.odometer, s.brake_applied, s.odometer_errors,
    s.sigma_odometer_errors, s.position, s.v_n, s.q_nb);
}

/// One tag fix as the filter judged it.
struct FixRecord {
  RfidFix fix;
  std::int64_t applied_t_ns = 0;  ///< when the filter took it (after the burst closed)
  MeasurementRecord<1> record;
  bool reacquired = false;  ///< taken after a loss of integrity, agreeing with the fix before
};

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, FixRecord& r) {
  a(r.fix, r.applied_t_ns, r.record, r.reacquired);
}

/// What the strapdown takes back after an update.
struct NavigationCorrection {
  EarthNavState state;
  ImuCalibration calibration;
};

class TrackFusion {
 public:
  /// `map` must outlive the fusion; `config` must be valid.
  TrackFusion(const TrackMap& map, const TrackNavigatorConfig& config);

  /// Starts, or starts again after the strapdown aligned anew, with the crane standing at
  /// `chainage_m`, known to `sigma_m`: attitude, velocity and biases keep what the alignment
  /// found, the position is moved onto the rail there. Reads not yet taken and passes under
  /// way are dropped: they were timed by the solution before.
  NavigationCorrection start(const AlignmentResult& alignment, double chainage_m, double sigma_m);
  bool started() const { return filter_.has_value(); }
  /// One strapdown update, after start.
  NavigationCorrection update(const InertialUpdate& update);
  /// One RFID read, in any order against the updates: it is taken at the first update at or
  /// after its time, so the result does not depend on when it arrived. Reads before the
  /// start are dropped: there is no chainage yet to time a pass by.
  void addRead(const RfidRead& read);
  /// One reading of the drive, in any order against the updates, as reads are; before the
  /// start too. The start drops those before its time.
  void addDrive(const DriveReading& reading);

  const FusedState& latest() const { return latest_; }
  std::vector<FixRecord> takeFixRecords();
  std::vector<RfidEvent> takeRfidEvents();
  /// Why drive readings were refused since the last call (out of order, not finite).
  std::vector<std::string> takeDriveErrors();

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    bool started = filter_.has_value();
    a(passes_, started);
    if (!started) filter_.reset();
    if (started && !filter_) emplaceFilter();
    if (filter_) a(*filter_);
    a(calibration_, last_constraint_ns_, last_chainage_m_, latest_, pending_reads_, pending_drive_,
      odometer_, odometer_errors_, held_chainage_m_, drive_errors_, along_track_correction_m_,
      corrections_, velocity_changes_, consecutive_rejections_, integrity_lost_, last_rejected_,
      fix_records_);
  }

 private:
  struct CorrectionMark {
    std::int64_t t_ns;
    double along_track_m;  ///< sum of the along-track corrections fed back until t_ns
    template <typename Archive>
    void archive(Archive& a) {
      a(t_ns, along_track_m);
    }
  };
  struct VelocityChange {
    std::int64_t t_ns;
    Eigen::Vector3d dv_n;  ///< what the IMU measured over one update, gravity taken out
    double dt_s;
    template <typename Archive>
    void archive(Archive& a) {
      a(t_ns, dv_n, dt_s);
    }
  };
  /// The filter as start() makes it, before its state is read into it.
  void emplaceFilter(const ErrorMatrix& covariance = ErrorMatrix::Zero());
  void takeReadsUntil(std::int64_t t_ns);
  /// The time up to which the drive's readings are taken at an update of t_ns: its delay back.
  std::int64_t driveTime_ns(std::int64_t t_ns) const;
  /// Takes the drive's readings up to the state's time, and the odometer's speeds they close.
  void takeDriveUntil(const EarthNavState& state, const TrackProjection& projection,
                      const Eigen::Vector3d& tangent);
  /// One window's wheel speed against the IMU's speed along the rail then.
  void applyWheelSpeed(const WheelSpeed& wheel, const EarthNavState& state,
                       const TrackProjection& projection, const Eigen::Vector3d& tangent);
  /// Keeps the chainage where the brakes first held the crane, while they hold it. Returns
  /// how far the position moved, ENU metres.
  Eigen::Vector3d holdWhereBraked(EarthNavState& state);
  /// The IMU's speed along the rail over the rail point's, where the IMU is off the centre line.
  double railSpeedShare(const TrackProjection& projection) const;
  /// The navigation's speed along the rail at t_ns; none before the velocity changes
  /// remembered.
  std::optional<double> speedAt(std::int64_t t_ns, const EarthNavState& state,
                                const Eigen::Vector3d& tangent) const;
  /// The scale factors' and misalignments' share of the noise over what the rail turned.
  void addRailTurnNoise(double chainage_m);
  void noteVelocityChange(const InertialUpdate& update);
  /// The IMU's mean acceleration along the rail over the last still_window_s, from its
  /// specific force.
  double windowAcceleration_mps2(const Eigen::Vector3d& tangent) const;
  /// The sigma along the rail of the position or velocity block (error_state::kPosition,
  /// kVelocity).
  double alongTrackSigma(int block, const Eigen::Vector3d& tangent) const;
  bool standingStill(double speed_mps, double sigma_speed_mps, double acceleration_mps2) const;
  /// Slow and without mean acceleration along the rail: standing or creeping steadily.
  bool steady(double speed_mps, double acceleration_mps2) const;
  /// The zero-acceleration update along the rail of a steady crane.
  void takeZeroAcceleration(const EarthNavState& state, const Eigen::Vector3d& f_n, double dt_s,
                            const Eigen::Vector3d& tangent);
  /// The zero-velocity update; false when its gate rejects it.
  bool takeZeroVelocity(const EarthNavState& state, const Eigen::Vector3d& tangent);
  /// `projection` is of `state`: the map's search runs once per update before the feedback.
  void applyRailConstraints(const EarthNavState& state, const TrackProjection& projection);
  /// The offsets' noise at a rail frame turning by `rail_per_m` along the rail.
  Eigen::Matrix2d offsetNoise(const Eigen::Matrix3d& rail, const Eigen::Matrix3d& rail_per_m) const;
  void applyFix(const RfidFix& fix, const EarthNavState& state);
  FusedState fusedState(const EarthNavState& state, bool standing_still) const;
  double chainageAt(std::int64_t t_ns) const;

  const TrackMap& map_;
  TrackNavigatorConfig config_;
  ImuNoise imu_;
  ProtectionLevel protection_;
  RfidPassDetector passes_;
  std::optional<TrackFilter> filter_;
  ImuCalibration calibration_;
  std::int64_t last_constraint_ns_ = 0;
  double last_chainage_m_ = 0.0;
  FusedState latest_;
  std::vector<RfidRead> pending_reads_;      ///< by time, not yet taken
  std::vector<DriveReading> pending_drive_;  ///< by time, not yet taken
  Odometer odometer_;
  OdometerErrors odometer_errors_;
  std::optional<double> held_chainage_m_;  ///< where the brakes hold the crane
  std::vector<std::string> drive_errors_;
  double along_track_correction_m_ = 0.0;
  std::deque<CorrectionMark> corrections_;
  std::deque<VelocityChange> velocity_changes_;
  int consecutive_rejections_ = 0;
  bool integrity_lost_ = false;
  std::optional<FixRecord> last_rejected_;
  std::vector<FixRecord> fix_records_;
};

}  // namespace monorail::navigation
