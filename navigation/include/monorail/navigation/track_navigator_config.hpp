#pragma once
// How the track navigation is set up: its alignment, compensation, the IMU's specification,
// the rail's constraints and the tag fixes. Both halves of the distributed navigation
// (inertial_navigator.hpp, track_fusion.hpp) and the offline TrackNavigator take it.
#include "monorail/navigation/imu_specification.hpp"
#include "monorail/navigation/integrity.hpp"
#include "monorail/navigation/odometer.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/rfid_pass.hpp"

namespace monorail::navigation {

struct TrackNavigatorConfig {
  double init_chainage_m = 0.0;        ///< where the crane stands at the start
  double init_chainage_sigma_m = 0.5;  ///< how well that is known (an RFID-era metre, or better)
  double align_s = 300.0;              ///< standing alignment at the start
  /// How fast and far the IMU of a standing cab moves on its suspension, 1 sigma: what the
  /// alignment's zero-velocity and known-position measurements allow. A cab swings for minutes
  /// after a stop, and a SINS restarted then aligns on it: with 1 mm/s and 1 mm, a restart
  /// 35 s after a stop was measured to come out 0.06 deg off in pitch and 0.45 deg in heading,
  /// and the navigation ran metres off in the next curve; with 1 cm/s and 1 cm, 0.002 and
  /// 0.04 deg.
  double standing_sway_sigma_mps = 0.01;
  double standing_sway_sigma_m = 0.01;
  enum class Compensation {
    /// From neighbouring samples (interpolated_compensation.hpp), an update every sample. Free
    /// inertial under the crane's vibration at 100 Hz it drifts 4 mm in 200 s with a perfect
    /// IMU, against 0.4 m for the paper's two-sample algorithm; in the stop trial it measured
    /// better than the paper's on every figure
    /// (docs/decisions/0001-interpolated-compensation-by-default.md).
    kInterpolated,
    kPaper,  ///< the paper's N-sub-sample algorithm
  };
  Compensation compensation = Compensation::kInterpolated;
  int lookahead = 4;  ///< samples on either side, with the interpolated compensation
  /// Sub-samples per update of the paper's algorithm, and of the alignment. Two at 100 Hz:
  /// of N = 1, 2 and 4 it leaves the least error under the crane's vibration.
  int subsamples = 2;
  double hang_m = 1.5;  ///< rail centre line down to the IMU, perpendicular to the rail

  /// The IMU's datasheet: the filter's noise, bias priors and bias walks come from it.
  ImuSpecification imu = ImuSpecification::paperFibreOptic();
  /// The filter allows for biases (turn-on and instability) this many times the datasheet's:
  /// units in the field show one to two times their specification, and a filter that assumes
  /// the datasheet of a unit twice as bad was measured overconfident (NEES 2.2 and 2.6 on two
  /// members of deploy/scenarios/family, 1.2 and 1.5 with the margin).
  double bias_margin = 2.0;
  /// What the model has no state for (the compensation's residual under vibration, the rail
  /// constraints' noise correlated over seconds) shows as a slowly changing specific-force
  /// error: a random walk of the accelerometer biases per metre travelled, (m/s^2)^2/m. Swept
  /// on the stop trial (docs/decisions/0010-accelerometer-bias-walk-2e-12.md): from 2e-11 down
  /// to 2e-12 every figure improved and the NEES rose from 0.61 to 0.80; at 1e-12 the sparse
  /// tags' trial made a false claim.
  double vibration_bias_walk = 2e-12;

  // The rail's constraints. The cab sways and heaves on its suspension and the rail lies off
  // its surveyed line by its irregularity, so these are the spread of both, as measured on the
  // default scenario and the family's members at cruise (2 m/s, lateral roughness level 3):
  // cross-track 3.2 cm, velocity across 7.7 to 8.2 cm/s, and at vertical roughness level 6
  // vertical 6.9 cm and 17 cm/s (at level 7, `rough-rail`, 13.8 cm and 35 cm/s: over these);
  // the offsets stay correlated over seconds, hence the interval. Across, 5 cm/s left a
  // tactical MEMS unit's filter sure the cab did not move across while it swayed at 8 cm/s
  // (decision 0035).
  double cross_track_sigma_m = 0.03;
  double vertical_sigma_m = 0.1;
  double across_velocity_sigma_mps = 0.08;
  double vertical_velocity_sigma_mps = 0.2;
  double constraint_interval_s = 1.0;

  // Standing still, told along the rail: the cab's swing about the rail moves the IMU across
  // and up, never along it, so a swinging cab of a standing crane shows no mean acceleration
  // and no speed along the rail.
  double still_window_s = 0.5;
  /// The IMU's mean acceleration along the rail over the window below this. Braking from creep
  /// speed is about 0.1 m/s^2 and a drive setting off about 0.3; a standing cab shows only its
  /// tilt error, about 3e-4 m/s^2 (30 micro-g).
  double still_acceleration_mps2 = 0.01;
  /// The slowest the drive moves the crane. Standing needs the speed along the rail with its
  /// sigma at the integrity risk (4.42 sigma, 1e-5) below this: a crane that creeps this fast
  /// is never taken for standing, while the filter's speed is honest.
  double slowest_creep_mps = 0.02;
  double zero_velocity_sigma_mps = 1e-3;  ///< along the rail, the rail point's speed standing

  double fix_gate = 10.83;  ///< chi-square, 1 degree of freedom, 0.1 % false rejections
  /// Consecutive rejected fixes that raise a loss of integrity; when the last of them agrees
  /// with the one before, the solution is moved to them, and integrity returns with the next
  /// fix it passes on its own.
  int integrity_rejections = 2;
  RfidPassConfig pass;
  IntegrityConfig integrity;
  OdometerConfig odometer;  ///< crane control's drive, when it reports one
};

Result<Success> validate(const TrackNavigatorConfig& config);

/// The IMU's noise as the filter takes it: the datasheet's, its biases (turn-on and
/// instability, and so the walk that drives it) widened by bias_margin.
ImuNoise filterNoise(const TrackNavigatorConfig& config);

}  // namespace monorail::navigation
