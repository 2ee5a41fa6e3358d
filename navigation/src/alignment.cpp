#include "monorail/navigation/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/error_model.hpp"
#include "monorail/navigation/rotation.hpp"
#include "monorail/navigation/track_filter.hpp"

namespace monorail::navigation {

namespace {

using namespace error_state;

/// The specific force of a still IMU must be gravity to within this fraction, or within
/// kStillnessBiasSigmas of the accelerometer's bias prior where that is wider: a tactical MEMS
/// unit's turn-on bias of 2 mg, drawn at twice its datasheet, puts a still unit over 1 % off.
constexpr double kStillnessTolerance = 0.01;
constexpr double kStillnessBiasSigmas = 5.0;

double stillnessTolerance_mps2(const AlignmentConfig& config, double gravity_mps2) {
  return std::max(kStillnessTolerance * gravity_mps2,
                  kStillnessBiasSigmas * config.accel_bias_sigma_mps2);
}

ErrorMatrix initialCovariance(const AlignmentConfig& config, const EarthNavState& start) {
  ErrorVector sigma;
  sigma << config.initial_tilt_sigma_rad, config.initial_tilt_sigma_rad,
      config.initial_heading_sigma_rad, Eigen::Vector3d::Constant(config.zero_velocity_sigma_mps),
      Eigen::Vector3d::Constant(config.stand_position_sigma_m),
      Eigen::Vector3d::Constant(config.gyro_bias_sigma_radps),
      Eigen::Vector3d::Constant(config.accel_bias_sigma_mps2);
  const ErrorMatrix independent = sigma.array().square().matrix().asDiagonal();
  // The coarse solution levels the IMU on its own accelerometers: it is tilted by just what
  // makes their horizontal bias vanish (the tilt's share of the velocity error's rate cancels
  // the bias's), which no standing measurement can tell from a level unit without bias. So
  // its tilt error is the bias's image besides its own. Taken as independent of the bias, the
  // tilt of a tactical MEMS unit allowed 4 mg of bias was 5.8 mrad off while said to be known
  // to 1 mrad, and a curve turned it into an acceleration along the rail (decision 0035).
  const Eigen::Vector3d f_n(0.0, 0.0,
                            normalGravity_mps2(start.position.lat_rad, start.position.h_m));
  const ErrorMatrix dynamics = errorDynamics(start, f_n);
  const Eigen::Matrix2d tilt_to_horizontal_acceleration =
      dynamics.block<2, 2>(kVelocity, kAttitude);
  ErrorMatrix levelled = ErrorMatrix::Identity();
  levelled.block<2, 3>(kAttitude, kAccelBias) =
      -tilt_to_horizontal_acceleration.inverse() * dynamics.block<2, 3>(kVelocity, kAccelBias);
  return levelled * independent * levelled.transpose();
}

/// The standing measurements' noise in n: `along` on the rail's horizontal direction when the
/// rail's yaw is known, `across` on the two others (the cab's swing); `across` on all three
/// without it.
Eigen::Matrix3d standingNoise(const AlignmentConfig& config, double along, double across) {
  Eigen::Matrix3d noise = Eigen::Matrix3d::Identity() * across * across;
  if (config.rail_yaw_rad) {
    const Eigen::Vector3d tangent(std::cos(*config.rail_yaw_rad), std::sin(*config.rail_yaw_rad),
                                  0.0);
    noise += (along * along - across * across) * tangent * tangent.transpose();
  }
  return noise;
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
  // White noise per sample of sigma over a period h integrates to a random walk of
  // sigma^2 h per second.
  TrackFilterNoise noise;
  noise.angle_random_walk = config.gyro_noise_radps * config.gyro_noise_radps * sample_period_s;
  noise.velocity_random_walk = config.accel_noise_mps2 * config.accel_noise_mps2 * sample_period_s;
  noise.gyro_bias_walk = config.gyro_bias_walk;
  noise.accel_bias_walk = config.accel_bias_walk;
  TrackFilter filter(initialCovariance(config, start), noise);
  const Eigen::Matrix3d zero_velocity_noise =
      standingNoise(config, config.along_rail_velocity_sigma_mps, config.zero_velocity_sigma_mps);
  MeasurementJacobian<3> known_position = MeasurementJacobian<3>::Zero();
  known_position.block<3, 3>(0, kPosition).setIdentity();
  const Eigen::Matrix3d known_position_noise =
      standingNoise(config, config.along_rail_position_sigma_m, config.stand_position_sigma_m);
  const EarthNavState stand = start;

  std::int64_t previous_update_ns = start.t_ns;
  for (const ImuSample& sample : window) {
    const auto update = strapdown.push(sample);
    if (!update) {
      continue;
    }
    const double dt_s = secondsFromNanoseconds(update->state.t_ns - previous_update_ns);
    previous_update_ns = update->state.t_ns;
    EarthNavState state = update->state;
    filter.predict(state, state.q_nb * update->increment.velocityIncrement() / dt_s, dt_s);
    // The vehicle is still at a known place: the computed velocity is the velocity error, and
    // the computed position's offset from the stand the position error.
    constexpr double kNoGate = std::numeric_limits<double>::infinity();
    filter.update<3>(state.v_n, zeroVelocityJacobian(), zero_velocity_noise, kNoGate);
    filter.update<3>(errorBetween(state, stand).segment<3>(kPosition), known_position,
                     known_position_noise, kNoGate);
    // Closed loop: feed the estimate back; the filter restarts from zero.
    OdometerErrors no_odometer;
    filter.feedback(state, biases, no_odometer);
    strapdown.setState(state);
    strapdown.setCalibration(biases);
  }

  AlignmentResult result;
  result.state = strapdown.state();
  // Still by assumption: velocity and position are known exactly.
  result.state.v_n.setZero();
  result.state.position = config.position;
  result.estimated_biases = biases;
  result.covariance = filter.navigationCovariance();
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
  const double tolerance = stillnessTolerance_mps2(config, gravity);
  if (std::abs(mean_f_b.norm() - gravity) > tolerance) {
    return Error{"mean specific force over the alignment window is " +
                 std::to_string(mean_f_b.norm()) + " m/s^2; expected gravity, " +
                 std::to_string(gravity) + " m/s^2, within " + std::to_string(tolerance) +
                 " m/s^2: the IMU was not still"};
  }
  Eigen::Quaterniond coarse =
      coarseAlignment(mean_f_b, sum_dtheta / duration_s, config.position.lat_rad);
  if (config.rail_yaw_rad) {
    EulerAngles euler = eulerFromQuaternion(coarse);
    euler.yaw_rad = *config.rail_yaw_rad;
    coarse = quaternionFromEuler(euler);
  }
  return fineAlignment(window, coarse, config);
}

}  // namespace monorail::navigation
