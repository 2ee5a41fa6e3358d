// The stop advisor's state machine over its edge cases, and its stopping distance against the
// driver model it plans for.
#include "monorail/navigation/stop_advisor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "monorail/navigation/driver_model.hpp"
#include "straight_track.hpp"

namespace monorail::navigation {
namespace {

/// A straight 1 km rail with tags at 100 m and 500 m.
TrackMap straightMap() {
  return straightTrack(1000.0, {{"E2800000000000000000000A", 100.0, 0.01},
                                {"E2800000000000000000000B", 500.0, 0.01}});
}

/// A solution as the fusion gives it: standing when it does not move, with the protection
/// level of the default integrity settings (4.42 x 1.25 sigma + 1 cm).
FusedState at(double chainage_m, double speed_mps, double sigma_m) {
  FusedState state;
  state.status = NavigationStatus::kNavigating;
  state.chainage_m = chainage_m;
  state.speed_mps = speed_mps;
  state.sigma_chainage_m = sigma_m;
  state.protection_level_m = ProtectionLevel(IntegrityConfig{}).of(sigma_m);
  state.standing_still = speed_mps == 0.0;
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

TEST_F(StopAdvisorTest, FarFromTheTargetItCruisesThenApproachesThenBrakesToCreep) {
  const StopAdvisory far = advisor_.advise(at(150.0, 2.0, 0.02));
  EXPECT_EQ(far.phase, StopPhase::kCruise);
  EXPECT_EQ(far.advised_speed_mps, config_.cruise_speed_mps);
  EXPECT_EQ(far.target_id, "bay 3");
  EXPECT_DOUBLE_EQ(far.distance_to_go_m, 150.0);
  // From 2 m/s the crane needs 0.8 s to react, then brakes at the drive's 0.5 m/s^2 towards
  // creep speed: about 8.6 m to be down to it, which must be 1 m before the target.
  EXPECT_EQ(advisor_.advise(at(280.0, 2.0, 0.02)).phase, StopPhase::kApproach);
  EXPECT_EQ(advisor_.advise(at(291.2, 2.0, 0.02)).phase, StopPhase::kApproach);
  const StopAdvisory brake = advisor_.advise(at(291.6, 2.0, 0.02));
  EXPECT_EQ(brake.phase, StopPhase::kBrake);
  EXPECT_EQ(brake.advised_speed_mps, config_.creep_speed_mps);
  // Once braking, it keeps to creep speed.
  EXPECT_EQ(advisor_.advise(at(295.0, 1.0, 0.02)).advised_speed_mps, config_.creep_speed_mps);
}

TEST_F(StopAdvisorTest, CreepsOverTheLastMetreThenCommandsTheStopAndHoldsIt) {
  const StopAdvisory creep = advisor_.advise(at(299.5, 0.1, 0.02));
  EXPECT_EQ(creep.phase, StopPhase::kCreep);
  EXPECT_EQ(creep.advised_speed_mps, config_.creep_speed_mps);
  // Where the creeping crane, told to stop, comes to rest on the target, the stop is
  // commanded, and stays so.
  const double stopping = advisor_.stoppingDistance_m(0.1);
  EXPECT_EQ(advisor_.advise(at(300.0 - 1.01 * stopping, 0.1, 0.02)).phase, StopPhase::kCreep);
  const StopAdvisory stop = advisor_.advise(at(300.0 - 0.99 * stopping, 0.1, 0.02));
  EXPECT_EQ(stop.phase, StopPhase::kStop);
  EXPECT_EQ(stop.advised_speed_mps, 0.0);
  EXPECT_EQ(advisor_.advise(at(299.95, 0.03, 0.02)).phase, StopPhase::kStop);
  // Standing 2 cm off, the protection level (6.5 cm with a 1 cm sigma) inside +-10 cm: held,
  // in tolerance.
  const StopAdvisory held = advisor_.advise(at(300.02, 0.0, 0.01));
  EXPECT_EQ(held.phase, StopPhase::kHeld);
  EXPECT_TRUE(held.in_tolerance);
  EXPECT_DOUBLE_EQ(held.protection_level_m, at(300.02, 0.0, 0.01).protection_level_m);
  EXPECT_GT(held.confidence, 0.95);
}

TEST_F(StopAdvisorTest, NeverClaimsToleranceWhileTheFusionDoesNotFindTheCraneStanding) {
  advisor_.advise(at(299.99, 0.1, 0.01));  // the stop is commanded
  // On the target with a tight bound, at rest by its speed, but without the fusion's zero
  // velocity: it may still creep, so nothing is claimed.
  FusedState unproven = at(300.0, 0.0, 0.01);
  unproven.standing_still = false;
  const StopAdvisory advisory = advisor_.advise(unproven);
  EXPECT_EQ(advisory.phase, StopPhase::kStop);
  EXPECT_FALSE(advisory.in_tolerance);
}

TEST_F(StopAdvisorTest, NeverClaimsToleranceWhenTheProtectionLevelReachesOutsideIt) {
  advisor_.advise(at(299.99, 0.1, 0.02));  // the stop is commanded
  // 3 cm off with a 5 cm sigma: likely in place, but the protection level reaches 31 cm.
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

TEST_F(StopAdvisorTest, CreepingForLongerThanPlannedWithoutArrivingItStandsForGood) {
  // GIVEN a crane creeping 0.5 m short of the target whose solution no longer moves on
  FusedState creeping = at(299.5, 0.1, 0.02);
  for (int k = 0; k <= 100 * 60; ++k) {
    creeping.t_ns = static_cast<std::int64_t>(k) * 10'000'000;
    ASSERT_EQ(advisor_.advise(creeping).phase, StopPhase::kCreep) << k;
  }
  // WHEN it has crept for more than max_creep_s (60 s)
  creeping.t_ns += 1'000'000'000;
  const StopAdvisory stop = advisor_.advise(creeping);
  // THEN it is told to stand, and standing surely short it is not sent on again
  EXPECT_EQ(stop.phase, StopPhase::kStop);
  EXPECT_EQ(stop.advised_speed_mps, 0.0);
  FusedState standing = at(299.5, 0.0, 0.02);
  standing.t_ns = creeping.t_ns + 10'000'000;
  EXPECT_EQ(advisor_.advise(standing).phase, StopPhase::kStop);
  EXPECT_EQ(advisor_.advise(standing).advised_speed_mps, 0.0);
  // AND a new target starts afresh
  advisor_.setTarget({"bay 4", 310.0, 0.1});
  EXPECT_EQ(advisor_.advise(standing).advised_speed_mps, config_.cruise_speed_mps);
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

TEST_F(StopAdvisorTest, WithIntegrityLostItCreepsNoFurtherThanTheTarget) {
  // GIVEN the solution untrusted near the target, the next tag 200 m beyond it
  FusedState lost = at(299.0, 0.1, 0.05);
  lost.status = NavigationStatus::kIntegrityLost;
  // WHEN the solution creeps on past the target (fed on whatever the advice says)
  std::vector<StopAdvisory> advice;
  for (int k = 0; k <= 1500; ++k) {  // 15 s at creep speed: 1.5 m, past the target
    lost.t_ns = k * 10'000'000LL;
    lost.chainage_m = 299.0 + 0.1 * 0.01 * k;
    advice.push_back(advisor_.advise(lost));
  }
  // THEN it creeps while short of that, then stands, uncertain, claiming nothing
  EXPECT_EQ(advice.front().advised_speed_mps, config_.creep_speed_mps);
  const auto first_stand = std::find_if(advice.begin(), advice.end(), [](const StopAdvisory& a) {
    return a.advised_speed_mps == 0.0;
  });
  ASSERT_NE(first_stand, advice.end());
  EXPECT_LT(first_stand->distance_to_go_m, 0.2);
  EXPECT_GT(first_stand->distance_to_go_m, 0.0);
  for (auto it = first_stand; it != advice.end(); ++it) {
    EXPECT_EQ(it->phase, StopPhase::kUncertain);
    EXPECT_EQ(it->advised_speed_mps, 0.0);
    EXPECT_FALSE(it->in_tolerance);
  }
  // AND standing it stays standing, however long integrity stays lost
  lost.speed_mps = 0.0;
  lost.t_ns = 60'000'000'000LL;
  EXPECT_EQ(advisor_.advise(lost).advised_speed_mps, 0.0);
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

TEST_F(StopAdvisorTest, StoppingDistanceIsWhereTheDriverModelComesToRest) {
  // GIVEN the driver model creeping steadily, then told to stop
  for (const double creep : {0.05, 0.1, 0.2}) {
    DriverModel driver(config_.crane, 0.0);
    driver.command(0.0, creep);
    driver.advanceTo(60.0);
    ASSERT_NEAR(driver.chainage(60.0).first, creep, 1e-6);
    const double from = driver.chainage(60.0).value;
    driver.command(60.0, 0.0);
    driver.advanceTo(120.0);
    const double actual = driver.chainage(120.0).value - from;
    // THEN the advisor, predicting with crane control's law in steps of 10 ms, expects it
    // there to 0.5 mm
    EXPECT_NEAR(advisor_.stoppingDistance_m(creep), actual, 5e-4) << creep;
  }
}

/// Follows the advisor's speed with the driver model, the solution perfect, 100 times a
/// second, until the crane has stood for 5 s; returns where it stands, and each phase entered.
struct ClosedLoopStop {
  double final_m = 0.0;
  std::vector<StopPhase> phases;
  double speed_at_stop_mps = -1.0;
};
ClosedLoopStop stopWithAPerfectSolution(StopAdvisor& advisor, const DriverModelConfig& crane,
                                        double start_m) {
  ClosedLoopStop result;
  DriverModel driver(crane, start_m);
  double standing_since_s = -1.0;
  for (int k = 0; k < 100 * 900; ++k) {
    const double t_s = 0.01 * k;
    driver.advanceTo(t_s);
    const Jet s = driver.chainage(t_s);
    FusedState state = at(s.value, s.first, 0.005);
    state.t_ns = static_cast<std::int64_t>(k) * 10'000'000;
    const StopAdvisory advisory = advisor.advise(state);
    driver.command(t_s, advisory.advised_speed_mps);
    if (result.phases.empty() || result.phases.back() != advisory.phase) {
      if (advisory.phase == StopPhase::kStop && result.speed_at_stop_mps < 0.0) {
        result.speed_at_stop_mps = s.first;
      }
      result.phases.push_back(advisory.phase);
    }
    standing_since_s = s.first > 0.0 ? -1.0 : (standing_since_s < 0.0 ? t_s : standing_since_s);
    if (t_s > 10.0 && standing_since_s >= 0.0 && t_s - standing_since_s > 5.0) break;
  }
  result.final_m = driver.chainage(driver.drivenUntil_s()).value;
  return result;
}

TEST_F(StopAdvisorTest, FollowedByCraneControlItParksOnTheTargetFromCreepSpeed) {
  // GIVEN targets 30 m and 127.31 m ahead of a standing crane
  for (const double target : {40.0, 137.31}) {
    StopAdvisor advisor(map_, config_);
    advisor.setTarget({"bay", target, 0.1});
    // WHEN crane control follows its advice with a perfect solution
    const ClosedLoopStop stop = stopWithAPerfectSolution(advisor, config_.crane, 10.0);
    // THEN it goes through cruise, approach, brake, creep and stop to held, stops from creep
    // speed, and parks within 2 mm of the target
    const std::vector<StopPhase> expected = {StopPhase::kCruise, StopPhase::kApproach,
                                             StopPhase::kBrake,  StopPhase::kCreep,
                                             StopPhase::kStop,   StopPhase::kHeld};
    EXPECT_EQ(stop.phases, expected) << target;
    EXPECT_NEAR(stop.speed_at_stop_mps, config_.creep_speed_mps, 0.01) << target;
    EXPECT_NEAR(stop.final_m, target, 0.002) << target;
  }
}

TEST_F(StopAdvisorTest, ACraneThatRespondsSlowerThanCommissionedStillStopsNearTheTarget) {
  // GIVEN crane control that reacts 0.2 s later and brakes 20 % weaker than the advisor
  // was told
  DriverModelConfig actual = config_.crane;
  actual.reaction_delay_s += 0.2;
  actual.max_deceleration_mps2 *= 0.8;
  advisor_.setTarget({"bay", 60.0, 0.1});
  const ClosedLoopStop stop = stopWithAPerfectSolution(advisor_, actual, 10.0);
  // THEN the stop from creep speed keeps the error to the creep speed times the extra delay
  EXPECT_NEAR(stop.final_m, 60.0, 0.03);
}

}  // namespace
}  // namespace monorail::navigation
