#include "monorail/navigation/earth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace monorail::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(NormalGravity, MatchesTheWgs84ValuesOnTheEquatorAndAtThePole) {
  // TR8350.2 table 3.4: gamma_e = 9.7803253359, gamma_p = 9.8321849378 m/s^2.
  EXPECT_NEAR(normalGravity_mps2(0.0, 0.0), 9.7803253359, 1e-10);
  EXPECT_NEAR(normalGravity_mps2(90.0 * kDeg, 0.0), 9.8321849378, 1e-9);
}

TEST(NormalGravity, FallsByTheFreeAirGradientWithHeight) {
  // About 3.086e-6 s^-2 at 45 deg (TR8350.2 eq. 4-3, first order).
  const double lat = 45.0 * kDeg;
  const double gradient = (normalGravity_mps2(lat, 0.0) - normalGravity_mps2(lat, 100.0)) / 100.0;
  EXPECT_NEAR(gradient, 3.086e-6, 0.005e-6);
}

TEST(Radii, EqualTheEllipsoidsOnTheEquatorAndAtThePole) {
  const double a = wgs84::kSemiMajorAxis_m;
  const double e2 = wgs84::kEccentricitySquared;
  EXPECT_NEAR(meridianRadius_m(0.0), a * (1.0 - e2), 1e-6);
  EXPECT_NEAR(primeVerticalRadius_m(0.0), a, 1e-6);
  // At the pole both equal a / sqrt(1 - e2).
  EXPECT_NEAR(meridianRadius_m(90.0 * kDeg), a / std::sqrt(1.0 - e2), 1e-6);
  EXPECT_NEAR(primeVerticalRadius_m(90.0 * kDeg), a / std::sqrt(1.0 - e2), 1e-6);
}

TEST(EarthQuantities, EarthRateLiesInTheNorthUpPlaneAndTransportRateFollowsVelocity) {
  const Geodetic position{40.0 * kDeg, 116.0 * kDeg, 0.0};
  const EarthQuantities earth = earthQuantities(position, {10.0, 5.0, 0.0});
  EXPECT_DOUBLE_EQ(earth.omega_ie_n.x(), 0.0);
  EXPECT_NEAR(earth.omega_ie_n.norm(), wgs84::kEarthRate_radps, 1e-18);
  // North velocity turns the frame about -East, east velocity about North and Up.
  EXPECT_NEAR(earth.omega_en_n.x(), -5.0 / earth.meridian_radius_m, 1e-15);
  EXPECT_NEAR(earth.omega_en_n.y(), 10.0 / earth.prime_vertical_radius_m, 1e-15);
  EXPECT_NEAR(earth.omega_en_n.z(), 10.0 * std::tan(40.0 * kDeg) / earth.prime_vertical_radius_m,
              1e-15);
  EXPECT_LT(earth.g_n.z(), -9.80);
}

TEST(LatitudeTerms, ShiftByASmallStepEqualsTheTermsAtTheNewLatitude) {
  // The series branch (below 1e-4 rad) and the fallback both agree with direct evaluation to
  // a few units of rounding.
  const LatitudeTerms start(39.9 * kDeg);
  for (const double step : {1e-9, -3e-7, 1e-5, 0.99e-4, -2e-3}) {
    const LatitudeTerms shifted = start.shiftedBy(step);
    const LatitudeTerms direct(39.9 * kDeg + step);
    EXPECT_NEAR(shifted.sin_lat, direct.sin_lat, 4e-16) << step;
    EXPECT_NEAR(shifted.cos_lat, direct.cos_lat, 4e-16) << step;
    EXPECT_NEAR(shifted.meridianRadius(), direct.meridianRadius(), 1e-8) << step;
  }
}

}  // namespace
}  // namespace monorail::navigation
