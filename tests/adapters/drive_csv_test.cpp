// Drive files: what the simulator writes reads back exactly, and every bad line stops the read
// with file, line and what.
#include "monorail/adapters/drive_csv.hpp"

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace monorail::adapters {
namespace {

const std::string kHeader = std::string(kDriveCsvHeader) + "\n";

TEST(DriveCsv, ReadsBackWhatItWritesCountsSpeedsBrakesAndFlags) {
  navigation::DriveReading counted;
  counted.t_ns = 300'020'000'000;
  counted.encoder_count = 4294967295U;
  counted.brake = navigation::BrakeState::kApplied;
  counted.mode = navigation::DriveMode::kStopped;
  navigation::DriveReading speed;
  speed.t_ns = 300'040'000'000;
  speed.wheel_speed_mps = 1.2345678901234567;
  speed.mode = navigation::DriveMode::kManual;
  speed.commanded_speed_mps = 0.1;
  speed.fault_flags = navigation::kDriveFaultTraction;
  std::string rows;
  for (const auto& reading : {counted, speed}) {
    appendDriveRow(rows, reading);
    rows += '\n';
  }
  testing::ScratchDirectory dir;
  auto reader = DriveCsvReader::open(dir.file("drive.csv", kHeader + "# a comment\n" + rows));
  ASSERT_TRUE(reader) << reader.error().message;
  auto first = reader.value().next();
  ASSERT_TRUE(first && first.value());
  EXPECT_EQ(first.value()->t_ns, counted.t_ns);
  EXPECT_EQ(first.value()->encoder_count, counted.encoder_count);
  EXPECT_FALSE(first.value()->wheel_speed_mps);
  EXPECT_EQ(first.value()->brake, navigation::BrakeState::kApplied);
  EXPECT_EQ(first.value()->mode, navigation::DriveMode::kStopped);
  auto second = reader.value().next();
  ASSERT_TRUE(second && second.value());
  EXPECT_FALSE(second.value()->encoder_count);
  EXPECT_EQ(second.value()->wheel_speed_mps, speed.wheel_speed_mps);
  EXPECT_EQ(second.value()->mode, navigation::DriveMode::kManual);
  EXPECT_EQ(second.value()->commanded_speed_mps, 0.1);
  EXPECT_EQ(second.value()->fault_flags, navigation::kDriveFaultTraction);
  auto end = reader.value().next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(end.value());
}

TEST(DriveCsv, RejectsEachBadLineWithFileLineAndWhat) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nan,1,,released,automatic,0,0", ":2: column 1 (t): expected a time"},
      {"1,-1,,released,automatic,0,0", ":2: column 2 (encoder_count): expected a whole number"},
      {"1,4294967296,,released,automatic,0,0", ":2: column 2 (encoder_count)"},
      {"1,1.5,,released,automatic,0,0", ":2: column 2 (encoder_count)"},
      {"1,1e3,,released,automatic,0,0", ":2: column 2 (encoder_count)"},
      {"1,,inf,released,automatic,0,0", ":2: column 3 (wheel_speed_mps)"},
      {"1,5,0.1,released,automatic,0,0",
       ":2: columns 2 and 3: expected an encoder count or a "
       "wheel speed, got both"},
      {"1,5,,on,automatic,0,0", ":2: column 4 (brake): expected released, applied or fault"},
      {"1,5,,applied,auto,0,0", ":2: column 5 (mode): expected stopped, manual or automatic"},
      {"1,5,,applied,stopped,garbage,0", ":2: column 6 (commanded_speed_mps)"},
      {"1,5,,applied,stopped,0,-3", ":2: column 7 (fault_flags)"},
      {"1,5,,applied", ":2: expected 7 comma-separated fields"},
  };
  for (const auto& [line, expected] : cases) {
    testing::ScratchDirectory dir;
    const auto path = dir.file("drive.csv", kHeader + line + "\n");
    auto reader = DriveCsvReader::open(path);
    ASSERT_TRUE(reader);
    auto result = reader.value().next();
    ASSERT_FALSE(result) << line;
    EXPECT_EQ(result.error().message.rfind(path + expected, 0), 0u) << result.error().message;
  }
}

TEST(DriveCsv, RejectsATimeNotAfterTheRowAboveAndAWrongHeader) {
  testing::ScratchDirectory dir;
  auto reader = DriveCsvReader::open(dir.file(
      "drive.csv", kHeader + "2,5,,released,automatic,0,0\n2,6,,released,automatic,0,0\n"));
  ASSERT_TRUE(reader);
  ASSERT_TRUE(reader.value().next());
  const auto again = reader.value().next();
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find(":3: column 1 (t): expected a time after the row above's"),
            std::string::npos)
      << again.error().message;
  const auto wrong = DriveCsvReader::open(dir.file("other.csv", "t,count\n"));
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find(":1: expected the header"), std::string::npos);
}

}  // namespace
}  // namespace monorail::adapters
