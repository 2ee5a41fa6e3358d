#pragma once
// Sensor errors added to perfect increments, reproducibly from a seed.
#include <cstdint>
#include <optional>
#include <random>

#include "monorail/navigation/imu_calibration.hpp"
#include "monorail/navigation/imu_sample.hpp"

namespace monorail::simulation {

struct ImuErrorModel {
  navigation::ImuCalibration deterministic;  ///< biases, scale factors, misalignment
  /// White rate noise, 1 sigma per sample (the paper's "random drift"), rad/s.
  double gyro_noise_radps = 0.0;
  /// White specific-force noise, 1 sigma per sample, m/s^2.
  double accel_noise_mps2 = 0.0;

  /// The paper's fibre-optic IMU (section 4): gyro bias 0.01 deg/h and random drift
  /// 0.005 deg/h, accelerometer bias and random drift 30 micro-g, on every axis.
  static ImuErrorModel paperFibreOptic();
  /// A tactical MEMS IMU of the kind a cheaper retrofit would use: gyro bias 10 deg/h and white
  /// noise 0.15 deg/s per sample at 100 Hz (ARW 0.9 deg/sqrt(h)), accelerometer bias 2 mg and
  /// noise 2 mg per sample, scale factors of 500 ppm and axis misalignments of 1 mrad.
  static ImuErrorModel tacticalMems();
};

/// Standard normal draws from a 64-bit Mersenne twister by the Box-Muller transform: unlike
/// std::normal_distribution, the sequence is the same with every standard library.
class GaussianSource {
 public:
  explicit GaussianSource(std::uint64_t seed) : engine_(seed) {}
  double next();

 private:
  double uniformOpenZero();
  std::mt19937_64 engine_;
  std::optional<double> spare_;
};

class ImuErrorInjector {
 public:
  ImuErrorInjector(const ImuErrorModel& model, std::uint64_t seed);
  /// The measured sample for a true one over an interval of dt_s.
  navigation::ImuSample apply(const navigation::ImuSample& truth, double dt_s);

 private:
  ImuErrorModel model_;
  Eigen::Matrix3d gyro_error_matrix_;
  Eigen::Matrix3d accel_error_matrix_;
  GaussianSource gaussian_;
};

}  // namespace monorail::simulation
