#pragma once
// The track-constrained navigation of one crane: the compensated strapdown, aligned while the
// crane stands at a known chainage, then corrected by the 15-state error filter with the rail's
// constraints (the cab hangs below the rail and moves only along it), zero-velocity updates
// when it stands, and fixes from the RFID tags it passes. Inputs go in in time order; every
// output follows from the inputs alone.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "monorail/core/alignment.hpp"
#include "monorail/core/result.hpp"
#include "monorail/core/rfid_pass.hpp"
#include "monorail/core/strapdown.hpp"
#include "monorail/core/track_filter.hpp"
#include "monorail/core/track_map.hpp"

namespace monorail::core {

struct TrackNavigatorConfig {
  double init_chainage_m = 0.0;        ///< where the crane stands at the start
  double init_chainage_sigma_m = 0.5;  ///< how well that is known (an RFID-era metre, or better)
  double align_s = 300.0;              ///< standing alignment at the start
  enum class Compensation {
    /// From neighbouring samples (interpolated_compensation.hpp), an update every sample. Free
    /// inertial under the crane's vibration at 100 Hz it drifts 4 mm in 200 s with a perfect
    /// IMU, against 0.4 m for the paper's two-sample algorithm; in the stop trial it measured
    /// better than the paper's on every figure (README, "fusion").
    kInterpolated,
    kPaper,  ///< the paper's N-sub-sample algorithm
  };
  Compensation compensation = Compensation::kInterpolated;
  int lookahead = 4;  ///< samples on either side, with the interpolated compensation
  /// Sub-samples per update of the paper's algorithm, and of the alignment. Two at 100 Hz:
  /// of N = 1, 2 and 4 it leaves the least error under the crane's vibration.
  int subsamples = 2;
  double hang_m = 1.5;  ///< rail centre line down to the IMU, perpendicular to the rail

  // The IMU's specification (the paper's fibre-optic unit by default).
  double gyro_noise_radps = 2.4e-8;       ///< white rate noise per sample, 1 sigma
  double accel_noise_mps2 = 2.9e-4;       ///< white specific-force noise per sample, 1 sigma
  double gyro_bias_sigma_radps = 4.8e-8;  ///< turn-on bias, 1 sigma (0.01 deg/h)
  double accel_bias_sigma_mps2 = 2.9e-4;  ///< turn-on bias, 1 sigma (30 micro-g)
  /// What the model has no state for (the compensation's residual under vibration, the rail
  /// constraints' noise correlated over seconds) shows as a slowly changing specific-force
  /// error: a random walk of the accelerometer biases per metre travelled, (m/s^2)^2/m. With
  /// this value the stop trial's NEES is 0.61: the sigma is pessimistic.
  double vibration_bias_walk = 2e-11;

  // The rail's constraints. The cab sways and heaves on its suspension and the rail lies off
  // its surveyed line by its irregularity, so these are the spread of both, as measured on the
  // default scenario (level 6, 2 m/s): cross-track 2 cm, vertical 6.7 cm, velocity across
  // 4.6 cm/s and vertical 17 cm/s; the offsets stay correlated over seconds, hence the interval.
  double cross_track_sigma_m = 0.03;
  double vertical_sigma_m = 0.1;
  double across_velocity_sigma_mps = 0.05;
  double vertical_velocity_sigma_mps = 0.2;
  double constraint_interval_s = 1.0;

  // Standing still: the IMU's spread over a window against its noise.
  double still_window_s = 0.5;
  double still_threshold = 4.0;   ///< mean variance over noise variance below this: still
  double still_speed_mps = 0.05;  ///< and the navigation's speed below this
  double zero_velocity_sigma_mps = 1e-3;

  double fix_gate = 10.83;  ///< chi-square, 1 degree of freedom, 0.1 % false rejections
  /// Consecutive rejected fixes that raise a loss of integrity; when the last of them agrees
  /// with the one before, the solution is moved to them, and integrity returns with the next
  /// fix it passes on its own.
  int integrity_rejections = 2;
  RfidPassConfig pass;
};

Result<Success> validate(const TrackNavigatorConfig& config);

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
  double sigma_speed_mps = 0.0;
  Geodetic position;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
};

/// One tag fix as the filter judged it.
struct FixRecord {
  RfidFix fix;
  std::int64_t applied_t_ns = 0;  ///< when the filter took it (after the burst closed)
  MeasurementRecord<1> record;
  bool reacquired = false;  ///< taken after a loss of integrity, agreeing with the fix before
};

class TrackNavigator {
 public:
  /// `map` must outlive the navigator; `config` must be valid.
  TrackNavigator(const TrackMap& map, const TrackNavigatorConfig& config);

  /// One IMU sample (checked: finite, time increasing). Returns the fused state when the
  /// sample completes an update after the alignment, or the error of a failed alignment.
  Result<std::optional<FusedState>> addImu(const ImuSample& sample);
  /// One RFID read, not older than the last IMU sample.
  void addRead(const RfidRead& read);

  std::vector<FixRecord> takeFixRecords();
  std::vector<RfidEvent> takeRfidEvents();

 private:
  struct CorrectionMark {
    std::int64_t t_ns;
    double along_track_m;  ///< sum of the along-track corrections fed back until t_ns
  };
  Result<Success> finishAlignment();
  void startStrapdown(const AlignmentResult& aligned);
  void navigate(const Strapdown<EarthFrame>::Update& update);
  bool standingStill(double speed_mps) const;
  /// `projection` is of `state`: the map's search runs once per update before the feedback.
  void applyRailConstraints(const EarthNavState& state, const TrackProjection& projection);
  void applyFix(const RfidFix& fix, const EarthNavState& state);
  FusedState fusedState(const EarthNavState& state, bool standing_still) const;
  double chainageAt(std::int64_t t_ns) const;

  const TrackMap& map_;
  TrackNavigatorConfig config_;
  RfidPassDetector passes_;
  std::vector<ImuSample> alignment_window_;
  std::optional<Strapdown<EarthFrame>> strapdown_;
  std::optional<TrackFilter> filter_;
  ImuCalibration calibration_;
  std::int64_t last_update_ns_ = 0;
  std::int64_t last_constraint_ns_ = 0;
  std::int64_t sample_period_ns_ = 0;
  std::int64_t last_sample_ns_ = 0;
  FusedState latest_;
  std::deque<ImuSample> still_window_;
  double along_track_correction_m_ = 0.0;
  std::deque<CorrectionMark> corrections_;
  int consecutive_rejections_ = 0;
  bool integrity_lost_ = false;
  std::optional<FixRecord> last_rejected_;
  std::vector<FixRecord> fix_records_;
};

}  // namespace monorail::core
