#include "monorail/simulation/imu_error_model.hpp"

#include <cmath>
#include <numbers>

namespace monorail::simulation {

namespace {
constexpr double kRadPerDegPerHour = std::numbers::pi / 180.0 / 3600.0;
constexpr double kStandardGravity_mps2 = 9.80665;
constexpr double kMicroG_mps2 = 1e-6 * kStandardGravity_mps2;
}  // namespace

ImuErrorModel ImuErrorModel::paperFibreOptic() {
  ImuErrorModel model;
  model.deterministic.gyro.bias = Eigen::Vector3d::Constant(0.01 * kRadPerDegPerHour);
  model.deterministic.accel.bias = Eigen::Vector3d::Constant(30.0 * kMicroG_mps2);
  model.gyro_noise_radps = 0.005 * kRadPerDegPerHour;
  model.accel_noise_mps2 = 30.0 * kMicroG_mps2;
  return model;
}

ImuErrorModel ImuErrorModel::tacticalMems() {
  ImuErrorModel model;
  model.deterministic.gyro.bias = Eigen::Vector3d(10.0, -8.0, 6.0) * kRadPerDegPerHour;
  model.deterministic.accel.bias = Eigen::Vector3d(2000.0, -1500.0, 1800.0) * kMicroG_mps2;
  model.deterministic.gyro.scale_factor = Eigen::Vector3d(500e-6, -400e-6, 300e-6);
  model.deterministic.accel.scale_factor = Eigen::Vector3d(-300e-6, 500e-6, 400e-6);
  model.deterministic.gyro.misalignment << 0.0, 1e-3, -0.8e-3, -1e-3, 0.0, 0.6e-3, 0.9e-3, -0.7e-3,
      0.0;
  model.deterministic.accel.misalignment << 0.0, -0.8e-3, 1e-3, 0.7e-3, 0.0, -0.9e-3, -1e-3, 0.5e-3,
      0.0;
  model.gyro_noise_radps = 0.15 * std::numbers::pi / 180.0;
  model.accel_noise_mps2 = 2000.0 * kMicroG_mps2;
  return model;
}

double GaussianSource::uniformOpenZero() {
  // 53 random bits in (0, 1]: never zero, so the logarithm below is finite.
  return (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
}

double GaussianSource::next() {
  if (spare_) {
    const double value = *spare_;
    spare_.reset();
    return value;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniformOpenZero()));
  const double angle = 2.0 * std::numbers::pi * uniformOpenZero();
  spare_ = radius * std::sin(angle);
  return radius * std::cos(angle);
}

ImuErrorInjector::ImuErrorInjector(const ImuErrorModel& model, std::uint64_t seed)
    : model_(model),
      gyro_error_matrix_(model.deterministic.gyro.errorMatrix()),
      accel_error_matrix_(model.deterministic.accel.errorMatrix()),
      gaussian_(seed) {}

navigation::ImuSample ImuErrorInjector::apply(const navigation::ImuSample& truth, double dt_s) {
  const Eigen::Vector3d gyro_noise(gaussian_.next(), gaussian_.next(), gaussian_.next());
  const Eigen::Vector3d accel_noise(gaussian_.next(), gaussian_.next(), gaussian_.next());
  navigation::ImuSample measured;
  measured.t_ns = truth.t_ns;
  measured.dtheta_b =
      gyro_error_matrix_ * truth.dtheta_b +
      (model_.deterministic.gyro.bias + model_.gyro_noise_radps * gyro_noise) * dt_s;
  measured.dv_b = accel_error_matrix_ * truth.dv_b +
                  (model_.deterministic.accel.bias + model_.accel_noise_mps2 * accel_noise) * dt_s;
  return measured;
}

}  // namespace monorail::simulation
