#include "monorail/navigation/track_filter.hpp"

#include <cmath>

#include "monorail/navigation/rotation.hpp"

namespace monorail::navigation {

using namespace error_state;

TrackFilter::TrackFilter(const ErrorMatrix& initial_covariance, const TrackFilterNoise& noise,
                         const Eigen::Matrix2d& odometer)
    : covariance_(FilterMatrix::Zero()), noise_(noise) {
  // Exactly symmetric, as predict() keeps it: a covariance formed as R D R' is not, by rounding.
  covariance_.topLeftCorner<kSize, kSize>() =
      0.5 * (initial_covariance + initial_covariance.transpose());
  covariance_.bottomRightCorner<2, 2>() = odometer;
}

namespace {

/// The first-order transition's change M = F dt of the strapdown's errors (errorDynamics), by
/// its non-zero 3 x 3 blocks: the rows of attitude, velocity and position, those of the biases
/// being zero. Applied block by block, Phi P Phi' takes a sixth of the multiplications of the
/// dense second-order I + F dt + (F dt)^2 / 2, whose second term the next step's first-order
/// one carries a step later (decision 0028: the default scenario's solution moved 1.5 mm).
class DrivenDynamics {
 public:
  DrivenDynamics(const ErrorMatrix& f, double dt_s)
      : attitude_attitude_(f.block<3, 3>(kAttitude, kAttitude) * dt_s),
        attitude_velocity_(f.block<3, 3>(kAttitude, kVelocity) * dt_s),
        attitude_gyro_(f.block<3, 3>(kAttitude, kGyroBias) * dt_s),
        velocity_attitude_(f.block<3, 3>(kVelocity, kAttitude) * dt_s),
        velocity_velocity_(f.block<3, 3>(kVelocity, kVelocity) * dt_s),
        vertical_height_(f(kVelocity + 2, kPosition + 2) * dt_s),
        velocity_accel_(f.block<3, 3>(kVelocity, kAccelBias) * dt_s),
        position_velocity_(f.block<3, 3>(kPosition, kVelocity) * dt_s) {}

  /// M x, of the 15 errors' rows of x.
  template <typename Derived>
  Eigen::Matrix<double, kGyroBias, Derived::ColsAtCompileTime> times(
      const Eigen::MatrixBase<Derived>& x) const {
    Eigen::Matrix<double, kGyroBias, Derived::ColsAtCompileTime> out;
    const auto attitude = x.template middleRows<3>(kAttitude);
    const auto velocity = x.template middleRows<3>(kVelocity);
    out.template middleRows<3>(kAttitude) =
        attitude_attitude_.lazyProduct(attitude) + attitude_velocity_.lazyProduct(velocity) +
        attitude_gyro_.lazyProduct(x.template middleRows<3>(kGyroBias));
    out.template middleRows<3>(kVelocity) =
        velocity_attitude_.lazyProduct(attitude) + velocity_velocity_.lazyProduct(velocity) +
        velocity_accel_.lazyProduct(x.template middleRows<3>(kAccelBias));
    out.row(kVelocity + 2) += vertical_height_ * x.row(kPosition + 2);
    out.template middleRows<3>(kPosition) = position_velocity_.lazyProduct(velocity);
    return out;
  }

  /// P M' for a symmetric P, column blocks of P against M's blocks: P's columns are its rows.
  FilterDrivenColumns timesTransposed(const FilterMatrix& p) const {
    FilterDrivenColumns out;
    const auto attitude = p.middleCols<3>(kAttitude);
    const auto velocity = p.middleCols<3>(kVelocity);
    out.middleCols<3>(kAttitude) =
        attitude.lazyProduct(attitude_attitude_.transpose()) +
        velocity.lazyProduct(attitude_velocity_.transpose()) +
        p.middleCols<3>(kGyroBias).lazyProduct(attitude_gyro_.transpose());
    out.middleCols<3>(kVelocity) =
        attitude.lazyProduct(velocity_attitude_.transpose()) +
        velocity.lazyProduct(velocity_velocity_.transpose()) +
        p.middleCols<3>(kAccelBias).lazyProduct(velocity_accel_.transpose());
    out.col(kVelocity + 2) += vertical_height_ * p.col(kPosition + 2);
    out.middleCols<3>(kPosition) = velocity.lazyProduct(position_velocity_.transpose());
    return out;
  }

 private:
  Eigen::Matrix3d attitude_attitude_, attitude_velocity_, attitude_gyro_;
  Eigen::Matrix3d velocity_attitude_, velocity_velocity_;
  double vertical_height_;
  Eigen::Matrix3d velocity_accel_, position_velocity_;
};

}  // namespace

void TrackFilter::predict(const EarthNavState& state, const Eigen::Vector3d& f_n, double dt_s) {
  // Phi = I + F dt. The dynamics drive attitude, velocity and position only: the biases walk
  // and the odometer's errors are constant between the walks the fusion adds as the crane goes.
  const DrivenDynamics change(errorDynamics(state, f_n), dt_s);
  FilterVector process = FilterVector::Zero();
  process.segment<3>(kAttitude).setConstant(noise_.angle_random_walk * dt_s);
  process.segment<3>(kVelocity).setConstant(noise_.velocity_random_walk * dt_s);
  process.segment<3>(kGyroBias).setConstant(noise_.gyro_bias_walk * dt_s);
  process.segment<3>(kAccelBias).setConstant(noise_.accel_bias_walk * dt_s);
  error_.head<kGyroBias>() += change.times(error_.head<kSize>());
  const FilterDrivenColumns p_change_t = change.timesTransposed(covariance_);
  propagateCovariance(covariance_, p_change_t, change.times(p_change_t.topRows<kSize>()), process);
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
  // Each pair (i, j), (j, i) the same product, so that the covariance stays exactly symmetric.
  const Eigen::Vector3d scaled = variance_m2 * tangent_n;
  covariance_.block<3, 3>(kPosition, kPosition) +=
      0.5 * (scaled * tangent_n.transpose() + tangent_n * scaled.transpose());
}

Eigen::Vector3d TrackFilter::feedback(EarthNavState& state, ImuCalibration& calibration,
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
  return -navigation_error.segment<3>(kPosition);
}

}  // namespace monorail::navigation
