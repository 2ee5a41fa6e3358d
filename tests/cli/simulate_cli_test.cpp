// `monorail simulate` as a user runs it: reproducible files, a perfect run that `sins`
// follows, and bad scenario files named by file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "../adapters/test_files.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

const std::string kShortRun = R"([motion]
start_dwell_s = 2.0
cruise_distance_m = 20.0
end_dwell_s = 1.0
[tags]
first_tag_m = 30.0
spacing_m = 10.0
)";

TEST(SimulateCli, SameSeedSameBytesOtherSeedOtherBytes) {
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("short.toml", kShortRun);
  for (const char* run : {"a", "b", "c"}) {
    const std::string seed = std::string(run) == "c" ? "8" : "7";
    const ToolRun result = runTool("simulate --scenario " + scenario + " --seed " + seed +
                                   " --out-dir " + dir.path(run));
    ASSERT_EQ(result.exit_code, 0) << result.output;
  }
  for (const char* file : {"/imu.csv", "/rfid.csv", "/truth.csv", "/track.csv", "/tags.csv"}) {
    EXPECT_EQ(readFile(dir.path("a") + file), readFile(dir.path("b") + file)) << file;
  }
  EXPECT_NE(readFile(dir.path("a") + "/imu.csv"), readFile(dir.path("c") + "/imu.csv"));
  EXPECT_NE(readFile(dir.path("a") + "/rfid.csv"), readFile(dir.path("c") + "/rfid.csv"));
  EXPECT_EQ(readFile(dir.path("a") + "/imu.csv").rfind("t,dtheta_x", 0), 0u);
  const std::string reads = readFile(dir.path("a") + "/rfid.csv");
  EXPECT_GT(std::count(reads.begin(), reads.end(), '\n'), 10);
}

TEST(SimulateCli, SinsFollowsAPerfectRunToAMillimetre) {
  // GIVEN a winding, climbing run of 141 s with a perfect IMU and no vibration
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("perfect.toml", R"(
[[track.segments]]
length_m = 60.0
grade_end = 0.02
[[track.segments]]
length_m = 40.0
curvature_end_per_m = 0.02
grade_start = 0.02
grade_end = 0.02
[[track.segments]]
length_m = 60.0
curvature_start_per_m = 0.02
curvature_end_per_m = 0.02
grade_start = 0.02
grade_end = -0.03
[[track.segments]]
length_m = 120.0
curvature_start_per_m = 0.02
grade_start = -0.03
[crane]
vibration = false
[motion]
start_dwell_s = 5.0
cruise_distance_m = 220.0
end_dwell_s = 5.0
[imu]
grade = "perfect"
)");
  ASSERT_EQ(runTool("simulate --scenario " + scenario + " --seed 1 --out-dir " + dir.path("run"))
                .exit_code,
            0);
  // WHEN sins starts from the first truth row
  std::istringstream truth(readFile(dir.path("run") + "/truth.csv"));
  std::string header, first;
  std::getline(truth, header);
  std::getline(truth, first);
  std::vector<std::string> f;
  std::stringstream fields(first);
  for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
  ASSERT_EQ(f.size(), 13u);
  const ToolRun sins = runTool(
      "sins --imu " + dir.path("run") + "/imu.csv --subsamples 4 --frame earth --init-quat " +
      f[3] + "," + f[4] + "," + f[5] + "," + f[6] + " --init-lla " + f[7] + "," + f[8] + "," +
      f[9] + " --init-vel " + f[10] + "," + f[11] + "," + f[12] + " --out " + dir.path("nav.csv"));
  ASSERT_EQ(sins.exit_code, 0) << sins.output;
  const ToolRun compare = runTool("compare --nav " + dir.path("nav.csv") + " --truth " +
                                  dir.path("run") + "/truth.csv");
  ASSERT_EQ(compare.exit_code, 0) << compare.output;
  // THEN the largest errors over the run are below 1 mm and 1e-6 rad (5.7e-5 deg); measured
  // 0.28 mm and 3e-9 deg
  double horizontal = 1.0, vertical = 1.0, velocity = 1.0, attitude = 1.0;
  const std::string max_line = compare.output.substr(compare.output.find("max:"));
  ASSERT_EQ(std::sscanf(max_line.c_str(),
                        "max: horizontal %lf m, vertical %lf m, velocity %lf m/s, attitude %lf deg",
                        &horizontal, &vertical, &velocity, &attitude),
            4)
      << compare.output;
  EXPECT_LT(std::hypot(horizontal, vertical), 1e-3);
  EXPECT_LT(attitude, 5.7e-5);
}

TEST(SimulateCli, AMissingScenarioFileExitsWithTwo) {
  testing::ScratchDirectory dir;
  const ToolRun run = runTool("simulate --scenario " + dir.path("none.toml") +
                              " --seed 1 --out-dir " + dir.path("out"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail simulate: " + dir.path("none.toml") +
                            ": File could not be opened for reading\n");
}

struct BadScenario {
  const char* name;
  std::string contents;
  std::string expected;  ///< the message after "<path>:", or its start
};

void PrintTo(const BadScenario& scenario, std::ostream* out) {
  *out << scenario.name;
}

class SimulateBadScenario : public ::testing::TestWithParam<BadScenario> {};

TEST_P(SimulateBadScenario, ExitsWithTwoAndNamesFileLineAndKey) {
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("bad.toml", GetParam().contents);
  const ToolRun run =
      runTool("simulate --scenario " + scenario + " --seed 1 --out-dir " + dir.path("out"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  // The whole message where it is ours; toml++ words its own syntax errors after the line.
  EXPECT_EQ(run.output.rfind("monorail simulate: " + scenario + ":" + GetParam().expected, 0), 0u)
      << run.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimulateBadScenario,
    ::testing::Values(
        BadScenario{"UnknownKey", "[motion]\ncruise_speed = 2.0\n",
                    "2: motion.cruise_speed: unknown key\n"},
        BadScenario{"UnknownSection", "[engine]\npower_kw = 100\n", "1: engine: unknown key"},
        BadScenario{"WrongType", "[imu]\nrate_hz = \"fast\"\n",
                    "2: imu.rate_hz: expected a finite number"},
        BadScenario{"NaN", "[imu]\nrate_hz = nan\n", "2: imu.rate_hz: expected a finite number"},
        BadScenario{"OutOfRange", "[motion]\n\ncruise_speed_mps = 40.0\n",
                    "3: motion.cruise_speed_mps: expected a value in [0.010000, 10.000000], got "
                    "40.000000"},
        BadScenario{"BadGrade", "[imu]\ngrade = \"navigation\"\n",
                    "2: imu.grade: expected paper-fog, tactical-mems or perfect, got 'navigation'"},
        BadScenario{"PerfectImuWithFigures",
                    "[imu]\ngrade = \"perfect\"\nangle_random_walk_deg_per_sqrt_h = 0.003\n",
                    "3: imu.angle_random_walk_deg_per_sqrt_h: a perfect IMU has no errors to "
                    "specify"},
        BadScenario{"ImuFigureOutOfRange", "[imu]\nangle_random_walk_deg_per_sqrt_h = 0.0\n",
                    "2: imu.angle_random_walk_deg_per_sqrt_h: expected a value in"},
        BadScenario{"SwayTooWide", "[crane]\nsway_amplitude_deg = 10.0\n",
                    "2: crane.sway_amplitude_deg: expected a value in"},
        BadScenario{"MisplacedTagNegative", "[tags]\nmisplaced_tag = -1\n",
                    "2: tags.misplaced_tag: expected a value in"},
        BadScenario{"DriveFault", "[drive]\nfault = \"broken\"\n",
                    "2: drive.fault: expected none, stuck, runaway or dropped"},
        BadScenario{"DriveRate", "[drive]\nrate_hz = 0.0\n",
                    "2: drive.rate_hz: expected a value in"},
        BadScenario{"DriveWrongType", "[drive]\nenabled = 1\n",
                    "2: drive.enabled: expected true or false"},
        BadScenario{"ReaderJitter", "[reader]\nround_jitter = 1.5\n",
                    "2: reader.round_jitter: expected a value in"},
        BadScenario{"RoughnessLevel", "[vertical]\nroughness_level = 9\n",
                    "2: vertical.roughness_level: expected a level of Table 2, 1..8, got 9"},
        BadScenario{"SegmentTooSharp",
                    "[[track.segments]]\nlength_m = 500.0\ncurvature_start_per_m = 0.5\n",
                    "1: track.segments[0].curvature: expected at most 0.25 1/m (a 4 m radius), "
                    "got 0.500000"},
        BadScenario{"Syntax", "[motion\ncruise_speed_mps = 2\n", "1: "},
        BadScenario{"RunBeyondTrack", "[motion]\ncruise_distance_m = 5000.0\n",
                    "1: motion: the run ends at chainage 5031.333333 m, beyond the track's "
                    "100.000000 m\n"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace monorail
