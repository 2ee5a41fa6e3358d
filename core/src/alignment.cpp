#include "monorail/core/alignment.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "monorail/core/kalman.hpp"
#include "monorail/core/rotation.hpp"

namespace monorail::core {

namespace {

// Error state of the fine alignment (phi-angle model, ENU): C_nb_computed = (I - [phi x]) C_nb.
constexpr int kAttitude = 0;
constexpr int kVelocity = 3;
constexpr int kGyroBias = 6;
constexpr int kAccelBias = 9;
constexpr int kAlignmentStateSize = 12;
static_assert(kAccelBias + 3 == kAlignmentStateSize);

using StateVector = Eigen::Matrix<double, kAlignmentStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kAlignmentStateSize, kAlignmentStateSize>;

/// The specific force of a still IMU must be gravity to within this fraction.
constexpr double kStillnessTolerance = 0.01;

/// Continuous-time error dynamics (Titterton & Weston ch. 12; Groves eq. 14.64 with phi = -psi):
///   phi' = -omega_in x phi + M dv - C_nb b_g
///   dv'  = f_n x phi - (2 omega_ie + omega_en) x dv + C_nb b_a
StateMatrix errorDynamics(const EarthNavState& state, const Eigen::Vector3d& f_n) {
  const EarthQuantities earth = earthQuantities(state.position, state.v_n);
  const Eigen::Matrix3d c_nb = state.q_nb.toRotationMatrix();
  const double rm_h = earth.meridian_radius_m + state.position.h_m;
  const double rn_h = earth.prime_vertical_radius_m + state.position.h_m;
  Eigen::Matrix3d transport_sensitivity = Eigen::Matrix3d::Zero();
  transport_sensitivity(0, 1) = -1.0 / rm_h;
  transport_sensitivity(1, 0) = 1.0 / rn_h;
  transport_sensitivity(2, 0) = std::tan(state.position.lat_rad) / rn_h;

  StateMatrix f = StateMatrix::Zero();
  f.block<3, 3>(kAttitude, kAttitude) = -skew(earth.omegaIn_n());
  f.block<3, 3>(kAttitude, kVelocity) = transport_sensitivity;
  f.block<3, 3>(kAttitude, kGyroBias) = -c_nb;
  f.block<3, 3>(kVelocity, kAttitude) = skew(f_n);
  f.block<3, 3>(kVelocity, kVelocity) = -skew(2.0 * earth.omega_ie_n + earth.omega_en_n);
  f.block<3, 3>(kVelocity, kAccelBias) = c_nb;
  return f;
}

StateMatrix initialCovariance(const AlignmentConfig& config) {
  StateVector sigma;
  sigma << config.initial_tilt_sigma_rad, config.initial_tilt_sigma_rad,
      config.initial_heading_sigma_rad, Eigen::Vector3d::Constant(config.zero_velocity_sigma_mps),
      Eigen::Vector3d::Constant(config.gyro_bias_sigma_radps),
      Eigen::Vector3d::Constant(config.accel_bias_sigma_mps2);
  return sigma.array().square().matrix().asDiagonal();
}

Result<std::int64_t> samplePeriod(std::span<const ImuSample> window,
                                  const AlignmentConfig& config) {
  const auto needed = static_cast<std::size_t>(2 * config.subsamples);
  if (window.size() < needed) {
    return Error{"alignment window has " + std::to_string(window.size()) +
                 " samples; expected at least " + std::to_string(needed) + " (two updates of " +
                 std::to_string(config.subsamples) + " sub-samples)"};
  }
  return window[1].t_ns - window[0].t_ns;
}

}  // namespace

Eigen::Quaterniond coarseAlignment(const Eigen::Vector3d& mean_f_b,
                                   const Eigen::Vector3d& mean_omega_ib_b, double lat_rad) {
  // Reference vectors in n: specific force points up, Earth rate lies in the North-Up plane.
  const Eigen::Vector3d f_n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d omega_n(0.0, std::cos(lat_rad), std::sin(lat_rad));
  const auto triad = [](const Eigen::Vector3d& first, const Eigen::Vector3d& second) {
    Eigen::Matrix3d axes;
    axes.col(0) = first.normalized();
    axes.col(1) = first.cross(second).normalized();
    axes.col(2) = axes.col(0).cross(axes.col(1));
    return axes;
  };
  const Eigen::Matrix3d c_nb = triad(f_n, omega_n) * triad(mean_f_b, mean_omega_ib_b).transpose();
  return Eigen::Quaterniond(c_nb).normalized();
}

Result<AlignmentResult> fineAlignment(std::span<const ImuSample> window,
                                      const Eigen::Quaterniond& initial_q_nb,
                                      const AlignmentConfig& config) {
  const Result<std::int64_t> period = samplePeriod(window, config);
  if (!period) {
    return period.error();
  }
  const double sample_period_s = secondsFromNanoseconds(period.value());
  EarthNavState start{window.front().t_ns - period.value(), initial_q_nb, Eigen::Vector3d::Zero(),
                      config.position};
  Strapdown<EarthFrame> strapdown(config.subsamples, start);
  ImuCalibration biases;
  StateVector error_state = StateVector::Zero();
  StateMatrix covariance = initialCovariance(config);
  // White noise per sample of sigma over a period h integrates to a random walk of
  // sigma^2 h per second.
  const double angle_random_walk =
      config.gyro_noise_radps * config.gyro_noise_radps * sample_period_s;
  const double velocity_random_walk =
      config.accel_noise_mps2 * config.accel_noise_mps2 * sample_period_s;
  const Eigen::Matrix<double, 3, kAlignmentStateSize> zero_velocity_jacobian =
      (Eigen::Matrix<double, 3, kAlignmentStateSize>() << Eigen::Matrix3d::Zero(),
       Eigen::Matrix3d::Identity(), Eigen::Matrix<double, 3, 6>::Zero())
          .finished();
  const Eigen::Matrix3d zero_velocity_noise =
      Eigen::Matrix3d::Identity() * config.zero_velocity_sigma_mps * config.zero_velocity_sigma_mps;

  std::int64_t previous_update_ns = start.t_ns;
  for (const ImuSample& sample : window) {
    const auto update = strapdown.push(sample);
    if (!update) {
      continue;
    }
    const double dt_s = secondsFromNanoseconds(update->state.t_ns - previous_update_ns);
    previous_update_ns = update->state.t_ns;
    const Eigen::Vector3d f_n = update->state.q_nb * update->increment.velocityIncrement() / dt_s;
    const StateMatrix f_dt = errorDynamics(update->state, f_n) * dt_s;
    const StateMatrix transition = StateMatrix::Identity() + f_dt + 0.5 * f_dt * f_dt;
    StateMatrix process_noise = StateMatrix::Zero();
    process_noise.block<3, 3>(kAttitude, kAttitude)
        .diagonal()
        .setConstant(angle_random_walk * dt_s);
    process_noise.block<3, 3>(kVelocity, kVelocity)
        .diagonal()
        .setConstant(velocity_random_walk * dt_s);
    propagateCovariance(covariance, transition, process_noise);

    // The vehicle is still: the computed velocity is the velocity error.
    updateJoseph<kAlignmentStateSize, 3>(error_state, covariance, update->state.v_n,
                                         zero_velocity_jacobian, zero_velocity_noise,
                                         std::numeric_limits<double>::infinity());

    // Closed loop: feed the estimate back and restart the error state from zero.
    EarthNavState corrected = update->state;
    corrected.q_nb =
        (quaternionFromRotationVector(error_state.segment<3>(kAttitude)) * corrected.q_nb)
            .normalized();
    corrected.v_n -= error_state.segment<3>(kVelocity);
    biases.gyro.bias += error_state.segment<3>(kGyroBias);
    biases.accel.bias += error_state.segment<3>(kAccelBias);
    strapdown.setState(corrected);
    strapdown.setCalibration(biases);
    error_state.setZero();
  }

  AlignmentResult result;
  result.state = strapdown.state();
  // Still by assumption: velocity and position are known exactly.
  result.state.v_n.setZero();
  result.state.position = config.position;
  result.coarse_q_nb = initial_q_nb;
  result.estimated_biases = biases;
  result.attitude_covariance = covariance.block<3, 3>(kAttitude, kAttitude);
  result.samples_used = window.size() - window.size() % static_cast<std::size_t>(config.subsamples);
  return result;
}

Result<AlignmentResult> alignStationary(std::span<const ImuSample> window,
                                        const AlignmentConfig& config) {
  const Result<std::int64_t> period = samplePeriod(window, config);
  if (!period) {
    return period.error();
  }
  Eigen::Vector3d sum_dtheta = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_dv = Eigen::Vector3d::Zero();
  for (const ImuSample& sample : window) {
    sum_dtheta += sample.dtheta_b;
    sum_dv += sample.dv_b;
  }
  const double duration_s =
      secondsFromNanoseconds(window.back().t_ns - window.front().t_ns + period.value());
  const Eigen::Vector3d mean_f_b = sum_dv / duration_s;
  const double gravity = normalGravity_mps2(config.position.lat_rad, config.position.h_m);
  if (std::abs(mean_f_b.norm() - gravity) > kStillnessTolerance * gravity) {
    return Error{"mean specific force over the alignment window is " +
                 std::to_string(mean_f_b.norm()) + " m/s^2; expected gravity, " +
                 std::to_string(gravity) + " m/s^2, within 1 %: the IMU was not still"};
  }
  const Eigen::Quaterniond coarse =
      coarseAlignment(mean_f_b, sum_dtheta / duration_s, config.position.lat_rad);
  return fineAlignment(window, coarse, config);
}

}  // namespace monorail::core
