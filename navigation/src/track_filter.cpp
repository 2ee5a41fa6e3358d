#include "monorail/navigation/track_filter.hpp"

#include <cmath>

#include "monorail/navigation/rotation.hpp"

namespace monorail::navigation {

using namespace error_state;

TrackFilter::TrackFilter(const ErrorMatrix& initial_covariance, const TrackFilterNoise& noise,
                         const Eigen::Matrix2d& odometer)
    : covariance_(FilterMatrix::Zero()), noise_(noise) {
  covariance_.topLeftCorner<kSize, kSize>() = initial_covariance;
  covariance_.bottomRightCorner<2, 2>() = odometer;
}

void TrackFilter::predict(const EarthNavState& state, const Eigen::Vector3d& f_n, double dt_s) {
  // The odometer's errors are constant between the walks the fusion adds as the crane goes.
  const ErrorMatrix f_dt = errorDynamics(state, f_n) * dt_s;
  FilterMatrix transition = FilterMatrix::Identity();
  transition.topLeftCorner<kSize, kSize>() += f_dt + 0.5 * f_dt * f_dt;
  FilterMatrix process = FilterMatrix::Zero();
  process.block<3, 3>(kAttitude, kAttitude).diagonal().setConstant(noise_.angle_random_walk * dt_s);
  process.block<3, 3>(kVelocity, kVelocity)
      .diagonal()
      .setConstant(noise_.velocity_random_walk * dt_s);
  process.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(noise_.gyro_bias_walk * dt_s);
  process.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(noise_.accel_bias_walk * dt_s);
  error_ = transition * error_;
  propagateCovariance(covariance_, transition, process);
}

void TrackFilter::addAccelBiasNoise(double variance_m2ps4) {
  covariance_.block<3, 3>(kAccelBias, kAccelBias).diagonal().array() += variance_m2ps4;
}

void TrackFilter::addAttitudeNoise(double variance_rad2) {
  covariance_.block<3, 3>(kAttitude, kAttitude).diagonal().array() += variance_rad2;
}

void TrackFilter::addOdometerScaleNoise(double variance) {
  covariance_(filter_state::kOdometerScale, filter_state::kOdometerScale) += variance;
}

void TrackFilter::inflateAlongTrack(const Eigen::Vector3d& tangent_n, double variance_m2) {
  covariance_.block<3, 3>(kPosition, kPosition) += variance_m2 * tangent_n * tangent_n.transpose();
}

void TrackFilter::feedback(EarthNavState& state, ImuCalibration& calibration,
                           OdometerErrors& odometer) {
  // The truth is the navigation less its error: turn back by phi, take off dv and dp.
  ErrorVector navigation_error = error_.head<kSize>();
  navigation_error.tail<6>().setZero();
  const EarthNavState corrected = withError(state, -navigation_error);
  state.q_nb = corrected.q_nb;
  state.v_n = corrected.v_n;
  state.position = corrected.position;
  // The increments carried the residual biases: add them to the calibration.
  calibration.gyro.bias += error_.segment<3>(kGyroBias);
  calibration.accel.bias += error_.segment<3>(kAccelBias);
  odometer.scale -= error_(filter_state::kOdometerScale);
  odometer.creep_per_mps2 -= error_(filter_state::kOdometerCreep);
  error_.setZero();
}

}  // namespace monorail::navigation
