#pragma once
// Deterministic IMU errors and their removal before compensation. The sensor model is
//   measured_rate = (I + scale + misalignment) * true_rate + bias
// for the gyros, and the same for the accelerometers.
#include <Eigen/Core>

#include "monorail/navigation/imu_sample.hpp"

namespace monorail::navigation {

struct SensorCalibration {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< rad/s (gyro) or m/s^2 (accel)
  Eigen::Vector3d scale_factor =
      Eigen::Vector3d::Zero();  ///< per axis, dimensionless (1e-6 = 1 ppm)
  /// Off-diagonal axis misalignment, rad; the diagonal is ignored.
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Zero();

  /// I + scale + misalignment: maps the true rate to the measured one, less the bias.
  Eigen::Matrix3d errorMatrix() const;
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, SensorCalibration& c) {
  a(c.bias, c.scale_factor, c.misalignment);
}

struct ImuCalibration {
  SensorCalibration gyro;
  SensorCalibration accel;
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, ImuCalibration& c) {
  a(c.gyro, c.accel);
}

/// Removes the calibration terms from raw increments. Built once: the inverses are computed
/// here, not per sample.
class ImuCorrector {
 public:
  explicit ImuCorrector(const ImuCalibration& calibration = {});
  /// The corrected sample; dt_s is the sample's interval, over which the bias integrates.
  ImuSample correct(const ImuSample& raw, double dt_s) const;

  /// Its state, for a checkpoint (state_archive.hpp).
  template <typename Archive>
  void archive(Archive& a) {
    a(gyro_inverse_, accel_inverse_, gyro_bias_radps_, accel_bias_mps2_);
  }

 private:
  Eigen::Matrix3d gyro_inverse_;
  Eigen::Matrix3d accel_inverse_;
  Eigen::Vector3d gyro_bias_radps_;
  Eigen::Vector3d accel_bias_mps2_;
};

}  // namespace monorail::navigation
