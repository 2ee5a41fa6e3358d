#include "monorail/navigation/alignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "monorail/simulation/classical_motion.hpp"
#include "monorail/simulation/imu_error_model.hpp"

namespace monorail::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const Geodetic kPaperSite{(39.0 + 56.0 / 60.0) * kDeg, (116.0 + 20.0 / 60.0) * kDeg, 50.0};
constexpr std::int64_t kPeriod_ns = 10'000'000;

std::vector<ImuSample> stationaryWindow(const simulation::StationaryOnEarth& stand, double seconds,
                                        const simulation::ImuErrorModel& errors,
                                        std::uint64_t seed) {
  simulation::ImuErrorInjector injector(errors, seed);
  std::vector<ImuSample> samples;
  const auto count = static_cast<std::int64_t>(seconds * 100.0);
  for (std::int64_t k = 0; k < count; ++k) {
    samples.push_back(injector.apply(stand.sample(k * kPeriod_ns, (k + 1) * kPeriod_ns), 0.01));
  }
  return samples;
}

/// Levelling and heading errors. Euler differences would mix them on a tilted body (a heading
/// error leaks into pitch by sin(roll)), so the error rotation is taken in n and resolved about
/// the horizontal forward axis (roll), the horizontal left axis (pitch) and Up (heading).
struct AttitudeError {
  double roll_rad;
  double pitch_rad;
  double heading_rad;
};

AttitudeError attitudeError(const Eigen::Quaterniond& estimate, const Eigen::Quaterniond& truth) {
  const Eigen::Vector3d error_n = rotationVectorFromQuaternion(estimate * truth.conjugate());
  const double yaw = eulerFromQuaternion(truth).yaw_rad;
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  return {error_n.dot(forward), error_n.dot(left), error_n.z()};
}

/// The limits of a stationary alignment: tilt bias/g from the accelerometers, heading
/// eps / (omega_ie cos L) from the gyros (gyrocompassing).
struct AlignmentLimits {
  double tilt_rad;
  double heading_rad;
};

/// The paper's unit with its stated biases held constant: the limits below are those of
/// constant biases, so its bias instability is left out.
simulation::ImuErrorModel paperUnit() {
  simulation::ImuErrorModel unit =
      simulation::ImuErrorModel::statedOnEveryAxis(ImuSpecification::paperFibreOptic());
  unit.noise.gyro_instability_radps = 0.0;
  unit.noise.accel_instability_mps2 = 0.0;
  return unit;
}

AlignmentLimits paperLimits() {
  const simulation::ImuErrorModel fog = paperUnit();
  const double g = normalGravity_mps2(kPaperSite.lat_rad, kPaperSite.h_m);
  return {
      fog.deterministic.accel.bias.x() / g,
      fog.deterministic.gyro.bias.x() / (wgs84::kEarthRate_radps * std::cos(kPaperSite.lat_rad))};
}

class PaperAlignment : public ::testing::TestWithParam<double> {};

TEST_P(PaperAlignment, ReachesTheBiasLimitsIn300Seconds) {
  // GIVEN the paper's fibre-optic IMU standing still for 300 s, turned to the given yaw
  const simulation::StationaryOnEarth stand{kPaperSite,
                                            {1.5 * kDeg, -2.5 * kDeg, GetParam() * kDeg}};
  const auto window = stationaryWindow(stand, 300.0, paperUnit(), 7);
  AlignmentConfig config;
  config.position = kPaperSite;
  // WHEN it aligns
  const auto aligned = alignStationary(window, config);
  ASSERT_TRUE(aligned) << aligned.error().message;
  // THEN roll and pitch are within twice bias/g, heading within twice the gyrocompass limit
  const AttitudeError error = attitudeError(aligned.value().state.q_nb, stand.truth(0).q_nb);
  const AlignmentLimits limits = paperLimits();
  EXPECT_LT(std::abs(error.roll_rad), 2.0 * limits.tilt_rad);
  EXPECT_LT(std::abs(error.pitch_rad), 2.0 * limits.tilt_rad);
  EXPECT_LT(std::abs(error.heading_rad), 2.0 * limits.heading_rad);
  EXPECT_EQ(aligned.value().samples_used, window.size());
}

INSTANTIATE_TEST_SUITE_P(Headings, PaperAlignment, ::testing::Values(0.0, 75.0, -140.0));

TEST(FineAlignment, RecoversFromAOneDegreeCoarseHeadingError) {
  // GIVEN a coarse attitude one degree off in heading and half a degree in roll
  const simulation::StationaryOnEarth stand{kPaperSite, {0.0, 0.0, 20.0 * kDeg}};
  const auto window = stationaryWindow(stand, 300.0, paperUnit(), 11);
  const Eigen::Quaterniond start = quaternionFromEuler({0.5 * kDeg, 0.0, 21.0 * kDeg});
  AlignmentConfig config;
  config.position = kPaperSite;
  config.initial_heading_sigma_rad = 2.0 * kDeg;
  config.initial_tilt_sigma_rad = 1.0 * kDeg;
  // WHEN the Kalman filter gyrocompasses over 300 s
  const auto aligned = fineAlignment(window, start, config);
  ASSERT_TRUE(aligned) << aligned.error().message;
  // THEN the errors shrink to the bias limits (the coarse error was 20 times the limit)
  const AttitudeError error = attitudeError(aligned.value().state.q_nb, stand.truth(0).q_nb);
  const AlignmentLimits limits = paperLimits();
  EXPECT_LT(std::abs(error.roll_rad), 2.0 * limits.tilt_rad);
  EXPECT_LT(std::abs(error.heading_rad), 2.0 * limits.heading_rad);
}

TEST(Alignment, TakesTheRailsHeadingWhereEarthRateCannotGiveIt) {
  // GIVEN a tactical MEMS IMU, whose gyro bias is of the size of Earth rate, standing 60 s on
  // a rail whose yaw is known to 0.2 degrees
  const simulation::StationaryOnEarth stand{kPaperSite, {0.3 * kDeg, -0.4 * kDeg, 30.0 * kDeg}};
  const simulation::ImuErrorModel mems =
      simulation::ImuErrorModel::statedOnEveryAxis(ImuSpecification::tacticalMems());
  const auto window = stationaryWindow(stand, 60.0, mems, 5);
  AlignmentConfig config;
  config.position = kPaperSite;
  config.gyro_noise_radps = mems.noise.gyroSampleSigma_radps(0.01);
  config.accel_noise_mps2 = mems.noise.accelSampleSigma_mps2(0.01);
  config.gyro_bias_sigma_radps = mems.deterministic.gyro.bias.norm();
  config.accel_bias_sigma_mps2 = mems.deterministic.accel.bias.norm();
  const auto gyrocompassed = alignStationary(window, config);
  config.rail_yaw_rad = 30.2 * kDeg;
  config.initial_heading_sigma_rad = 0.2 * kDeg;
  // WHEN it aligns with the rail's yaw, and without
  const auto railed = alignStationary(window, config);
  ASSERT_TRUE(railed) << railed.error().message;
  ASSERT_TRUE(gyrocompassed) << gyrocompassed.error().message;
  // THEN gyrocompassing is degrees off, and the rail's heading holds; the tilt is as good as
  // the accelerometer bias allows
  const AttitudeError without =
      attitudeError(gyrocompassed.value().state.q_nb, stand.truth(0).q_nb);
  const AttitudeError with = attitudeError(railed.value().state.q_nb, stand.truth(0).q_nb);
  EXPECT_GT(std::abs(without.heading_rad), 5.0 * kDeg);
  EXPECT_LT(std::abs(with.heading_rad), 0.5 * kDeg);
  const double tilt_limit_rad = 2.0 * mems.deterministic.accel.bias.norm() / 9.8;
  EXPECT_LT(std::abs(with.roll_rad), tilt_limit_rad);
  EXPECT_LT(std::abs(with.pitch_rad), tilt_limit_rad);
}

/// A tactical MEMS unit standing on a rail whose yaw is known (30 degrees), and the alignment
/// told its noise and gyro bias; its accelerometer bias prior is the test's to choose.
const simulation::StationaryOnEarth kMemsStand{kPaperSite, {0.3 * kDeg, -0.4 * kDeg, 30.0 * kDeg}};

AlignmentConfig railAlignmentOf(const simulation::ImuErrorModel& mems) {
  AlignmentConfig config;
  config.position = kPaperSite;
  config.rail_yaw_rad = 30.0 * kDeg;
  config.gyro_noise_radps = mems.noise.gyroSampleSigma_radps(0.01);
  config.accel_noise_mps2 = mems.noise.accelSampleSigma_mps2(0.01);
  config.gyro_bias_sigma_radps = mems.deterministic.gyro.bias.norm();
  return config;
}

TEST(Alignment, AllowsTheGravityOffsetItsAccelerometerBiasPriorAllows) {
  // GIVEN a still tactical MEMS unit whose vertical accelerometer is 15 mg off: 1.5 % of
  // gravity, 3.8 sigma of a 2 mg datasheet bias drawn at twice its specification
  simulation::ImuErrorModel mems =
      simulation::ImuErrorModel::statedOnEveryAxis(ImuSpecification::tacticalMems());
  mems.deterministic.accel.bias = {0.0, 0.0, 0.147};
  const auto window = stationaryWindow(kMemsStand, 60.0, mems, 5);
  AlignmentConfig config = railAlignmentOf(mems);
  // WHEN it aligns with the fibre-optic unit's bias prior, and with its own (2 mg twice over)
  const auto as_fibre_optic = alignStationary(window, config);
  config.accel_bias_sigma_mps2 = 2.0 * mems.noise.accelBiasPrior_mps2();  // bias_margin 2
  const auto as_mems = alignStationary(window, config);
  // THEN the offset is too large for the first, and within the second's five sigma
  ASSERT_FALSE(as_fibre_optic);
  EXPECT_NE(as_fibre_optic.error().message.find("not still"), std::string::npos);
  ASSERT_TRUE(as_mems) << as_mems.error().message;
}

TEST(Alignment, KnowsItsTiltOnlyAsWellAsItsAccelerometersBias) {
  // GIVEN a still tactical MEMS unit with 5 mg of bias on its horizontal accelerometers
  // (1.3 sigma of a 2 mg datasheet bias allowed for twice over), whose levelling takes it up
  // as a 5 mrad tilt no standing measurement can tell from a level unit without bias
  simulation::ImuErrorModel mems =
      simulation::ImuErrorModel::statedOnEveryAxis(ImuSpecification::tacticalMems());
  mems.deterministic.accel.bias = {0.049, -0.049, 0.0};
  const auto window = stationaryWindow(kMemsStand, 60.0, mems, 5);
  AlignmentConfig config = railAlignmentOf(mems);
  config.accel_bias_sigma_mps2 = 2.0 * mems.noise.accelBiasPrior_mps2();  // bias_margin 2
  // WHEN it aligns
  const auto aligned = alignStationary(window, config);
  ASSERT_TRUE(aligned) << aligned.error().message;
  // THEN its tilt is off by about the bias over gravity (7 mrad), and its covariance says as
  // much about each level axis: the levelling's 1 mrad alone put one 7 sigma off
  const Eigen::Vector3d error_n = rotationVectorFromQuaternion(
      aligned.value().state.q_nb * kMemsStand.truth(0).q_nb.conjugate());
  EXPECT_GT(error_n.head<2>().norm(), 6e-3);
  const ErrorMatrix& covariance = aligned.value().covariance;
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_LT(std::abs(error_n(axis)), 2.0 * std::sqrt(covariance(axis, axis))) << "axis " << axis;
  }
}

TEST(CoarseAlignment, IsExactForPerfectSensors) {
  const simulation::StationaryOnEarth stand{kPaperSite, {3.0 * kDeg, 4.0 * kDeg, 100.0 * kDeg}};
  const ImuSample sample = stand.sample(0, kPeriod_ns);
  const Eigen::Quaterniond q =
      coarseAlignment(sample.dv_b / 0.01, sample.dtheta_b / 0.01, kPaperSite.lat_rad);
  EXPECT_LT(q.angularDistance(stand.truth(0).q_nb), 1e-9);
}

TEST(Alignment, RefusesAWindowTooShortForTwoUpdates) {
  const simulation::StationaryOnEarth stand{kPaperSite, {}};
  const auto window = stationaryWindow(stand, 0.05, {}, 1);
  AlignmentConfig config;
  config.position = kPaperSite;
  const auto aligned = alignStationary(window, config);
  ASSERT_FALSE(aligned);
  EXPECT_NE(aligned.error().message.find("expected at least 8"), std::string::npos)
      << aligned.error().message;
}

TEST(Alignment, RefusesAnImuThatIsNotStill) {
  // An eastward-moving IMU feels the same gravity; one that accelerates does not.
  std::vector<ImuSample> window;
  for (std::int64_t k = 1; k <= 1000; ++k) {
    window.push_back(ImuSample{k * kPeriod_ns, Eigen::Vector3d::Zero(), {0.02, 0.0, 0.098}});
  }
  AlignmentConfig config;
  config.position = kPaperSite;
  const auto aligned = alignStationary(window, config);
  ASSERT_FALSE(aligned);
  EXPECT_NE(aligned.error().message.find("not still"), std::string::npos);
}

}  // namespace
}  // namespace monorail::navigation
