#include "monorail/navigation/imu_sample_checker.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace monorail::navigation {
namespace {

constexpr std::int64_t kPeriod_ns = 10'000'000;

ImuSample stillSample(std::int64_t t_ns) {
  return ImuSample{t_ns, Eigen::Vector3d(0.0, 5e-7, 5e-7), Eigen::Vector3d(0.0, 0.0, 0.098)};
}

TEST(ImuSampleChecker, AcceptsRegularSamplesAndLearnsThePeriod) {
  ImuSampleChecker checker;
  EXPECT_FALSE(checker.check(stillSample(kPeriod_ns)));
  EXPECT_FALSE(checker.check(stillSample(2 * kPeriod_ns)));
  EXPECT_EQ(checker.samplePeriod_ns(), kPeriod_ns);
  EXPECT_FALSE(checker.check(stillSample(3 * kPeriod_ns + 4'000'000)));  // 1.4 periods: jitter
}

TEST(ImuSampleChecker, RejectsNanAndInfinityAndKeepsGoing) {
  ImuSampleChecker checker(ImuCheckLimits{}, kPeriod_ns);
  ImuSample nan_sample = stillSample(kPeriod_ns);
  nan_sample.dtheta_b.y() = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(checker.check(nan_sample));
  EXPECT_EQ(checker.check(nan_sample)->fault, ImuFault::kNonFinite);
  ImuSample inf_sample = stillSample(kPeriod_ns);
  inf_sample.dv_b.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checker.check(inf_sample)->fault, ImuFault::kNonFinite);
  // A rejected sample does not become the reference: the next good one is accepted.
  EXPECT_FALSE(checker.check(stillSample(kPeriod_ns)));
}

TEST(ImuSampleChecker, RejectsTimeGoingBackwardsOrRepeating) {
  ImuSampleChecker checker(ImuCheckLimits{}, kPeriod_ns);
  ASSERT_FALSE(checker.check(stillSample(5 * kPeriod_ns)));
  EXPECT_EQ(checker.check(stillSample(5 * kPeriod_ns))->fault, ImuFault::kTimeNotIncreasing);
  EXPECT_EQ(checker.check(stillSample(4 * kPeriod_ns))->fault, ImuFault::kTimeNotIncreasing);
  EXPECT_FALSE(checker.check(stillSample(6 * kPeriod_ns)));
}

TEST(ImuSampleChecker, RejectsAGapOverOneAndAHalfPeriods) {
  ImuSampleChecker checker(ImuCheckLimits{}, kPeriod_ns);
  ASSERT_FALSE(checker.check(stillSample(kPeriod_ns)));
  const auto rejection = checker.check(stillSample(kPeriod_ns + 15'000'001));
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->fault, ImuFault::kGap);
  EXPECT_NE(rejection->detail.find("15000001 ns"), std::string::npos) << rejection->detail;
  EXPECT_FALSE(checker.check(stillSample(kPeriod_ns + 15'000'000)));  // exactly 1.5: accepted
}

TEST(ImuSampleChecker, RejectsRatesBeyondTheSensorsRange) {
  ImuSampleChecker checker(ImuCheckLimits{}, kPeriod_ns);
  ImuSample spin = stillSample(kPeriod_ns);
  spin.dtheta_b.x() = 25.0 * 0.01;  // 25 rad/s over 10 ms
  EXPECT_EQ(checker.check(spin)->fault, ImuFault::kOutOfRange);
  ImuSample shock = stillSample(kPeriod_ns);
  shock.dv_b.x() = 300.0 * 0.01;  // 300 m/s^2
  EXPECT_EQ(checker.check(shock)->fault, ImuFault::kOutOfRange);
}

}  // namespace
}  // namespace monorail::navigation
