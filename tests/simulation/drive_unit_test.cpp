// The simulated drive unit: what its encoder counts on a worn wheel, how it creeps on a grade,
// its brakes, and its faults, against closed forms.
#include "monorail/simulation/drive_unit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/strapdown.hpp"

namespace monorail::simulation {
namespace {

/// Standing until `start_s`, then at `speed_mps`.
class SteadyMotion final : public navigation::TrackMotion {
 public:
  SteadyMotion(double start_s, double speed_mps) : start_s_(start_s), speed_mps_(speed_mps) {}
  navigation::Jet chainage(double t_s) const override {
    if (t_s <= start_s_) return {10.0, 0.0, 0.0};
    return {10.0 + speed_mps_ * (t_s - start_s_), speed_mps_, 0.0};
  }

 private:
  double start_s_;
  double speed_mps_;
};

TrackGeometry straightTrack(double grade) {
  TrackGeometryConfig config;
  config.segments = {{2000.0, 0.0, 0.0, grade, grade}};
  return TrackGeometry(config);
}

DriveUnitConfig quietDrive() {
  DriveUnitConfig config;
  config.creep_per_mps2 = 0.0;
  config.latency_s = 0.0;
  return config;
}

std::vector<navigation::DriveReading> run(DriveUnitModel& drive,
                                          const navigation::TrackMotion& motion,
                                          const TrackGeometry& track, double until_s,
                                          double commanded_mps) {
  std::vector<navigation::DriveReading> readings;
  for (std::int64_t t_ns = drive.period_ns(); t_ns <= static_cast<std::int64_t>(until_s * 1e9);
       t_ns += drive.period_ns()) {
    if (auto reading = drive.read(t_ns, motion, track, commanded_mps)) readings.push_back(*reading);
  }
  return readings;
}

std::int64_t countsBetween(const navigation::DriveReading& a, const navigation::DriveReading& b) {
  return static_cast<std::int32_t>(*b.encoder_count - *a.encoder_count);
}

TEST(DriveUnit, AWornWheelCountsLongByItsDrawnScaleAcrossTheWrap) {
  // GIVEN a wheel worn by a share drawn from [0.1, 1] % at 2 m/s for 100 s
  DriveUnitModel drive(quietDrive(), 7);
  const std::vector<navigation::DriveReading> readings =
      run(drive, SteadyMotion(0.0, 2.0), straightTrack(0.0), 100.0, 2.0);
  EXPECT_GE(drive.scaleError(), 1e-3);
  EXPECT_LE(drive.scaleError(), 1e-2);
  // THEN the counts over 200 m are (1 + scale) 200 m in 1 mm steps, whatever the wrap
  const double counted_m =
      static_cast<double>(countsBetween(readings.front(), readings.back())) * 1e-3;
  EXPECT_NEAR(counted_m, (1.0 + drive.scaleError()) * 2.0 * (100.0 - 0.02), 2e-3);
}

TEST(DriveUnit, AWheelThatPullsUpAGradeCreepsAheadOfTheRail) {
  DriveUnitConfig config = quietDrive();
  config.scale_error_min = config.scale_error_max = 0.0;
  config.creep_per_mps2 = 2e-3;
  DriveUnitModel drive(config, 3);
  const double grade = 0.1;
  const auto readings = run(drive, SteadyMotion(0.0, 1.0), straightTrack(grade), 100.0, 1.0);
  const double counted_m =
      static_cast<double>(countsBetween(readings.front(), readings.back())) * 1e-3;
  const double sine = grade / std::hypot(1.0, grade);
  const double travelled_m = 100.0 - 0.02;
  EXPECT_NEAR(counted_m / travelled_m - 1.0, 2e-3 * navigation::kStandardGravity_mps2 * sine, 2e-5);
}

TEST(DriveUnit, TheBrakesHoldOnceTheCraneHasStoodWithNoSpeedAsked) {
  DriveUnitConfig config = quietDrive();
  DriveUnitModel drive(config, 1);
  const SteadyMotion motion(10.0, 1.0);
  const TrackGeometry track = straightTrack(0.0);
  const auto standing = run(drive, motion, track, 2.0, 0.0);
  // Released until the crane has stood brake_delay_s (0.5 s) from the first reading.
  EXPECT_EQ(standing[20].brake, navigation::BrakeState::kReleased);  // at 0.42 s
  EXPECT_EQ(standing[30].brake, navigation::BrakeState::kApplied);   // at 0.62 s
  EXPECT_EQ(standing[30].mode, navigation::DriveMode::kStopped);
  const auto asked = drive.read(2'020'000'000, motion, track, 1.0);
  ASSERT_TRUE(asked);
  EXPECT_EQ(asked->brake, navigation::BrakeState::kReleased);
}

TEST(DriveUnit, ItsFaultsStickRunAwayOrStopTheStream) {
  const SteadyMotion motion(0.0, 2.0);
  const TrackGeometry track = straightTrack(0.0);
  for (const DriveFault fault : {DriveFault::kStuck, DriveFault::kRunaway, DriveFault::kDropped}) {
    DriveUnitConfig config = quietDrive();
    config.scale_error_min = config.scale_error_max = 0.0;
    config.fault = fault;
    config.fault_at_s = 5.0;
    DriveUnitModel drive(config, 11);
    const auto readings = run(drive, motion, track, 10.0, 2.0);
    const auto& last = readings.back();
    if (fault == DriveFault::kDropped) {
      EXPECT_EQ(readings.size(), 249U);  // 0.02 to 4.98 s
      continue;
    }
    ASSERT_EQ(readings.size(), 500U);
    const double after_m = static_cast<double>(countsBetween(readings[249], last)) * 1e-3;
    EXPECT_NEAR(after_m, fault == DriveFault::kStuck ? 0.0 : (2.0 + 3.0) * 5.0, 0.01)
        << static_cast<int>(fault);
  }
}

TEST(DriveUnit, TheSameSeedGivesTheSameReadingsAndTheLatencyDelaysTheCount) {
  DriveUnitConfig config;
  config.slip_events_per_m = 0.05;
  DriveUnitModel first(config, 5);
  DriveUnitModel second(config, 5);
  const SteadyMotion motion(0.0, 2.0);
  const TrackGeometry track = straightTrack(0.02);
  const auto a = run(first, motion, track, 60.0, 2.0);
  const auto b = run(second, motion, track, 60.0, 2.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(*a[i].encoder_count, *b[i].encoder_count);

  DriveUnitConfig late = quietDrive();
  late.scale_error_min = late.scale_error_max = 0.0;
  late.latency_s = 0.1;
  DriveUnitModel delayed(late, 5);
  const auto readings = run(delayed, motion, track, 10.0, 2.0);
  // Stamped at 10 s, the count is of 9.9 s: 2 m/s less 0.1 s since the first latch at 0 s.
  EXPECT_NEAR(static_cast<double>(countsBetween(readings.front(), readings.back())) * 1e-3,
              2.0 * (9.9 - 0.0), 2e-3);
}

TEST(DriveUnit, RefusesABadConfigurationNamingTheKey) {
  DriveUnitConfig config;
  config.rate_hz = 0.0;
  ASSERT_FALSE(validate(config));
  EXPECT_NE(validate(config).error().message.find("drive.rate_hz"), std::string::npos);
  EXPECT_FALSE(driveFaultNamed("broken"));
  EXPECT_NE(driveFaultNamed("broken").error().message.find("drive.fault"), std::string::npos);
}

}  // namespace
}  // namespace monorail::simulation
