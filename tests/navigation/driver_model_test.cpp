#include "monorail/navigation/driver_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "monorail/simulation/cab_trajectory.hpp"

namespace monorail::navigation {
namespace {

TEST(DriverModel, ReactsAfterItsDelayAndKeepsToTheDrivesLimits) {
  // GIVEN a driver told at t = 1 s to go 2 m/s, and at t = 40 s to stop
  const DriverModelConfig config;
  DriverModel driver(config, 10.0);
  driver.command(1.0, 2.0);
  driver.advanceTo(40.0);
  driver.command(40.0, 0.0);
  driver.advanceTo(80.0);
  // THEN nothing moves before the reaction delay has passed
  EXPECT_EQ(driver.chainage(1.0 + config.reaction_delay_s - 0.002).first, 0.0);
  EXPECT_GT(driver.chainage(1.0 + config.reaction_delay_s + 0.1).first, 0.0);
  // and acceleration, braking and jerk stay within the limits (1e-9: rounding of the steps)
  double max_a = 0.0, min_a = 0.0, max_jerk = 0.0, min_v = 0.0;
  for (double t = 0.0; t < 80.0; t += 0.01) {
    const Jet here = driver.chainage(t);
    const Jet later = driver.chainage(t + 0.01);
    max_a = std::max(max_a, here.second);
    min_a = std::min(min_a, here.second);
    min_v = std::min(min_v, here.first);
    if (here.first > 1e-9 && later.first > 1e-9) {  // the hold at rest may jump
      max_jerk = std::max(max_jerk, std::abs(later.second - here.second) / 0.01);
    }
  }
  EXPECT_LE(max_a, config.max_acceleration_mps2 + 1e-9);
  EXPECT_GE(min_a, -config.max_deceleration_mps2 - 1e-9);
  EXPECT_LE(max_jerk, config.max_jerk_mps3 + 1e-6);
  EXPECT_GE(min_v, 0.0);
  // It cruised at the command and stands still at the end: the stop took at least the delay
  // at 2 m/s plus braking at the limit, 1.6 + 4 m.
  EXPECT_NEAR(driver.chainage(39.0).first, 2.0, 1e-3);
  EXPECT_EQ(driver.chainage(80.0).first, 0.0);
  const double stop_distance = driver.chainage(80.0).value - driver.chainage(40.0).value;
  EXPECT_GT(stop_distance,
            2.0 * config.reaction_delay_s + 4.0 / (2.0 * config.max_deceleration_mps2));
}

TEST(DriverModel, ChainageCarriesItsExactDerivatives) {
  DriverModel driver(DriverModelConfig{}, 0.0);
  driver.command(0.0, 1.5);
  driver.advanceTo(20.0);
  for (const double t : {2.0003, 5.5551, 12.34567}) {
    const double h = 1e-5;  // inside one 1 ms step
    const Jet j = driver.chainage(t);
    EXPECT_NEAR((driver.chainage(t + h).value - driver.chainage(t - h).value) / (2 * h), j.first,
                1e-9);
    EXPECT_NEAR((driver.chainage(t + h).first - driver.chainage(t - h).first) / (2 * h), j.second,
                1e-7);
  }
}

TEST(DriverModel, ADrivenRunIsAsConsistentAsAPlannedOne) {
  // GIVEN the driver taking the crane 60 m along a curve and stopping it, no vibration
  simulation::TrackGeometryConfig track;
  track.segments = {{40.0, 0.0, 0.01, 0.0, 0.01}, {60.0, 0.01, 0.0, 0.01, 0.0}};
  const simulation::TrackGeometry geometry(track);
  DriverModel driver(DriverModelConfig{}, 5.0);
  driver.command(1.0, 2.0);
  driver.command(30.0, 0.0);
  driver.advanceTo(50.0);
  const simulation::CabTrajectory trajectory(geometry, driver, nullptr, 1.5, 1.2);
  const simulation::ImuSynthesizer imu(trajectory);
  // WHEN a perfect IMU at 100 Hz drives the strapdown (N = 4)
  Strapdown<EarthFrame> strapdown(4, trajectory.truth(0));
  for (std::int64_t k = 0; k < 4800; ++k) {
    (void)strapdown.push(imu.sample(k * 10'000'000, (k + 1) * 10'000'000));
  }
  // THEN it ends within 1 mm and 1e-6 rad of the truth (the jerk steps fall on the 1 ms knots
  // where the quadrature splits)
  const EarthNavState truth = trajectory.truth(strapdown.state().t_ns);
  const double north = (strapdown.state().position.lat_rad - truth.position.lat_rad) *
                       meridianRadius_m(truth.position.lat_rad);
  const double east = (strapdown.state().position.lon_rad - truth.position.lon_rad) *
                      primeVerticalRadius_m(truth.position.lat_rad) *
                      std::cos(truth.position.lat_rad);
  EXPECT_LT(std::hypot(north, east), 1e-3);
  EXPECT_LT(std::abs(strapdown.state().position.h_m - truth.position.h_m), 1e-3);
  EXPECT_LT(strapdown.state().q_nb.angularDistance(truth.q_nb), 1e-6);
}

TEST(DriverModelConfig, ValidationNamesTheField) {
  DriverModelConfig config;
  config.max_deceleration_mps2 = 0.0;
  const auto result = validate(config);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message.rfind("max_deceleration_mps2: expected", 0), 0u);
}

}  // namespace
}  // namespace monorail::navigation
