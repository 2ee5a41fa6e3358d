// `monorail sins` as a user runs it: every bad input gives exit code 2 and one message naming
// the file, the line and what was expected; good input gives a reproducible NAV file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../adapters/test_files.hpp"
#include "monorail/adapters/imu_csv.hpp"
#include "monorail/adapters/nav_csv.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

const std::string kHeader = std::string(adapters::kImuCsvHeader) + "\n";
/// Eight good still samples at 100 Hz: two 4-sample updates.
std::string goodSamples() {
  std::string rows;
  for (int k = 1; k <= 8; ++k) {
    rows += "0.0" + std::to_string(k) + ",0,0,0,0,0,0\n";
  }
  return rows;
}

const char* kInertialOptions = "--subsamples 4 --frame inertial --init-quat 1,0,0,0";

struct BadImuFile {
  const char* name;
  std::string contents;
  std::string expected;  ///< after "<path>:"
};

void PrintTo(const BadImuFile& file, std::ostream* out) {
  *out << file.name;
}

class SinsBadImuFile : public ::testing::TestWithParam<BadImuFile> {};

TEST_P(SinsBadImuFile, ExitsWithTwoAndNamesFileAndLine) {
  testing::ScratchDirectory dir;
  const auto imu = dir.file("imu.csv", GetParam().contents);
  const auto nav = dir.path("nav.csv");
  const ToolRun run = runTool("sins --imu " + imu + " " + kInertialOptions + " --out " + nav);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output, "monorail sins: " + imu + ":" + GetParam().expected + "\n");
  EXPECT_FALSE(std::ifstream(nav).good()) << "no half-written output may stay";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SinsBadImuFile,
    ::testing::Values(
        BadImuFile{"NonNumeric", kHeader + "0.01,0,0,0,0,0,0\n0.02,0,zero,0,0,0,0\n",
                   "3: column 3 (dtheta_y): expected a finite number, got 'zero'"},
        BadImuFile{"WrongColumnCount", kHeader + "0.01,0,0,0,0,0,0\n0.02,0,0,0\n",
                   "3: expected 7 comma-separated fields, got 4"},
        BadImuFile{"NaN", kHeader + "0.01,0,0,0,NaN,0,0\n",
                   "2: column 5 (dv_x): expected a finite number, got 'NaN'"},
        BadImuFile{"Infinity", kHeader + "0.01,0,0,0,0,0,-inf\n",
                   "2: column 7 (dv_z): expected a finite number, got '-inf'"},
        BadImuFile{"TimeBackwards",
                   kHeader + "0.01,0,0,0,0,0,0\n0.02,0,0,0,0,0,0\n0.015,0,0,0,0,0,0\n",
                   "4: time not increasing: expected a time after 20000000 ns, got 15000000 ns"},
        BadImuFile{"TimeRepeated", kHeader + "0.01,0,0,0,0,0,0\n0.01,0,0,0,0,0,0\n",
                   "3: time not increasing: expected a time after 10000000 ns, got 10000000 ns"},
        BadImuFile{"Gap", kHeader + "0.01,0,0,0,0,0,0\n0.02,0,0,0,0,0,0\n0.036,0,0,0,0,0,0\n",
                   "4: gap in the samples: interval of 16000000 ns exceeds 1.500000 sample periods "
                   "of 10000000 ns"},
        BadImuFile{"Truncated", kHeader + goodSamples() + "0.09,0,0,0,0",
                   "10: expected 7 comma-separated fields, got 5"},
        BadImuFile{"WrongHeader", "time,a,b,c,d,e,f\n",
                   "1: expected the header 't,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z', got "
                   "'time,a,b,c,d,e,f'"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SinsCli, OneSampleIsTooFewToKnowThePeriod) {
  testing::ScratchDirectory dir;
  const auto imu = dir.file("imu.csv", kHeader + "0.01,0,0,0,0,0,0\n");
  const ToolRun run =
      runTool("sins --imu " + imu + " " + kInertialOptions + " --out " + dir.path("n"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail sins: " + imu + ": expected at least two samples\n");
}

TEST(SinsCli, AnUnreadableFileExitsWithTwo) {
  testing::ScratchDirectory dir;
  const ToolRun run = runTool("sins --imu " + dir.path("missing.csv") + " " + kInertialOptions +
                              " --out " + dir.path("nav.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail sins: " + dir.path("missing.csv") +
                            ": cannot open for reading: No such file or directory\n");
}

struct BadOption {
  const char* name;
  std::string options;
  std::string expected;  ///< a part of the message
};

void PrintTo(const BadOption& option, std::ostream* out) {
  *out << option.name;
}

class SinsBadOption : public ::testing::TestWithParam<BadOption> {};

TEST_P(SinsBadOption, ExitsWithTwoAndNamesTheOption) {
  testing::ScratchDirectory dir;
  const auto imu = dir.file("imu.csv", kHeader + goodSamples());
  const auto nav = dir.file("nav.csv", "kept");
  const ToolRun run = runTool("sins --imu " + imu + " --out " + nav + " " + GetParam().options);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(GetParam().expected), std::string::npos) << run.output;
  EXPECT_EQ(readFile(nav), "kept") << "a bad option must not touch an existing file";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SinsBadOption,
    ::testing::Values(
        BadOption{"SubsamplesTooMany", "--subsamples 7 --frame inertial --init-quat 1,0,0,0",
                  "--subsamples"},
        BadOption{"SubsamplesNotANumber", "--subsamples four --frame inertial --init-quat 1,0,0,0",
                  "--subsamples"},
        BadOption{"UnknownFrame", "--subsamples 2 --frame ecef --init-quat 1,0,0,0", "--frame"},
        BadOption{"NonUnitQuaternion", "--subsamples 2 --frame inertial --init-quat 1,1,0,0",
                  "--init-quat: expected a unit quaternion"},
        BadOption{"NaNQuaternion", "--subsamples 2 --frame inertial --init-quat nan,0,0,0",
                  "--init-quat"},
        BadOption{"ThreeQuaternionParts", "--subsamples 2 --frame inertial --init-quat 1,0,0",
                  "--init-quat"},
        BadOption{"EarthWithoutPosition", "--subsamples 2 --frame earth --init-quat 1,0,0,0",
                  "--init-lla: required with --frame earth"},
        BadOption{"LatitudeOutOfRange",
                  "--subsamples 2 --frame earth --init-quat 1,0,0,0 --init-lla 91,0,0",
                  "--init-lla: expected latitude"},
        BadOption{"AlignInInertialFrame", "--subsamples 2 --frame inertial --align 10",
                  "--align: only with --frame earth"},
        BadOption{"AlignAndQuaternion",
                  "--subsamples 2 --frame earth --init-lla 40,116,0 --align 10 --init-quat 1,0,0,0",
                  "excludes"},
        BadOption{"NegativeAlign", "--subsamples 2 --frame earth --init-lla 40,116,0 --align -5",
                  "--align: expected"},
        BadOption{"NoAttitude", "--subsamples 2 --frame inertial", "give --init-quat or --align"},
        BadOption{"UnknownOption", "--subsamples 2 --frame inertial --init-quat 1,0,0,0 --speed 3",
                  "--speed"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SinsCli, AlignmentOnAMovingImuIsRefused) {
  testing::ScratchDirectory dir;
  std::string rows = kHeader;
  for (int k = 1; k <= 100; ++k) rows += std::to_string(k * 0.01) + ",0,0,0,0.02,0,0.098\n";
  const auto imu = dir.file("imu.csv", rows);
  const ToolRun run = runTool("sins --imu " + imu +
                              " --subsamples 4 --frame earth --init-lla 40,116,0 "
                              "--align 0.5 --out " +
                              dir.path("nav.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(imu + ": alignment over the first 0.5"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("not still"), std::string::npos) << run.output;
}

TEST(SinsCli, GeneratedScenarioNavigatesReproduciblyAndRoundTrips) {
  // GIVEN a still IMU with the paper's errors, 310 s at 100 Hz
  testing::ScratchDirectory dir;
  const auto imu = dir.path("imu.csv");
  const auto truth = dir.path("truth.csv");
  const ToolRun synth = runTool(
      "synth --motion stationary --seconds 310 --errors paper-fog --seed 3 "
      "--attitude 1,2,60 --imu-out " +
      imu + " --truth-out " + truth);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  // WHEN it aligns for 300 s and navigates the last 10 s, twice
  const std::string options =
      " --subsamples 4 --frame earth --init-lla 39.933333333333333,"
      "116.33333333333333,0 --align 300 --imu " +
      imu + " --out ";
  ASSERT_EQ(runTool("sins" + options + dir.path("a.csv")).exit_code, 0);
  ASSERT_EQ(runTool("sins" + options + dir.path("b.csv")).exit_code, 0);
  // THEN both outputs are identical byte for byte, with one row per 4 samples after alignment
  const std::string a = readFile(dir.path("a.csv"));
  EXPECT_EQ(a, readFile(dir.path("b.csv")));
  auto reader = adapters::NavCsvReader::open(dir.path("a.csv"));
  ASSERT_TRUE(reader);
  int rows = 0;
  std::int64_t last_t_ns = 0;
  while (true) {
    auto row = reader.value().next();
    ASSERT_TRUE(row) << row.error().message;
    if (!row.value()) break;
    ++rows;
    last_t_ns = row.value()->t_ns;
  }
  EXPECT_EQ(rows, 250);
  EXPECT_EQ(last_t_ns, 310'000'000'000);
  // and compare finds the attitude within the gyrocompass limit (0.05 deg) plus margin
  const ToolRun compare = runTool("compare --nav " + dir.path("a.csv") + " --truth " + truth);
  ASSERT_EQ(compare.exit_code, 0) << compare.output;
  EXPECT_NE(compare.output.find("compared 250 rows"), std::string::npos) << compare.output;
}

}  // namespace
}  // namespace monorail
