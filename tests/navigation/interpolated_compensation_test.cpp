// The interpolated compensation against the closed forms of classical coning and sculling at a
// radian per sample (the crane's 16 Hz wheel modes at 100 Hz), beside the paper's two-sample
// algorithm at the same sample rate; and its bookkeeping of history and stream start.
#include "monorail/navigation/interpolated_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "monorail/navigation/rotation.hpp"
#include "monorail/simulation/classical_motion.hpp"

namespace monorail::navigation {
namespace {

constexpr std::int64_t kSample_ns = 10'000'000;  // 100 Hz
constexpr double kSample_s = 0.01;
/// 16 Hz: one radian per sample, as the wheel modes at 100 Hz.
const double kRate_radps = 2.0 * std::numbers::pi * 16.0;
constexpr int kSamples = 16000;  // 160 s: 2560 periods of 16 Hz, to the whole period 2560

template <typename Motion>
InertialNavState navigate(const Motion& motion, Strapdown<InertialFrame> strapdown) {
  for (std::int64_t k = 0; k < kSamples; ++k) {
    (void)strapdown.push(motion.sample(k * kSample_ns, (k + 1) * kSample_ns));
  }
  return strapdown.state();
}

/// The computed attitude's error about z, true minus computed, and what true coning turns by.
struct ConingResult {
  double error_rad;
  double true_drift_rad;
};

ConingResult coningError(Strapdown<InertialFrame> strapdown,
                         const simulation::ClassicalConing& coning, std::int64_t end_ns) {
  const InertialNavState state = navigate(coning, std::move(strapdown));
  // The interpolated strapdown is some samples behind: compare at its own time.
  const double t_s = secondsFromNanoseconds(state.t_ns);
  EXPECT_GT(state.t_ns, end_ns - 10 * kSample_ns);
  const Eigen::Quaterniond error = state.q_ib.conjugate() * coning.attitude(t_s);
  const double a = coning.half_angle_rad;
  return {rotationVectorFromQuaternion(error).z(),
          2.0 * kRate_radps * std::sin(a / 2) * std::sin(a / 2) * t_s};
}

TEST(InterpolatedCompensation, ConingAtARadianPerSampleTwoOrdersBetterThanThePapersTwoSample) {
  // GIVEN classical coning of 1 mrad half-angle at 16 Hz, sampled at 100 Hz for 160 s
  const simulation::ClassicalConing coning{1e-3, kRate_radps};
  InertialNavState initial;
  initial.q_ib = coning.attitude(0.0);
  const std::int64_t end = kSamples * kSample_ns;
  const ConingResult paper = coningError(Strapdown<InertialFrame>(2, initial), coning, end);
  const ConingResult interpolated =
      coningError(Strapdown<InertialFrame>(InterpolatedCompensation{4}, initial), coning, end);
  // THEN the paper's algorithm misses a part of the true coning drift (measured 30 %), and the
  // interpolation leaves less than a hundredth of what that misses
  RecordProperty("paper_error_rad", std::to_string(paper.error_rad));
  RecordProperty("interpolated_error_rad", std::to_string(interpolated.error_rad));
  EXPECT_GT(std::abs(paper.error_rad), 0.01 * std::abs(paper.true_drift_rad));  // 30 %
  EXPECT_LT(std::abs(interpolated.error_rad), 0.01 * std::abs(paper.error_rad));
}

TEST(InterpolatedCompensation, ScullingAtARadianPerSampleTwoOrdersBetterThanThePapersTwoSample) {
  // GIVEN classical sculling of 1 mrad and 1 m/s^2 at 16 Hz, sampled at 100 Hz
  const simulation::ClassicalSculling sculling{1e-3, kRate_radps, 1.0};
  const auto error_z = [&](Strapdown<InertialFrame> strapdown) {
    const InertialNavState state = navigate(sculling, std::move(strapdown));
    // Compare at the last whole period the strapdown has reached.
    const double period_s = 1.0 / 16.0;
    const double t_s = secondsFromNanoseconds(state.t_ns);
    EXPECT_NEAR(std::fmod(t_s + 1e-9, period_s), 0.0, 2e-9) << "a whole period";
    return sculling.velocityAtWholePeriods(t_s).z() - state.v_i.z();
  };
  const double rectified = sculling.velocityAtWholePeriods(16000 * kSample_s).z();
  const double paper = error_z(Strapdown<InertialFrame>(2, InertialNavState{}));
  // The interpolated strapdown lags 4 samples, not a whole period: stop it at one.
  InertialNavState initial;
  Strapdown<InertialFrame> interpolated(InterpolatedCompensation{4}, initial);
  for (std::int64_t k = 0; k < kSamples + 4; ++k) {
    (void)interpolated.push(sculling.sample(k * kSample_ns, (k + 1) * kSample_ns));
  }
  const double t_s = secondsFromNanoseconds(interpolated.state().t_ns);
  const double interpolated_error =
      sculling.velocityAtWholePeriods(t_s).z() - interpolated.state().v_i.z();
  RecordProperty("paper_error_mps", std::to_string(paper));
  RecordProperty("interpolated_error_mps", std::to_string(interpolated_error));
  EXPECT_GT(std::abs(paper), 0.01 * std::abs(rectified));  // 30 %
  EXPECT_LT(std::abs(interpolated_error), 0.01 * std::abs(paper));
}

TEST(InterpolatedCompensation, IntegratesEverySampleOnceAndNeverAHistorySample) {
  InterpolatingCompensator fresh(3);
  std::vector<std::int64_t> times;
  for (std::int64_t k = 1; k <= 20; ++k) {
    for (const auto& c :
         fresh.push({k * kSample_ns, Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(0, 0, 0.1)})) {
      times.push_back(c.t_end_ns);
    }
  }
  // Without history the first window integrates its first four samples at once; then one
  // each, three behind.
  ASSERT_EQ(times.size(), 17u);
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(times[i], static_cast<std::int64_t>(i + 1) * kSample_ns);
  }
  InterpolatingCompensator primed(3);
  for (std::int64_t k = -2; k <= 0; ++k) primed.addHistory({k * kSample_ns, {}, {}});
  const auto first = primed.push({kSample_ns, {}, {}});
  EXPECT_TRUE(first.empty());
  for (std::int64_t k = 2; k <= 4; ++k) {
    const auto out = primed.push({k * kSample_ns, {}, {}});
    ASSERT_EQ(out.size(), k == 4 ? 1u : 0u);
    if (!out.empty()) {
      EXPECT_EQ(out.front().t_end_ns, kSample_ns);
    }
  }
}

TEST(InterpolatedCompensation, ConstantRateAndForceNeedNoCorrection) {
  InterpolatingCompensator compensator(4);
  const Eigen::Vector3d dtheta(1e-3, -2e-3, 5e-4);
  const Eigen::Vector3d dv(0.01, 0.02, 0.098);
  for (std::int64_t k = 1; k <= 12; ++k) {
    for (const auto& c : compensator.push({k * kSample_ns, dtheta, dv})) {
      // Parallel increments: no coning; sculling is the constant part's 1/2 theta x v,
      // which the rotation term already holds, so the sculling sum is zero to rounding.
      EXPECT_LT(c.increment.coning_b.norm(), 1e-18);
      EXPECT_LT(c.increment.sculling_b.norm(), 1e-15);
      EXPECT_EQ(c.increment.sum_dtheta_b, dtheta);
    }
  }
}

}  // namespace
}  // namespace monorail::navigation
