#include "monorail/navigation/strapdown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "monorail/simulation/classical_motion.hpp"
#include "monorail/simulation/imu_error_model.hpp"

namespace monorail::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
/// The paper's site: 39 deg 56' N, 116 deg 20' E.
const Geodetic kPaperSite{(39.0 + 56.0 / 60.0) * kDeg, (116.0 + 20.0 / 60.0) * kDeg, 50.0};
constexpr std::int64_t kPeriod_ns = 10'000'000;  // 100 Hz
constexpr std::int64_t kSamples = 15'000;        // 150 s

template <typename Motion>
EarthNavState navigateEarth(const Motion& motion, int subsamples) {
  Strapdown<EarthFrame> strapdown(subsamples, motion.truth(0));
  for (std::int64_t k = 0; k < kSamples; ++k) {
    (void)strapdown.push(motion.sample(k * kPeriod_ns, (k + 1) * kPeriod_ns));
  }
  return strapdown.state();
}

double horizontalPositionError_m(const Geodetic& a, const Geodetic& b) {
  const double north = (a.lat_rad - b.lat_rad) * (meridianRadius_m(b.lat_rad) + b.h_m);
  const double east =
      (a.lon_rad - b.lon_rad) * (primeVerticalRadius_m(b.lat_rad) + b.h_m) * std::cos(b.lat_rad);
  return std::hypot(north, east);
}

class EarthFrameTruth : public ::testing::TestWithParam<int> {};

TEST_P(EarthFrameTruth, StationaryImuStaysPutFor150Seconds) {
  // GIVEN an IMU standing still, tilted and turned, with exact constant increments
  const simulation::StationaryOnEarth stationary{kPaperSite,
                                                 {1.0 * kDeg, -2.0 * kDeg, 30.0 * kDeg}};
  // WHEN it navigates 150 s
  const EarthNavState state = navigateEarth(stationary, GetParam());
  const EarthNavState truth = stationary.truth(state.t_ns);
  // THEN it stays on the truth: 1e-6 m/s is the bound; the third-order terms the
  // algorithm neglects, (omega_ie T)^2 f T / 6 per update, stay below 1e-9 m/s.
  EXPECT_EQ(state.t_ns, kSamples * kPeriod_ns);
  EXPECT_LT(state.v_n.head<2>().norm(), 1e-6);
  EXPECT_LT(std::abs(state.v_n.z()), 1e-6);
  EXPECT_LT(horizontalPositionError_m(state.position, truth.position), 1e-4);
  EXPECT_LT(state.q_nb.angularDistance(truth.q_nb), 1e-9);
}

TEST_P(EarthFrameTruth, EastwardAtConstantSpeedFollowsTheParallelFor150Seconds) {
  const simulation::EastwardOnParallel eastward{kPaperSite, 2.0};
  const EarthNavState state = navigateEarth(eastward, GetParam());
  const EarthNavState truth = eastward.truth(state.t_ns);
  EXPECT_LT((state.v_n - truth.v_n).head<2>().norm(), 1e-6);
  EXPECT_LT(std::abs(state.v_n.z() - truth.v_n.z()), 1e-6);
  EXPECT_LT(horizontalPositionError_m(state.position, truth.position), 1e-4);
  EXPECT_LT(state.q_nb.angularDistance(truth.q_nb), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(OneToSixSubsamples, EarthFrameTruth, ::testing::Range(1, 7));

TEST(Strapdown, UpdatesOnceEveryNSubsamples) {
  InertialNavState initial;
  Strapdown<InertialFrame> strapdown(3, initial);
  const ImuSample still{0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int updates = 0;
  for (int k = 1; k <= 9; ++k) {
    ImuSample sample = still;
    sample.t_ns = k * kPeriod_ns;
    if (strapdown.push(sample)) ++updates;
  }
  EXPECT_EQ(updates, 3);
  EXPECT_EQ(strapdown.state().t_ns, 9 * kPeriod_ns);
  // Without rotation or force the inertial state does not move.
  EXPECT_EQ(strapdown.state().v_i, Eigen::Vector3d::Zero());
  EXPECT_EQ(strapdown.state().p_i, Eigen::Vector3d::Zero());
}

TEST(Strapdown, InertialConstantAccelerationIntegratesExactly) {
  // A constant force along x: v = a t, p = a t^2 / 2; the trapezoid rule is exact here.
  InertialNavState initial;
  Strapdown<InertialFrame> strapdown(2, initial);
  for (int k = 1; k <= 100; ++k) {
    (void)strapdown.push(
        ImuSample{k * kPeriod_ns, Eigen::Vector3d::Zero(), {0.5 * 0.01, 0.0, 0.0}});
  }
  EXPECT_NEAR(strapdown.state().v_i.x(), 0.5, 1e-14);
  EXPECT_NEAR(strapdown.state().p_i.x(), 0.25, 1e-14);
}

TEST(ImuCorrector, RemovesBiasScaleFactorAndMisalignment) {
  // GIVEN deterministic errors applied without noise
  simulation::ImuErrorModel model;
  model.deterministic.gyro.bias = {1e-5, -2e-5, 3e-5};
  model.deterministic.gyro.scale_factor = {1e-4, -2e-4, 5e-5};
  model.deterministic.gyro.misalignment << 0.0, 1e-4, -2e-4, 3e-4, 0.0, 1e-4, -1e-4, 2e-4, 0.0;
  model.deterministic.accel.bias = {3e-4, 3e-4, -3e-4};
  model.deterministic.accel.scale_factor = {2e-4, 1e-4, -1e-4};
  simulation::ImuErrorInjector injector(model, 1);
  const ImuSample truth{kPeriod_ns, {1e-3, -2e-3, 5e-4}, {0.01, 0.02, 0.098}};
  const ImuSample measured = injector.apply(truth, 0.01);
  ASSERT_GT((measured.dtheta_b - truth.dtheta_b).norm(), 1e-7);
  // WHEN the calibration is removed THEN the truth comes back to rounding
  const ImuSample corrected = ImuCorrector(model.deterministic).correct(measured, 0.01);
  EXPECT_NEAR((corrected.dtheta_b - truth.dtheta_b).norm(), 0.0, 1e-17);
  EXPECT_NEAR((corrected.dv_b - truth.dv_b).norm(), 0.0, 1e-16);
}

TEST(GaussianSource, IsReproducibleAndStandardNormal) {
  simulation::GaussianSource a(42);
  simulation::GaussianSource b(42);
  double sum = 0.0;
  double sum_squares = 0.0;
  constexpr int kDraws = 100'000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    sum += x;
    sum_squares += x * x;
  }
  // Mean within 4 standard errors (1/sqrt(n)); variance within 4 of its (sqrt(2/n)).
  EXPECT_NEAR(sum / kDraws, 0.0, 4.0 / std::sqrt(kDraws));
  EXPECT_NEAR(sum_squares / kDraws, 1.0, 4.0 * std::sqrt(2.0 / kDraws));
}

}  // namespace
}  // namespace monorail::navigation
