// The stop advisor's state machine over its edge cases, and its stopping distance against the
// driver model it plans for.
#include "monorail/core/stop_advisor.hpp"

#include <gtest/gtest.h>

#include "monorail/core/driver_model.hpp"
#include "monorail/core/track_geometry.hpp"

namespace monorail::core {
namespace {

/// A straight 1 km rail with tags at 100 m and 500 m.
TrackMap straightMap() {
  TrackGeometryConfig config;
  config.segments = {{1000.0, 0.0, 0.0, 0.0, 0.0}};
  const TrackGeometry geometry(config);
  std::vector<TrackVertex> vertices;
  for (double s = 0.0; s <= 1000.0; s += 10.0) {
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
  }
  return TrackMap::build(vertices, {{"E2800000000000000000000A", 100.0, 0.01},
                                    {"E2800000000000000000000B", 500.0, 0.01}})
      .value();
}

FusedState at(double chainage_m, double speed_mps, double sigma_m) {
  FusedState state;
  state.status = NavigationStatus::kNavigating;
  state.chainage_m = chainage_m;
  state.speed_mps = speed_mps;
  state.sigma_chainage_m = sigma_m;
  return state;
}

class StopAdvisorTest : public ::testing::Test {
 protected:
  StopAdvisorTest() : map_(straightMap()), advisor_(map_, config_) {
    advisor_.setTarget({"bay 3", 300.0, 0.1});
  }
  StopAdvisorConfig config_;
  TrackMap map_;
  StopAdvisor advisor_;
};

TEST_F(StopAdvisorTest, WithoutATargetItIsIdleAndAdvisesStanding) {
  advisor_.cancelTarget();
  const StopAdvisory advisory = advisor_.advise(at(120.0, 1.0, 0.02));
  EXPECT_EQ(advisory.phase, StopPhase::kIdle);
  EXPECT_EQ(advisory.advised_speed_mps, 0.0);
}

TEST_F(StopAdvisorTest, FarFromTheTargetItCruisesThenApproachesThenBrakesOnACurve) {
  const StopAdvisory far = advisor_.advise(at(150.0, 2.0, 0.02));
  EXPECT_EQ(far.phase, StopPhase::kCruise);
  EXPECT_EQ(far.advised_speed_mps, config_.cruise_speed_mps);
  EXPECT_EQ(far.target_id, "bay 3");
  EXPECT_DOUBLE_EQ(far.distance_to_go_m, 150.0);
  // Braking from 2 m/s to creep at 0.3 m/s^2 with 0.8 s reaction takes 8.3 m.
  EXPECT_EQ(advisor_.advise(at(280.0, 2.0, 0.02)).phase, StopPhase::kApproach);
  double previous = config_.cruise_speed_mps;
  for (const double s : {292.0, 294.0, 296.0}) {
    const StopAdvisory brake = advisor_.advise(at(s, 1.0, 0.02));
    EXPECT_EQ(brake.phase, StopPhase::kBrake) << s;
    EXPECT_LT(brake.advised_speed_mps, previous) << s;
    previous = brake.advised_speed_mps;
  }
}

TEST_F(StopAdvisorTest, CreepsOverTheLastMetreThenCommandsTheStopAndHoldsIt) {
  const StopAdvisory creep = advisor_.advise(at(299.5, 0.1, 0.02));
  EXPECT_EQ(creep.phase, StopPhase::kCreep);
  EXPECT_EQ(creep.advised_speed_mps, config_.creep_speed_mps);
  // Within the creeping crane's stopping distance the stop is commanded, and stays so.
  const double stopping = advisor_.stoppingDistance_m(0.1, config_.stop_braking_mps2);
  const StopAdvisory stop = advisor_.advise(at(300.0 - 0.9 * stopping, 0.1, 0.02));
  EXPECT_EQ(stop.phase, StopPhase::kStop);
  EXPECT_EQ(stop.advised_speed_mps, 0.0);
  EXPECT_EQ(advisor_.advise(at(299.95, 0.03, 0.02)).phase, StopPhase::kStop);
  // Standing with the 95 % interval (1.96 x 2 cm) inside +-10 cm: held, in tolerance.
  const StopAdvisory held = advisor_.advise(at(300.02, 0.0, 0.02));
  EXPECT_EQ(held.phase, StopPhase::kHeld);
  EXPECT_TRUE(held.in_tolerance);
  EXPECT_GT(held.confidence, 0.95);
}

TEST_F(StopAdvisorTest, NeverClaimsToleranceWhenTheIntervalReachesOutsideIt) {
  advisor_.advise(at(299.99, 0.1, 0.02));  // the stop is commanded
  // 3 cm off with a 5 cm sigma: likely in place, but the interval reaches 12.8 cm.
  const StopAdvisory standing = advisor_.advise(at(300.03, 0.0, 0.05));
  EXPECT_EQ(standing.phase, StopPhase::kStop);
  EXPECT_FALSE(standing.in_tolerance);
  EXPECT_GT(standing.confidence, 0.5);
  EXPECT_LT(standing.confidence, 0.95);
}

TEST_F(StopAdvisorTest, StoppedSurelyShortItCreepsOn) {
  advisor_.advise(at(299.99, 0.1, 0.02));  // the stop is commanded
  // A fix at rest shows the crane 30 cm short, the interval well outside the tolerance.
  const StopAdvisory advisory = advisor_.advise(at(299.7, 0.0, 0.02));
  EXPECT_EQ(advisory.phase, StopPhase::kCreep);
  EXPECT_EQ(advisory.advised_speed_mps, config_.creep_speed_mps);
}

TEST_F(StopAdvisorTest, BeyondTheToleranceItReportsAnOvershoot) {
  const StopAdvisory advisory = advisor_.advise(at(300.2, 0.05, 0.02));
  EXPECT_EQ(advisory.phase, StopPhase::kOvershoot);
  EXPECT_EQ(advisory.advised_speed_mps, 0.0);
  EXPECT_FALSE(advisory.in_tolerance);
}

TEST_F(StopAdvisorTest, WithIntegrityLostItCreepsToTheNextTag) {
  FusedState lost = at(250.0, 1.0, 0.02);
  lost.status = NavigationStatus::kIntegrityLost;
  const StopAdvisory advisory = advisor_.advise(lost);
  EXPECT_EQ(advisory.phase, StopPhase::kUncertain);
  EXPECT_EQ(advisory.advised_speed_mps, config_.creep_speed_mps);
  ASSERT_TRUE(advisory.next_tag_chainage_m);
  EXPECT_EQ(*advisory.next_tag_chainage_m, 500.0);
}

TEST_F(StopAdvisorTest, TooLooseNearTheTargetItGoesOnToATagBeforeIt) {
  advisor_.setTarget({"bay 7", 520.0, 0.1});
  // Approaching with a 10 cm sigma and a tag 5 m ahead: on at search speed, to its fix.
  const StopAdvisory loose = advisor_.advise(at(495.0, 2.0, 0.1));
  EXPECT_EQ(loose.phase, StopPhase::kUncertain);
  EXPECT_EQ(loose.advised_speed_mps, config_.search_speed_mps);
  EXPECT_EQ(*loose.next_tag_chainage_m, 500.0);
  // Past the last tag before the target there is nothing to gain: it brakes as it may.
  EXPECT_EQ(advisor_.advise(at(518.0, 0.5, 0.1)).phase, StopPhase::kBrake);
}

TEST_F(StopAdvisorTest, SpeedToStopWithinInvertsTheStoppingDistance) {
  for (const double v : {0.02, 0.1, 0.5, 2.0}) {
    const double d = advisor_.stoppingDistance_m(v, 0.3);
    EXPECT_NEAR(advisor_.speedToStopWithin(d, 0.3), v, 1e-9) << v;
  }
}

TEST_F(StopAdvisorTest, StoppingDistanceMatchesTheDriverModelItPlansFor) {
  // GIVEN the driver model creeping at the advisor's creep speed, then told to stop
  DriverModelConfig driver_config;
  for (const double creep : {0.05, 0.1, 0.2}) {
    DriverModel driver(driver_config, 0.0);
    driver.command(0.0, creep);
    driver.advanceTo(60.0);
    ASSERT_NEAR(driver.chainage(60.0).first, creep, 1e-6);
    const double from = driver.chainage(60.0).value;
    driver.command(60.0, 0.0);
    driver.advanceTo(90.0);
    const double actual = driver.chainage(90.0).value - from;
    // THEN it comes to rest where the advisor expects, to 5 % (the model's first-order response
    // is stronger than the stop braking at the start and is left out of the plan)
    EXPECT_NEAR(advisor_.stoppingDistance_m(creep, config_.stop_braking_mps2), actual,
                0.05 * actual)
        << creep;
  }
}

}  // namespace
}  // namespace monorail::core
