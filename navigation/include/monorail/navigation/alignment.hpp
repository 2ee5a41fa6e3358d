#pragma once
// Stationary alignment: analytic coarse alignment from gravity and Earth rate, then a fine
// alignment by a Kalman filter on zero-velocity measurements (gyrocompassing).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <span>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/error_model.hpp"
#include "monorail/navigation/imu_calibration.hpp"
#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/strapdown.hpp"

namespace monorail::navigation {

struct AlignmentConfig {
  Geodetic position;   ///< known position of the stand
  int subsamples = 4;  ///< N of the strapdown during fine alignment
  /// Per-sample white rate noise, 1 sigma: 0.003 deg/sqrt(h) at 100 Hz.
  double gyro_noise_radps = 8.7e-6;
  /// Per-sample white specific-force noise: 0.006 m/s/sqrt(h) at 100 Hz.
  double accel_noise_mps2 = 1.0e-3;
  double gyro_bias_sigma_radps = 1.0e-7;  ///< prior 1 sigma of the gyro bias (0.02 deg/h)
  /// Prior 1 sigma of the accelerometer bias (30 micro-g, the paper's specification). Keep it
  /// near the sensor's specification: horizontal bias and tilt are one unobservable combination,
  /// and with a prior over three times the true bias the filter was measured to trade tilt for
  /// bias (6.1e-5 rad tilt error against a 3.8e-5 rad limit).
  double accel_bias_sigma_mps2 = 2.9e-4;
  /// The biases' random walks, (rad/s)^2/s and (m/s^2)^2/s: their instability.
  double gyro_bias_walk = 0.0;
  double accel_bias_walk = 0.0;
  /// 1 sigma of the zero-velocity and known-position measurements: the stand is still, but the
  /// cab may sway on its suspension. With the rail's yaw given, these hold across the rail and
  /// up, where the cab swings, and the along_rail ones along it, where it does not.
  double zero_velocity_sigma_mps = 1.0e-3;
  double stand_position_sigma_m = 1.0e-3;
  double along_rail_velocity_sigma_mps = 1.0e-3;
  double along_rail_position_sigma_m = 1.0e-3;
  /// Of the coarse solution, besides the tilt by which its levelling took up the horizontal
  /// accelerometer bias (accel_bias_sigma_mps2 over gravity, correlated with that bias).
  double initial_tilt_sigma_rad = 1.0e-3;
  double initial_heading_sigma_rad = 2.0e-2;  ///< of the coarse solution
  /// The yaw of the rail at the stand (ENU, counter-clockwise from East), taken as the coarse
  /// heading when given: the cab hangs from the rail and turns with it. Earth rate cannot give
  /// the heading of a cab still swinging after a stop: its mean rate is off by more than Earth
  /// rate (a restart after a stop was measured 57 degrees off).
  std::optional<double> rail_yaw_rad;
};

struct AlignmentResult {
  EarthNavState state;              ///< at the end of the window, velocity zero
  ImuCalibration estimated_biases;  ///< observable bias components found by the filter
  std::size_t samples_used = 0;     ///< the window's samples the state has integrated
  /// The filter's error covariance at the end: what navigation starting from here inherits.
  ErrorMatrix covariance = ErrorMatrix::Zero();
};

/// q_nb from mean specific force and body rate of a still IMU at a latitude (the TRIAD /
/// double-vector method, gravity as the exact vector).
Eigen::Quaterniond coarseAlignment(const Eigen::Vector3d& mean_f_b,
                                   const Eigen::Vector3d& mean_omega_ib_b, double lat_rad);

/// Refines `initial_q_nb` over the window (sample times increasing, the vehicle still) and
/// returns the state at its end.
Result<AlignmentResult> fineAlignment(std::span<const ImuSample> window,
                                      const Eigen::Quaterniond& initial_q_nb,
                                      const AlignmentConfig& config);

/// Coarse alignment on the whole window (its heading the rail's when config gives it), then fine
/// alignment over it.
Result<AlignmentResult> alignStationary(std::span<const ImuSample> window,
                                        const AlignmentConfig& config);

}  // namespace monorail::navigation
