#include "monorail/navigation/imu_calibration.hpp"

#include <Eigen/LU>

namespace monorail::navigation {

Eigen::Matrix3d SensorCalibration::errorMatrix() const {
  Eigen::Matrix3d m = misalignment;
  m.diagonal().setZero();
  return Eigen::Matrix3d::Identity() + m + scale_factor.asDiagonal().toDenseMatrix();
}

ImuCorrector::ImuCorrector(const ImuCalibration& calibration)
    : gyro_inverse_(calibration.gyro.errorMatrix().inverse()),
      accel_inverse_(calibration.accel.errorMatrix().inverse()),
      gyro_bias_radps_(calibration.gyro.bias),
      accel_bias_mps2_(calibration.accel.bias) {}

ImuSample ImuCorrector::correct(const ImuSample& raw, double dt_s) const {
  ImuSample corrected;
  corrected.t_ns = raw.t_ns;
  corrected.dtheta_b = gyro_inverse_ * (raw.dtheta_b - gyro_bias_radps_ * dt_s);
  corrected.dv_b = accel_inverse_ * (raw.dv_b - accel_bias_mps2_ * dt_s);
  return corrected;
}

}  // namespace monorail::navigation
