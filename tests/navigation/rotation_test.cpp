#include "monorail/navigation/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace monorail::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(RotationVector, RoundTripsThroughTheQuaternionForLargeAndTinyAngles) {
  for (const double angle : {3.0, 1.0, 1e-3, 1e-5, 1e-9, 0.0}) {
    const Eigen::Vector3d rotation_vector = Eigen::Vector3d(0.3, -0.5, 0.8).normalized() * angle;
    const Eigen::Quaterniond q = quaternionFromRotationVector(rotation_vector);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15) << angle;
    EXPECT_NEAR((rotationVectorFromQuaternion(q) - rotation_vector).norm(), 0.0,
                1e-15 * std::max(1.0, angle))
        << angle;
    // Agrees with Eigen's angle-axis.
    if (angle > 0.0) {
      const Eigen::Quaterniond reference(Eigen::AngleAxisd(angle, rotation_vector.normalized()));
      EXPECT_NEAR(q.angularDistance(reference), 0.0, 1e-15) << angle;
    }
  }
}

TEST(RotationVector, SeriesBranchJoinsTheExactBranchSmoothly) {
  // Either side of the 1e-4 rad switch the two forms agree to rounding.
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;
  const Eigen::Quaterniond below = quaternionFromRotationVector(axis * 0.99999e-4);
  const Eigen::Quaterniond above = quaternionFromRotationVector(axis * 1.00001e-4);
  EXPECT_NEAR(below.angularDistance(above), 0.00002e-4, 1e-18);
}

TEST(RotationVector, TakesTheShortWayForNegatedQuaternions) {
  const Eigen::Quaterniond q = quaternionFromRotationVector({0.0, 0.0, 0.5});
  const Eigen::Quaterniond negated(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR((rotationVectorFromQuaternion(negated) - Eigen::Vector3d(0.0, 0.0, 0.5)).norm(), 0.0,
              1e-15);
}

TEST(Euler, YawIsCounterClockwiseFromEastAndPitchIsNoseUp) {
  // Yaw 90 deg turns the body's forward axis from East to North.
  const Eigen::Quaterniond yaw90 = quaternionFromEuler({0.0, 0.0, 90.0 * kDeg});
  EXPECT_NEAR((yaw90 * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  // Pitch 10 deg lifts the nose.
  const Eigen::Quaterniond pitch = quaternionFromEuler({0.0, 10.0 * kDeg, 0.0});
  EXPECT_NEAR((pitch * Eigen::Vector3d::UnitX()).z(), std::sin(10.0 * kDeg), 1e-15);
  // Roll 10 deg lowers the right side: the left axis (y) rises.
  const Eigen::Quaterniond roll = quaternionFromEuler({10.0 * kDeg, 0.0, 0.0});
  EXPECT_NEAR((roll * Eigen::Vector3d::UnitY()).z(), std::sin(10.0 * kDeg), 1e-15);
}

TEST(Euler, RoundTripsAwayFromGimbalLock) {
  const EulerAngles euler{12.0 * kDeg, -33.0 * kDeg, 147.0 * kDeg};
  const EulerAngles back = eulerFromQuaternion(quaternionFromEuler(euler));
  EXPECT_NEAR(back.roll_rad, euler.roll_rad, 1e-14);
  EXPECT_NEAR(back.pitch_rad, euler.pitch_rad, 1e-14);
  EXPECT_NEAR(back.yaw_rad, euler.yaw_rad, 1e-14);
}

TEST(Skew, IsTheCrossProductMatrix) {
  const Eigen::Vector3d a(1.0, -2.0, 3.0);
  const Eigen::Vector3d b(0.5, 4.0, -1.0);
  EXPECT_NEAR((skew(a) * b - a.cross(b)).norm(), 0.0, 1e-15);
}

TEST(Rotation, RemainderNearestIsStdRemainder) {
  // GIVEN angles and chainages over ten thousand periods, and periods short and long
  std::uint64_t state = 1;
  const auto uniform = [&state] {  // a 64-bit LCG, enough to spread the arguments
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (const double y : {2.0 * std::numbers::pi, 6.0, 2.7, 0.001}) {
    for (int i = 0; i < 10000; ++i) {
      const double x = (uniform() - 0.5) * 2e4 * y;
      // THEN each is std::remainder's, to the bit
      EXPECT_EQ(remainderNearest(x, y), std::remainder(x, y)) << x << " " << y;
    }
  }
  // AND a small angle comes back as it is
  EXPECT_EQ(wrappedAngle(1e-9), 1e-9);
  EXPECT_EQ(wrappedAngle(-3.0), -3.0);
}

}  // namespace
}  // namespace monorail::navigation
