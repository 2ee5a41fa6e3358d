// The track navigator on simulated runs of the crane: standing still it stays put; a tag
// surveyed a metre wrong is rejected and leaves the solution alone; started a few metres wrong
// with a confident sigma it loses integrity, then takes two agreeing fixes and recovers; a cab
// swinging as the alignment ends leaves the heading alone.
#include "monorail/navigation/track_navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "monorail/simulation/simulation.hpp"

namespace monorail::navigation {
namespace {

/// A simulated run kept in memory.
struct Recording final : simulation::SimulationSink {
  std::vector<TrackVertex> vertices;
  std::vector<simulation::Tag> tags;
  std::vector<ImuSample> samples;
  std::vector<simulation::TruthRow> truths;
  std::vector<RfidRead> reads;
  void trackVertex(double chainage_m, const Geodetic& position) override {
    vertices.push_back({chainage_m, position});
  }
  void tag(const simulation::Tag& t) override { tags.push_back(t); }
  void imu(const ImuSample& sample) override { samples.push_back(sample); }
  void truth(const simulation::TruthRow& row) override { truths.push_back(row); }
  void rfid(const RfidRead& read) override { reads.push_back(read); }
  void drive(const DriveReading& reading) override { drive_readings.push_back(reading); }
  std::vector<DriveReading> drive_readings;
};

Recording record(const simulation::SimulationScenario& scenario, std::uint64_t seed) {
  Recording recording;
  simulation::simulate(scenario, seed, recording);
  return recording;
}

/// The default crane and FOG at 100 Hz: 150 s standing, then 250 m, tags every 50 m. A
/// shorter alignment leaves the horizontal gyro bias unknown, and 0.01 deg/h of it moves the
/// solution g b t^3 / 6, 0.3 m in 150 s.
constexpr double kAlign_s = 150.0;
simulation::SimulationScenario drivingScenario() {
  simulation::SimulationScenario scenario;
  scenario.track.segments = {{400.0, 0.0, 0.0, 0.0, 0.0}};
  scenario.motion.start_dwell_s = kAlign_s;
  scenario.motion.cruise_distance_m = 250.0;
  scenario.tags.first_tag_m = 50.0;
  scenario.tags.spacing_m = 50.0;
  scenario.reader.tag_miss_probability = 0.0;
  return scenario;
}

TrackMap mapOf(const Recording& recording, double shift_tag_m = 0.0, int shifted_tag = -1) {
  std::vector<SurveyedTag> tags;
  for (std::size_t i = 0; i < recording.tags.size(); ++i) {
    const double shift = static_cast<int>(i) == shifted_tag ? shift_tag_m : 0.0;
    tags.push_back({recording.tags[i].epc, recording.tags[i].surveyed_chainage_m + shift, 0.01});
  }
  auto map = TrackMap::build(recording.vertices, tags);
  EXPECT_TRUE(map) << map.error().message;
  return std::move(map).value();
}

struct NavigationRun {
  std::vector<FusedState> states;
  std::vector<FixRecord> fixes;
  bool lost_integrity = false;
};

/// The recording through the navigator, reads merged in time order as `monorail fuse` does.
NavigationRun navigate(const Recording& recording, const TrackMap& map,
                       const TrackNavigatorConfig& config) {
  TrackNavigator navigator(map, config);
  NavigationRun run;
  std::size_t next_read = 0;
  for (const ImuSample& sample : recording.samples) {
    while (next_read < recording.reads.size() && recording.reads[next_read].t_ns < sample.t_ns) {
      navigator.addRead(recording.reads[next_read++]);
    }
    const auto fused = navigator.addImu(sample);
    EXPECT_TRUE(fused) << fused.error().message;
    if (fused && fused.value()) {
      run.states.push_back(*fused.value());
      if (fused.value()->status == NavigationStatus::kIntegrityLost) run.lost_integrity = true;
    }
    for (FixRecord& fix : navigator.takeFixRecords()) run.fixes.push_back(fix);
  }
  return run;
}

/// The truth at an update's time (rows are at every sample's end, from t = 0).
const simulation::TruthRow& truthAt(const Recording& recording, std::int64_t t_ns) {
  const std::int64_t period = recording.samples[1].t_ns - recording.samples[0].t_ns;
  return recording.truths.at(static_cast<std::size_t>(t_ns / period));
}

TEST(TrackNavigator, StandingStillItStaysPut) {
  // GIVEN the crane standing 200 s, aligned over the first 100 s
  simulation::SimulationScenario scenario = drivingScenario();
  scenario.motion.start_dwell_s = 200.0;
  const Recording recording = record(scenario, 3);
  TrackNavigatorConfig config;
  config.init_chainage_m = scenario.motion.start_chainage_m;
  config.align_s = 100.0;
  const TrackMap map = mapOf(recording);
  const NavigationRun run = navigate(recording, map, config);
  // THEN over the next 100 s the chainage moves by less than 1 mm and the speed stays below
  // 1 mm/s, with zero-velocity updates throughout
  double worst = 0.0;
  for (const FusedState& state : run.states) {
    if (state.t_ns > 199'000'000'000) break;
    worst = std::max(worst, std::abs(state.chainage_m - config.init_chainage_m));
    EXPECT_LT(std::abs(state.speed_mps), 1e-3);
    EXPECT_TRUE(state.standing_still) << state.t_ns;
  }
  RecordProperty("standing_drift_m", std::to_string(worst));
  EXPECT_LT(worst, 1e-3);
}

TEST(TrackNavigator, ATagSurveyedAMetreWrongIsRejectedAndLeavesTheSolutionAlone) {
  // GIVEN a run past five tags, the third surveyed 1 m too far along
  const Recording recording = record(drivingScenario(), 5);
  TrackNavigatorConfig config;
  config.init_chainage_m = 10.0;
  config.align_s = kAlign_s;
  const NavigationRun wrong = navigate(recording, mapOf(recording, 1.0, 2), config);
  // ... and the same run with that tag left out of the survey (its reads are unknown)
  Recording without = recording;
  const std::string bad_epc = recording.tags[2].epc;
  without.tags.erase(without.tags.begin() + 2);
  const NavigationRun reference = navigate(recording, mapOf(without), config);
  // THEN its fix is rejected and reported, every other fix taken
  int rejected = 0;
  for (const FixRecord& fix : wrong.fixes) {
    if (fix.fix.epc == bad_epc) {
      EXPECT_FALSE(fix.record.accepted);
      EXPECT_GT(fix.record.normalised_innovation_squared, config.fix_gate);
      ++rejected;
    } else {
      EXPECT_TRUE(fix.record.accepted) << fix.fix.epc;
    }
  }
  EXPECT_EQ(rejected, 1);
  EXPECT_FALSE(wrong.lost_integrity);
  // ... and the solution moves by less than 5 cm against the run without the tag
  ASSERT_EQ(wrong.states.size(), reference.states.size());
  double moved = 0.0;
  for (std::size_t i = 0; i < wrong.states.size(); ++i) {
    moved = std::max(moved, std::abs(wrong.states[i].chainage_m - reference.states[i].chainage_m));
  }
  RecordProperty("moved_m", std::to_string(moved));
  EXPECT_LT(moved, 0.05);
}

TEST(TrackNavigator, StartedWrongItLosesIntegrityThenRecoversOnTwoAgreeingFixes) {
  // GIVEN a start chainage 3 m wrong, claimed good to 2 cm, and tags every 20 m: two fixes
  // agree within their own noise, so the navigation must drift less than that between them
  simulation::SimulationScenario scenario = drivingScenario();
  scenario.tags.first_tag_m = 30.0;
  scenario.tags.spacing_m = 20.0;
  const Recording recording = record(scenario, 7);
  TrackNavigatorConfig config;
  config.init_chainage_m = 13.0;
  config.init_chainage_sigma_m = 0.02;
  config.align_s = kAlign_s;
  const NavigationRun run = navigate(recording, mapOf(recording), config);
  ASSERT_GE(run.fixes.size(), 3u);
  // THEN the first fix is rejected (never taken on its own), integrity is lost, and the second,
  // agreeing with it, is taken
  EXPECT_FALSE(run.fixes[0].record.accepted);
  EXPECT_TRUE(run.lost_integrity);
  EXPECT_TRUE(run.fixes[1].reacquired);
  for (std::size_t i = 2; i < run.fixes.size(); ++i) EXPECT_TRUE(run.fixes[i].record.accepted);
  // ... after which the solution is within 10 cm of the truth and navigating
  const FusedState& last = run.states.back();
  EXPECT_EQ(last.status, NavigationStatus::kNavigating);
  EXPECT_LT(std::abs(last.chainage_m - truthAt(recording, last.t_ns).chainage_m), 0.1);
}

TEST(TrackNavigator, ACabSwingingAsTheAlignmentEndsLeavesTheHeadingAlone) {
  // GIVEN the cab swinging 0.6 degrees in roll with a 3 s period, 1.5 m below the rail, the
  // alignment ending as it passes through the middle: the IMU moves across at its fastest,
  // 3.3 cm/s, where the alignment puts it standing
  simulation::SimulationScenario scenario = drivingScenario();
  scenario.sway = {0.6 * std::numbers::pi / 180.0, 3.0};
  const Recording recording = record(scenario, 11);
  TrackNavigatorConfig config;
  config.init_chainage_m = scenario.motion.start_chainage_m;
  config.align_s = kAlign_s;
  const TrackMap map = mapOf(recording);
  const NavigationRun run = navigate(recording, map, config);
  // THEN over the 250 m the heading moves less than 1 mrad from where the alignment left it
  // (measured 0.27 mrad; with the swing's velocity taken for known to be zero, 6.3 mrad)
  const auto heading_error_rad = [&](const FusedState& fused) {
    EarthNavState navigation;
    navigation.q_nb = fused.q_nb;
    navigation.v_n = fused.v_n;
    navigation.position = fused.position;
    return errorBetween(navigation,
                        truthAt(recording, fused.t_ns).state)(error_state::kAttitude + 2);
  };
  ASSERT_FALSE(run.states.empty());
  // The case is the one meant: the IMU at the start moves across the rail at the swing's 3.3 cm/s.
  const FusedState& first = run.states.front();
  const Eigen::Vector3d left = map.railFrame(first.chainage_m).col(1);
  EXPECT_GT(std::abs(truthAt(recording, first.t_ns).state.v_n.dot(left)), 0.03);
  const double aligned_rad = heading_error_rad(first);
  ASSERT_TRUE(std::isfinite(aligned_rad));
  double moved_rad = 0.0;
  for (const FusedState& fused : run.states) {
    const double error_rad = heading_error_rad(fused);
    ASSERT_TRUE(std::isfinite(error_rad)) << fused.t_ns;
    moved_rad = std::max(moved_rad, std::abs(error_rad - aligned_rad));
  }
  RecordProperty("heading_moved_rad", std::to_string(moved_rad));
  EXPECT_LT(moved_rad, 1e-3);
}

}  // namespace
}  // namespace monorail::navigation
