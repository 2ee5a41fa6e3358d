// The track filter's covariance against the spread of its own errors: a Monte Carlo of a crane
// running east along a straight rail with the paper's fibre-optic IMU (random biases and noise
// at its specification), rail-constraint and non-holonomic updates and a tag fix every 5 s.
#include "monorail/navigation/track_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "monorail/simulation/classical_motion.hpp"
#include "monorail/simulation/imu_error_model.hpp"

namespace monorail::navigation {
namespace {

using namespace error_state;
constexpr double kDeg = std::numbers::pi / 180.0;
const Geodetic kSite{(39.0 + 56.0 / 60.0) * kDeg, (116.0 + 20.0 / 60.0) * kDeg, 0.0};

constexpr double kGyroBiasSigma = 0.01 * kDeg / 3600.0;
constexpr double kAccelBiasSigma = 30e-6 * 9.80665;
constexpr double kRailSigma_m = 0.01;
constexpr double kNonHolonomicSigma_mps = 1e-3;
constexpr double kFixSigma_m = 0.02;

ErrorMatrix initialCovariance() {
  ErrorVector sigma;
  sigma << 3e-5, 3e-5, 1e-3, Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.05),
      Eigen::Vector3d::Constant(kGyroBiasSigma), Eigen::Vector3d::Constant(kAccelBiasSigma);
  return sigma.array().square().matrix().asDiagonal();
}

/// One run; returns the normalised estimation error squared of attitude, velocity and position
/// at its end.
double runOnce(std::uint64_t seed) {
  simulation::GaussianSource gaussian(seed);
  const auto draw = [&](double sigma) { return sigma * gaussian.next(); };
  const simulation::EastwardOnParallel truth{kSite, 2.0};
  simulation::ImuErrorModel errors =
      simulation::ImuErrorModel::statedOnEveryAxis(ImuSpecification::paperFibreOptic());
  for (int axis = 0; axis < 3; ++axis) {
    errors.deterministic.gyro.bias(axis) = draw(kGyroBiasSigma);
    errors.deterministic.accel.bias(axis) = draw(kAccelBiasSigma);
  }
  simulation::ImuErrorInjector imu(errors, seed + 1000);
  const ErrorMatrix p0 = initialCovariance();
  ErrorVector dx0 = ErrorVector::Zero();
  for (int i = 0; i < 9; ++i) dx0(i) = draw(std::sqrt(p0(i, i)));

  constexpr double kPeriod_s = 0.01;
  TrackFilterNoise noise;
  noise.angle_random_walk = errors.noise.angle_random_walk * errors.noise.angle_random_walk;
  noise.velocity_random_walk =
      errors.noise.velocity_random_walk * errors.noise.velocity_random_walk;
  noise.gyro_bias_walk = errors.noise.gyroBiasWalk();
  noise.accel_bias_walk = errors.noise.accelBiasWalk();
  TrackFilter filter(p0, noise);
  ImuCalibration calibration;
  Strapdown<EarthFrame> strapdown(4, withError(truth.truth(0), dx0), calibration);
  constexpr std::int64_t kPeriod_ns = 10'000'000;
  for (std::int64_t k = 0; k < 6000; ++k) {  // 60 s
    const auto update =
        strapdown.push(imu.apply(truth.sample(k * kPeriod_ns, (k + 1) * kPeriod_ns), kPeriod_s));
    if (!update) continue;
    EarthNavState nav = update->state;
    const Eigen::Vector3d f_n = nav.q_nb * update->increment.velocityIncrement() / 0.04;
    filter.predict(nav, f_n, 0.04);
    const ErrorVector error = errorBetween(nav, truth.truth(nav.t_ns));
    // The rail runs east: cross-track is north, vertical is up; the crane moves along it only.
    const Eigen::Vector2d rail(error(kPosition + 1) + draw(kRailSigma_m),
                               error(kPosition + 2) + draw(kRailSigma_m));
    filter.update<2>(rail,
                     trackConstraintJacobian(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()),
                     Eigen::Matrix2d::Identity() * kRailSigma_m * kRailSigma_m, 13.82);
    const Eigen::Vector2d across =
        Eigen::Vector2d(error(kVelocity + 1), error(kVelocity + 2)) +
        Eigen::Vector2d(draw(kNonHolonomicSigma_mps), draw(kNonHolonomicSigma_mps));
    filter.update<2>(across,
                     railVelocityJacobian(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(),
                                          Eigen::Vector3d::UnitX(), nav.v_n),
                     Eigen::Matrix2d::Identity() * kNonHolonomicSigma_mps * kNonHolonomicSigma_mps,
                     13.82);
    if (nav.t_ns % 5'000'000'000 == 0) {
      const Eigen::Matrix<double, 1, 1> fix(error(kPosition) + draw(kFixSigma_m));
      filter.update<1>(fix, alongTrackJacobian(Eigen::Vector3d::UnitX()),
                       Eigen::Matrix<double, 1, 1>(kFixSigma_m * kFixSigma_m), 10.83);
    }
    OdometerErrors odometer;
    filter.feedback(nav, calibration, odometer);
    strapdown.setState(nav);
    strapdown.setCalibration(calibration);
  }
  const ErrorVector final_error =
      errorBetween(strapdown.state(), truth.truth(strapdown.state().t_ns));
  const Eigen::Matrix<double, 9, 9> p = filter.covariance().topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 9, 1> e = final_error.head<9>();
  return e.dot(p.ldlt().solve(e));
}

TEST(TrackFilter, ItsCovarianceMatchesTheSpreadOfItsErrors) {
  // GIVEN 50 runs with errors, biases and noise drawn from what the filter assumes
  constexpr int kRuns = 50;
  double nees = 0.0;
  for (int run = 0; run < kRuns; ++run) nees += runOnce(static_cast<std::uint64_t>(run + 1));
  // THEN the mean normalised error squared per state is near 1: for 50 runs of 9 states it
  // spreads by sqrt(2 / 450) = 0.067, so [0.7, 1.3] is four and a half sigma
  const double normalised = nees / kRuns / 9.0;
  RecordProperty("nees_per_state", std::to_string(normalised));
  EXPECT_GT(normalised, 0.7);
  EXPECT_LT(normalised, 1.3);
}

TEST(TrackFilter, FeedbackReturnsTheStateTheErrorDescribes) {
  const simulation::EastwardOnParallel truth{kSite, 2.0};
  ErrorMatrix p = initialCovariance();
  TrackFilter filter(p, TrackFilterNoise{});
  ErrorVector dx = ErrorVector::Zero();
  dx.head<9>() << 1e-4, -2e-4, 5e-4, 0.02, -0.01, 0.003, 0.4, -0.3, 0.1;
  EarthNavState nav = withError(truth.truth(0), dx);
  // A perfect position-and-velocity measurement set drives the estimate to the error.
  filter.update<3>(
      errorBetween(nav, truth.truth(0)).segment<3>(kPosition),
      [] {
        MeasurementJacobian<3> h = MeasurementJacobian<3>::Zero();
        h.block<3, 3>(0, kPosition).setIdentity();
        return h;
      }(),
      Eigen::Matrix3d::Identity() * 1e-12, 1e9);
  ImuCalibration calibration;
  OdometerErrors odometer;
  filter.feedback(nav, calibration, odometer);
  EXPECT_LT(errorBetween(nav, truth.truth(0)).segment<3>(kPosition).norm(), 1e-5);
}

/// A filter whose covariance couples every state with every other, the odometer's too: the
/// initial one and a wheel-speed-like update through all of them.
TrackFilter coupledFilter(const TrackFilterNoise& noise) {
  simulation::GaussianSource gaussian(11);
  ErrorMatrix spread;
  for (int i = 0; i < spread.size(); ++i) spread(i) = gaussian.next();
  const ErrorVector scale = initialCovariance().diagonal().cwiseSqrt();
  const ErrorMatrix p0 = scale.asDiagonal() *
                         (spread * spread.transpose() / 15.0 + ErrorMatrix::Identity()) *
                         scale.asDiagonal();
  TrackFilter filter(p0, noise, Eigen::Vector2d(1e-6, 1e-5).asDiagonal().toDenseMatrix());
  FilterJacobian<1> h;
  for (int i = 0; i < h.size(); ++i) h(i) = gaussian.next();
  filter.update<1>(Eigen::Matrix<double, 1, 1>(0.01), h, Eigen::Matrix<double, 1, 1>(1e-4), 1e9);
  return filter;
}

/// Each element within `fraction` of sqrt(v_i v_j) of the expected, v the variances of `scale`,
/// and the covariance exactly symmetric.
void expectCloseAndSymmetric(const FilterMatrix& p, const FilterMatrix& expected,
                             const FilterMatrix& scale, double fraction) {
  for (int i = 0; i < p.rows(); ++i) {
    for (int j = 0; j < p.cols(); ++j) {
      EXPECT_NEAR(p(i, j), expected(i, j), fraction * std::sqrt(scale(i, i) * scale(j, j)))
          << i << ", " << j;
      EXPECT_EQ(p(i, j), p(j, i)) << i << ", " << j;
    }
  }
}

EarthNavState movingState() {
  const simulation::EastwardOnParallel truth{kSite, 2.0};
  EarthNavState state = truth.truth(0);
  state.q_nb =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -0.4, 1.0).normalized()));
  state.v_n = Eigen::Vector3d(1.5, -0.7, 0.05);
  return state;
}

TEST(TrackFilter, PredictsAsTheDenseFirstOrderTransition) {
  // GIVEN a covariance coupling all 17 states and a crane turned and moving under vibration
  TrackFilterNoise noise;
  TrackFilter filter = coupledFilter(noise);
  const FilterMatrix before = filter.covariance();
  const EarthNavState state = movingState();
  const Eigen::Vector3d f_n(0.8, -1.1, 9.9);
  constexpr double kDt_s = 0.01;
  // WHEN it predicts over one update
  filter.predict(state, f_n, kDt_s);
  // THEN the covariance is Phi P Phi' + Q with Phi = I + F dt, the dense products of the error
  // model, to rounding, and exactly symmetric
  FilterMatrix phi = FilterMatrix::Identity();
  phi.topLeftCorner<kSize, kSize>() += errorDynamics(state, f_n) * kDt_s;
  FilterMatrix expected = phi * before * phi.transpose();
  expected.diagonal().segment<3>(kAttitude).array() += noise.angle_random_walk * kDt_s;
  expected.diagonal().segment<3>(kVelocity).array() += noise.velocity_random_walk * kDt_s;
  expected.diagonal().segment<3>(kGyroBias).array() += noise.gyro_bias_walk * kDt_s;
  expected.diagonal().segment<3>(kAccelBias).array() += noise.accel_bias_walk * kDt_s;
  expectCloseAndSymmetric(filter.covariance(), expected, expected, 1e-12);
}

TEST(TrackFilter, UpdatesAsTheDenseJosephForm) {
  // GIVEN the coupled covariance and a two-row measurement of every state
  TrackFilter filter = coupledFilter(TrackFilterNoise{});
  const FilterMatrix p = filter.covariance();
  simulation::GaussianSource gaussian(12);
  FilterJacobian<2> h;
  for (int i = 0; i < h.size(); ++i) h(i) = gaussian.next();
  const Eigen::Matrix2d r = Eigen::Vector2d(1e-4, 4e-4).asDiagonal();
  // WHEN it takes it
  ASSERT_TRUE(filter.update<2>(Eigen::Vector2d(0.01, -0.02), h, r, 1e9).accepted);
  // THEN the covariance is (I - K H) P (I - K H)' + K R K' of dense products, to rounding, and
  // exactly symmetric
  const Eigen::Matrix<double, filter_state::kSize, 2> k =
      p * h.transpose() * (h * p * h.transpose() + r).inverse();
  const FilterMatrix i_kh = FilterMatrix::Identity() - k * h;
  const FilterMatrix expected = i_kh * p * i_kh.transpose() + k * r * k.transpose();
  expectCloseAndSymmetric(filter.covariance(), expected, p, 1e-11);
}

}  // namespace
}  // namespace monorail::navigation
