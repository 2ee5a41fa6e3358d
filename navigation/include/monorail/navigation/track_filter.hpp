#pragma once
// The error-state Kalman filter of the track-constrained navigation: it propagates the error
// covariance with the strapdown, updates it with measurements (Joseph form, chi-square gate,
// a record for each), and feeds the estimate back into the strapdown's state and calibration.
// Besides the strapdown's 15 errors it carries the drive odometer's: its scale error and its
// creep on a grade, which only the odometer's measurements see; without an odometer they stay
// at their priors.
#include "monorail/navigation/error_model.hpp"
#include "monorail/navigation/imu_calibration.hpp"
#include "monorail/navigation/kalman.hpp"

namespace monorail::navigation {

namespace filter_state {
inline constexpr int kOdometerScale = error_state::kSize;
inline constexpr int kOdometerCreep = error_state::kSize + 1;
inline constexpr int kSize = error_state::kSize + 2;
}  // namespace filter_state

/// The odometer's errors as the filter estimates them: its wheel counts (1 + scale)
/// (1 + creep g sin(grade)) times the rail's distance.
struct OdometerErrors {
  double scale = 0.0;
  double creep_per_mps2 = 0.0;  ///< per m/s^2 of gravity's pull along the rail
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, OdometerErrors& e) {
  a(e.scale, e.creep_per_mps2);
}

using FilterVector = Eigen::Matrix<double, filter_state::kSize, 1>;
using FilterMatrix = Eigen::Matrix<double, filter_state::kSize, filter_state::kSize>;
/// A column for each error the strapdown's dynamics drive (attitude, velocity, position).
using FilterDrivenColumns = Eigen::Matrix<double, filter_state::kSize, error_state::kGyroBias>;
template <int kRows>
using FilterJacobian = Eigen::Matrix<double, kRows, filter_state::kSize>;

/// Process noise, from the IMU's specification.
struct TrackFilterNoise {
  double angle_random_walk = 1e-9;     ///< rad^2/s: the gyros' ARW squared
  double velocity_random_walk = 1e-9;  ///< (m/s)^2/s
  double gyro_bias_walk = 1e-18;       ///< (rad/s)^2/s
  double accel_bias_walk = 1e-14;      ///< (m/s^2)^2/s
};

/// A measurement of the strapdown's errors and of the odometer's (scale, creep).
template <int kRows>
FilterJacobian<kRows> withOdometer(const MeasurementJacobian<kRows>& navigation,
                                   const Eigen::Matrix<double, kRows, 2>& odometer) {
  FilterJacobian<kRows> jacobian;
  jacobian << navigation, odometer;
  return jacobian;
}

class TrackFilter {
 public:
  /// `odometer` is the prior covariance of the odometer's errors (scale, creep).
  TrackFilter(const ErrorMatrix& initial_covariance, const TrackFilterNoise& noise,
              const Eigen::Matrix2d& odometer = Eigen::Matrix2d::Zero());

  /// Propagates over one strapdown update of dt_s that ended in `state`, with the update's
  /// mean specific force f_n.
  void predict(const EarthNavState& state, const Eigen::Vector3d& f_n, double dt_s);

  /// Lets the accelerometer biases walk by this variance on every axis: specific-force errors
  /// that change as the vehicle goes, such as the strapdown's own under vibration.
  void addAccelBiasNoise(double variance_m2ps4);
  /// Lets the attitude walk by this variance on every axis.
  void addAttitudeNoise(double variance_rad2);
  /// Lets the odometer's scale error walk by this variance.
  void addOdometerScaleNoise(double variance);
  /// The odometer's errors' covariance (scale, creep).
  Eigen::Matrix2d odometerCovariance() const { return covariance_.bottomRightCorner<2, 2>(); }
  /// Widens the position variance along a direction, when the estimate is known to be off.
  void inflateAlongTrack(const Eigen::Vector3d& tangent_n, double variance_m2);

  /// One measurement: innovation = navigation's prediction - measured value = H dx + noise.
  template <int kRows>
  MeasurementRecord<kRows> update(const Eigen::Matrix<double, kRows, 1>& innovation,
                                  const FilterJacobian<kRows>& jacobian,
                                  const Eigen::Matrix<double, kRows, kRows>& noise, double gate) {
    return updateJoseph<filter_state::kSize, kRows>(error_, covariance_, innovation, jacobian,
                                                    noise, gate);
  }
  /// One measurement of the strapdown's errors alone.
  template <int kRows>
  MeasurementRecord<kRows> update(const Eigen::Matrix<double, kRows, 1>& innovation,
                                  const MeasurementJacobian<kRows>& jacobian,
                                  const Eigen::Matrix<double, kRows, kRows>& noise, double gate) {
    return update<kRows>(innovation,
                         withOdometer<kRows>(jacobian, Eigen::Matrix<double, kRows, 2>::Zero()),
                         noise, gate);
  }
  /// What update would make of a measurement, without taking it.
  template <int kRows>
  MeasurementRecord<kRows> judge(const Eigen::Matrix<double, kRows, 1>& innovation,
                                 const FilterJacobian<kRows>& jacobian,
                                 const Eigen::Matrix<double, kRows, kRows>& noise,
                                 double gate) const {
    FilterVector error = error_;
    FilterMatrix covariance = covariance_;
    MeasurementRecord<kRows> record = updateJoseph<filter_state::kSize, kRows>(
        error, covariance, innovation, jacobian, noise, -1.0);
    record.accepted = record.normalised_innovation_squared <= gate;
    return record;
  }

  /// Corrects the state, the calibration and the odometer's errors by the estimate and
  /// restarts it from zero. Returns how far the position moved, ENU metres.
  Eigen::Vector3d feedback(EarthNavState& state, ImuCalibration& calibration,
                           OdometerErrors& odometer);

  /// Of the strapdown's 15 errors.
  ErrorMatrix navigationCovariance() const {
    return covariance_.topLeftCorner<error_state::kSize, error_state::kSize>();
  }
  const FilterMatrix& covariance() const { return covariance_; }

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(error_, covariance_);
  }

 private:
  FilterVector error_ = FilterVector::Zero();
  FilterMatrix covariance_;
  TrackFilterNoise noise_;
};

}  // namespace monorail::navigation
