// The drive's odometer: wheel speeds from counts and reported speeds against closed forms, the
// encoder's wrap, and its health as the fusion judges it (slip, stuck, runaway, lost, back).
#include "monorail/navigation/odometer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace monorail::navigation {
namespace {

constexpr std::int64_t kPeriod_ns = 20'000'000;  // 50 Hz

DriveReading counted(std::int64_t k, std::uint32_t count) {
  DriveReading reading;
  reading.t_ns = k * kPeriod_ns;
  reading.encoder_count = count;
  return reading;
}

OdometerConfig config() {
  OdometerConfig c;
  c.latency_s = 0.005;
  return c;
}

/// Feeds readings 0..last of a wheel at `speed_mps` from `first_count`; the windows closed.
std::vector<WheelSpeed> drive(Odometer& odometer, std::int64_t from, std::int64_t last,
                              double speed_mps, std::uint32_t first_count = 0) {
  std::vector<WheelSpeed> speeds;
  for (std::int64_t k = from; k <= last; ++k) {
    const double metres = speed_mps * static_cast<double>(k) * 0.02;
    const auto count = static_cast<std::uint32_t>(
        first_count + static_cast<std::uint32_t>(std::llround(metres / 1e-3)));
    EXPECT_TRUE(odometer.add(counted(k, count)));
    if (auto speed = odometer.takeSpeed()) speeds.push_back(*speed);
  }
  return speeds;
}

TEST(Odometer, TakesTheMeanSpeedOverEachWindowAcrossTheEncodersWrap) {
  // GIVEN a wheel at 2 m/s whose 32-bit count wraps within the first second
  Odometer odometer(config());
  const std::vector<WheelSpeed> speeds = drive(odometer, 0, 50, 2.0, 0xFFFFFF00U);
  // THEN every 0.2 s window gives 2 m/s, stamped at its middle less the latency
  ASSERT_EQ(speeds.size(), 5U);
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    EXPECT_NEAR(speeds[i].speed_mps, 2.0, 1e-9);
    EXPECT_EQ(speeds[i].middle_ns,
              static_cast<std::int64_t>(i) * 200'000'000 + 100'000'000 - 5'000'000);
    EXPECT_EQ(speeds[i].start_ns, static_cast<std::int64_t>(i) * 200'000'000);
  }
  // AND the variance is the two ends' resolution (1 mm over 0.2 s) and the timing
  EXPECT_NEAR(speeds[0].variance_m2ps2, 2.0 * 0.005 * 0.005 / 12.0 + 2e-3 * 2e-3, 1e-12);
  EXPECT_EQ(odometer.status(), OdometerStatus::kInUse);
}

TEST(Odometer, TakesAReportedWheelSpeedAsItsMeanOverTheWindow) {
  Odometer odometer(config());
  std::optional<WheelSpeed> speed;
  for (std::int64_t k = 0; k <= 10; ++k) {
    DriveReading reading;
    reading.t_ns = k * kPeriod_ns;
    reading.wheel_speed_mps = 0.5 + 0.1 * static_cast<double>(k) * 0.02;  // 0.1 m/s^2
    ASSERT_TRUE(odometer.add(reading));
    if (auto taken = odometer.takeSpeed()) speed = taken;
  }
  ASSERT_TRUE(speed);
  EXPECT_NEAR(speed->speed_mps, 0.5 + 0.1 * 0.1, 1e-12);  // the speed at the window's middle
  EXPECT_NEAR(speed->variance_m2ps2, 2e-3 * 2e-3 / 10.0, 1e-15);
}

TEST(Odometer, RefusesAReadingNotAfterTheLastWithItsTime) {
  Odometer odometer(config());
  ASSERT_TRUE(odometer.add(counted(5, 100)));
  const auto again = odometer.add(counted(5, 100));
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("drive reading at 100000000 ns: not after the last one"),
            std::string::npos)
      << again.error().message;
  DriveReading not_finite = counted(6, 100);
  not_finite.commanded_speed_mps = std::nan("");
  EXPECT_FALSE(odometer.add(not_finite));
}

TEST(Odometer, ASlipIsNotAFaultButDisagreeingLongerIsOneByItsSide) {
  Odometer odometer(config());
  const std::vector<WheelSpeed> speeds = drive(odometer, 0, 200, 2.0);
  // One window disagreeing (a slip): not taken, not excluded; the next agrees again.
  odometer.judge(speeds[0], false, 1.9);
  EXPECT_EQ(odometer.status(), OdometerStatus::kDisagrees);
  odometer.judge(speeds[1], true, 2.0);
  EXPECT_EQ(odometer.status(), OdometerStatus::kInUse);
  // Counting slower than the IMU for fault_after_s (0.4 s, two windows): stuck.
  odometer.judge(speeds[2], false, 2.5);
  EXPECT_EQ(odometer.status(), OdometerStatus::kDisagrees);
  odometer.judge(speeds[3], false, 2.5);
  EXPECT_EQ(odometer.status(), OdometerStatus::kStuck);
  EXPECT_TRUE(excluded(odometer.status()));
  odometer.judge(speeds[4], false, 2.5);
  // Agreeing again for rejoin_after_s (2 s, ten windows): taken again.
  for (int i = 5; i < 14; ++i) odometer.judge(speeds[static_cast<std::size_t>(i)], true, 2.0);
  EXPECT_EQ(odometer.status(), OdometerStatus::kStuck);
  odometer.judge(speeds[14], true, 2.0);
  EXPECT_EQ(odometer.status(), OdometerStatus::kInUse);
  // Counting faster than the IMU: runaway.
  for (int i = 16; i <= 18; ++i) odometer.judge(speeds[static_cast<std::size_t>(i)], false, 1.0);
  EXPECT_EQ(odometer.status(), OdometerStatus::kRunaway);
}

TEST(Odometer, AStreamThatStopsIsLostAndTheFirstWindowAfterItStartsAfresh) {
  Odometer odometer(config());
  drive(odometer, 0, 10, 1.0);
  odometer.checkStream(10 * kPeriod_ns + 500'000'000);
  EXPECT_EQ(odometer.status(), OdometerStatus::kInUse);
  odometer.checkStream(10 * kPeriod_ns + 500'000'001);
  EXPECT_EQ(odometer.status(), OdometerStatus::kLost);
  // Back 2 s later: no window spans the gap.
  const std::vector<WheelSpeed> speeds = drive(odometer, 110, 130, 1.0);
  ASSERT_EQ(speeds.size(), 2U);
  EXPECT_NEAR(speeds[0].speed_mps, 1.0, 1e-9);
  EXPECT_EQ(speeds[0].end_ns, 120 * kPeriod_ns);
}

TEST(Odometer, AFaultTheDriveReportsExcludesItsCounts) {
  Odometer odometer(config());
  drive(odometer, 0, 10, 1.0);
  DriveReading faulty = counted(11, 0);
  faulty.fault_flags = kDriveFaultEncoder;
  ASSERT_TRUE(odometer.add(faulty));
  EXPECT_EQ(odometer.status(), OdometerStatus::kFaultReported);
  EXPECT_FALSE(odometer.takeSpeed());
}

TEST(Odometer, TheBrakesHoldWhenAppliedRecentlyReportedAndTheWheelStill) {
  Odometer odometer(config());
  drive(odometer, 0, 10, 1.0);  // the wheel last turned at reading 10
  DriveReading braked = counted(40, 10 * 20);
  braked.brake = BrakeState::kApplied;
  ASSERT_TRUE(odometer.add(braked));
  const std::int64_t now = 40 * kPeriod_ns;
  EXPECT_TRUE(odometer.brakeApplied());
  // The wheel turned 0.6 s ago: still over 0.5 s, not over 1 s.
  EXPECT_TRUE(odometer.brakeHolds(now, 0.5));
  EXPECT_FALSE(odometer.brakeHolds(now, 1.0));
  // A reading older than lost_after_s says nothing of now.
  EXPECT_FALSE(odometer.brakeHolds(now + 600'000'000, 0.5));
  DriveReading brake_fault = counted(41, 10 * 20);
  brake_fault.brake = BrakeState::kApplied;
  brake_fault.fault_flags = kDriveFaultBrake;
  ASSERT_TRUE(odometer.add(brake_fault));
  EXPECT_FALSE(odometer.brakeHolds(41 * kPeriod_ns, 0.5));
}

TEST(Odometer, DisabledItTakesNothing) {
  OdometerConfig c = config();
  c.enabled = false;
  Odometer odometer(c);
  drive(odometer, 0, 20, 1.0);
  DriveReading braked = counted(21, 400);
  braked.brake = BrakeState::kApplied;
  ASSERT_TRUE(odometer.add(braked));
  EXPECT_EQ(odometer.status(), OdometerStatus::kAbsent);
  EXPECT_FALSE(odometer.brakeHolds(21 * kPeriod_ns, 0.0));
}

TEST(Odometer, RefusesABadConfigurationNamingTheKey) {
  OdometerConfig c = config();
  c.window_s = 0.0;
  ASSERT_FALSE(validate(c));
  EXPECT_NE(validate(c).error().message.find("window_s"), std::string::npos);
  c = config();
  c.lost_after_s = 0.1;
  EXPECT_NE(validate(c).error().message.find("lost_after_s"), std::string::npos);
}

}  // namespace
}  // namespace monorail::navigation
