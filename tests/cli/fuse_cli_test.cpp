// `monorail fuse` and `monorail stop-trial` as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "../adapters/test_files.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

const std::string kShortRun = R"([[track.segments]]
length_m = 200.0
[motion]
start_dwell_s = 30.0
cruise_distance_m = 80.0
end_dwell_s = 2.0
[tags]
first_tag_m = 40.0
spacing_m = 30.0
)";

std::string fuseArguments(const std::string& in, const std::string& out) {
  return "fuse --imu " + in + "/imu.csv --rfid " + in + "/rfid.csv --track " + in +
         "/track.csv --tags " + in + "/tags.csv --init-chainage 10 --align 30 --out " + out;
}

/// Simulates the short run into dir/sim.
bool simulateShortRun(const testing::ScratchDirectory& dir) {
  const auto scenario = dir.file("short.toml", kShortRun);
  return runTool("simulate --scenario " + scenario + " --seed 3 --out-dir " + dir.path("sim"))
             .exit_code == 0;
}

TEST(FuseCli, FusesASimulatedRunAndReportsItsFixes) {
  testing::ScratchDirectory dir;
  ASSERT_TRUE(simulateShortRun(dir));
  const ToolRun run = runTool(fuseArguments(dir.path("sim"), dir.path("fused.csv")) + " --events " +
                              dir.path("events.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("accepted"), std::string::npos);
  const std::string fused = readFile(dir.path("fused.csv"));
  EXPECT_EQ(fused.rfind("t,chainage_m,speed_mps,sigma_chainage_m,lat_deg,lon_deg,h_m\n", 0), 0u);
  EXPECT_GT(std::count(fused.begin(), fused.end(), '\n'), 1000);
  EXPECT_NE(readFile(dir.path("events.csv")).find("fix-accepted"), std::string::npos);
  // The paper's two-sample algorithm: an update every other sample, where the default
  // interpolated compensation updates at every one.
  const ToolRun paper = runTool(fuseArguments(dir.path("sim"), dir.path("fused2.csv")) +
                                " --compensation paper --subsamples 2");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  const std::string every_other = readFile(dir.path("fused2.csv"));
  EXPECT_LT(std::count(every_other.begin(), every_other.end(), '\n'),
            std::count(fused.begin(), fused.end(), '\n') * 11 / 20);
}

TEST(FuseCli, TakesTheDrivesOdometerAndRefusesABadDriveFileByLine) {
  testing::ScratchDirectory dir;
  ASSERT_TRUE(simulateShortRun(dir));
  const std::string sim = dir.path("sim");
  const std::string drive = readFile(sim + "/drive.csv");
  ASSERT_EQ(drive.rfind("t,encoder_count,wheel_speed_mps,brake,mode,commanded_speed_mps,"
                        "fault_flags\n",
                        0),
            0u);
  ToolRun run = runTool(fuseArguments(sim, dir.path("fused.csv")));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = runTool(fuseArguments(sim, dir.path("with-drive.csv")) + " --drive " + sim + "/drive.csv");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // The odometer changes the solution.
  EXPECT_NE(readFile(dir.path("with-drive.csv")), readFile(dir.path("fused.csv")));
  // Garbage on line 3: exit 2, naming the file's line and column.
  std::string bad = drive;
  const auto third_line = bad.find('\n', bad.find('\n') + 1) + 1;
  bad.insert(third_line, "1e3,garbage,,released,automatic,0,0\n");
  dir.file("bad-drive.csv", bad);
  run = runTool(fuseArguments(sim, dir.path("bad.csv")) + " --drive " + dir.path("bad-drive.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("bad-drive.csv:3: column 2 (encoder_count)"), std::string::npos)
      << run.output;
  EXPECT_FALSE(std::ifstream(dir.path("bad.csv")).good()) << "a half-written file is removed";
}

/// A crane's configuration as the services read it, for the short run in `sim`: the survey's
/// files relative to the configuration's folder, as deploy/config/crane.toml has them.
std::string craneConfiguration(const std::string& align_s, const std::string& extra = "") {
  return "[service]\ncrane_id = \"crane-1\"\n[navigation]\ntrack_csv = \"sim/track.csv\"\n"
         "tags_csv = \"sim/tags.csv\"\ninit_chainage_m = 10.0\nalign_s = " +
         align_s + "\n" + extra;
}

TEST(FuseCli, TakesTheCranesConfigurationAsItsServicesDo) {
  testing::ScratchDirectory dir;
  ASSERT_TRUE(simulateShortRun(dir));
  const std::string sim = dir.path("sim");
  const std::string io = " --imu " + sim + "/imu.csv --rfid " + sim + "/rfid.csv";
  ASSERT_EQ(runTool(fuseArguments(sim, dir.path("by-options.csv"))).exit_code, 0);
  // The same navigation from the crane's file: the same solution, byte for byte.
  const std::string config = dir.file("crane.toml", craneConfiguration("30.0"));
  ToolRun run = runTool("fuse --config " + config + io + " --out " + dir.path("by-file.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(readFile(dir.path("by-file.csv")), readFile(dir.path("by-options.csv")));
  // An option given takes the place of its key.
  const std::string long_align = dir.file("long.toml", craneConfiguration("300.0"));
  run = runTool("fuse --config " + long_align + io + " --align 30 --out " + dir.path("over.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(readFile(dir.path("over.csv")), readFile(dir.path("by-options.csv")));
  // The file's navigation is the services': its hang below the rail changes the solution.
  const std::string hang = dir.file("hang.toml", craneConfiguration("30.0", "hang_m = 1.0\n"));
  run = runTool("fuse --config " + hang + io + " --out " + dir.path("hang.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(readFile(dir.path("hang.csv")), readFile(dir.path("by-options.csv")));
}

TEST(FuseCli, RefusesABadConfigurationNamingFileAndKey) {
  testing::ScratchDirectory dir;
  ASSERT_TRUE(simulateShortRun(dir));
  const std::string sim = dir.path("sim");
  const std::string io =
      " --imu " + sim + "/imu.csv --rfid " + sim + "/rfid.csv --out " + dir.path("fused.csv");
  const std::string unknown =
      dir.file("unknown.toml", craneConfiguration("30.0", "hang_mm = 1.0\n"));
  ToolRun run = runTool("fuse --config " + unknown + io);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("unknown.toml: navigation.hang_mm: unknown key"), std::string::npos)
      << run.output;
  const std::string range = dir.file("range.toml", craneConfiguration("-5"));
  run = runTool("fuse --config " + range + io);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("range.toml: navigation.align_s"), std::string::npos) << run.output;
  run = runTool("fuse --config " + dir.path("none.toml") + io);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("none.toml"), std::string::npos) << run.output;
  // Without a file, the survey and the stand must be given.
  run = runTool("fuse --imu " + sim + "/imu.csv --rfid " + sim + "/rfid.csv --out " +
                dir.path("fused.csv") + " --align 30");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("needed without --config"), std::string::npos) << run.output;
}

TEST(FuseCli, BadInputExitsWithTwoAndNamesFileAndLine) {
  testing::ScratchDirectory dir;
  ASSERT_TRUE(simulateShortRun(dir));
  const std::string sim = dir.path("sim");
  // A read with NaN RSSI on line 3 of the reads.
  std::string reads = readFile(sim + "/rfid.csv");
  const auto second_line = reads.find('\n', reads.find('\n') + 1) + 1;
  reads.replace(
      reads.find_last_of(',', reads.find('\n', second_line)) + 1,
      reads.find('\n', second_line) - reads.find_last_of(',', reads.find('\n', second_line)) - 1,
      "nan");
  dir.file("sim/rfid.csv", reads);
  ToolRun run = runTool(fuseArguments(sim, dir.path("fused.csv")));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("rfid.csv:3: column 5 (rssi_dbm)"), std::string::npos) << run.output;
  EXPECT_FALSE(std::ifstream(dir.path("fused.csv")).good()) << "a half-written file is removed";
  // A start off the track.
  run = runTool(fuseArguments(sim, dir.path("fused.csv")) + " --init-chainage 5000");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--init-chainage"), std::string::npos) << run.output;
}

/// A 400 m straight rail, the crane standing 60 s to align.
const std::string kTrialScenario = R"([[track.segments]]
length_m = 400.0
[motion]
start_dwell_s = 60.0
)";

TEST(StopTrialCli, WritesTheSummaryWithEveryKey) {
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("trial.toml", kTrialScenario);
  const ToolRun run = runTool("stop-trial --scenario " + scenario +
                              " --runs 2 --seed 4 --summary " + dir.path("summary.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = readFile(dir.path("summary.json"));
  for (const char* key :
       {"\"runs\": 2", "\"stop_error_m\": [", "\"stop_error_p95_m\"", "\"along_track_error_p95_m\"",
        "\"nees_mean\"", "\"false_in_tolerance_claims\"", "\"missed_tags_detected\"",
        "\"missed_tags_total\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  }
}

/// A number of the summary, by its key.
double summaryNumber(const std::string& summary, const std::string& key) {
  const auto at = summary.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(summary.c_str() + at + key.size() + 4, nullptr);
}

TEST(StopTrialCli, EachEncoderFaultIsExcludedWithinASecondAndNoClaimIsFalse) {
  // The fault strikes 15 s into the drive, at cruise.
  testing::ScratchDirectory dir;
  for (const char* fault : {"stuck", "runaway", "dropped"}) {
    const auto scenario =
        dir.file(std::string(fault) + ".toml",
                 kTrialScenario + "[drive]\nfault = \"" + fault + "\"\nfault_at_s = 75.0\n");
    const ToolRun run =
        runTool("stop-trial --scenario " + scenario + " --runs 1 --seed 4 --summary " +
                dir.path(std::string(fault) + ".json"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string summary = readFile(dir.path(std::string(fault) + ".json"));
    EXPECT_EQ(summaryNumber(summary, "drive_faults_struck"), 1.0) << fault << "\n" << summary;
    EXPECT_EQ(summaryNumber(summary, "drive_faults_detected"), 1.0) << fault;
    EXPECT_LE(summaryNumber(summary, "drive_fault_detection_max_s"), 1.0) << fault;
    EXPECT_EQ(summaryNumber(summary, "false_in_tolerance_claims"), 0.0) << fault;
  }
}

TEST(StopTrialCli, TheBrakesHoldAParkedCraneWhereItStopped) {
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("trial.toml", kTrialScenario);
  ToolRun run = runTool("stop-trial --scenario " + scenario +
                        " --runs 1 --seed 4 --parked 300 --summary " + dir.path("braked.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string braked = readFile(dir.path("braked.json"));
  EXPECT_LT(summaryNumber(braked, "parked_drift_max_m"), 0.002) << braked;
  EXPECT_EQ(summaryNumber(braked, "parked_standing_runs"), 1.0) << braked;
  // Without the drive the IMU and the tags fuse alone.
  run = runTool("stop-trial --scenario " + scenario +
                " --runs 1 --seed 4 --without-drive --summary " + dir.path("alone.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string alone = readFile(dir.path("alone.json"));
  EXPECT_NE(alone.find("\"drive\": false"), std::string::npos) << alone;
  EXPECT_NE(summaryNumber(alone, "stop_error_p95_m"), summaryNumber(braked, "stop_error_p95_m"));
}

TEST(StopTrialCli, ConfiguresTheFilterFromTheCranesCommissioningNotFromTheScenario) {
  testing::ScratchDirectory dir;
  // The simulated cab hangs 2.0 m below the rail; commissioning measured 1.5 m (the template).
  const auto scenario = dir.file("trial.toml", kTrialScenario + "[crane]\nhang_m = 2.0\n");
  const auto trial = [&](const std::string& config, const std::string& summary) {
    return runTool("stop-trial --scenario " + scenario + config + " --runs 1 --seed 4 --summary " +
                   dir.path(summary));
  };
  ASSERT_EQ(trial("", "defaults.json").exit_code, 0);
  const auto template_file = dir.file("template.toml", craneConfiguration("300.0"));
  ASSERT_EQ(trial(" --config " + template_file, "template.json").exit_code, 0);
  // The template's values are the defaults: the same trial, byte for byte.
  EXPECT_EQ(readFile(dir.path("template.json")), readFile(dir.path("defaults.json")));
  // The hang the filter assumes is the configuration's, not the scenario's.
  const auto measured = dir.file("measured.toml", craneConfiguration("300.0", "hang_m = 2.0\n"));
  ASSERT_EQ(trial(" --config " + measured, "measured.json").exit_code, 0);
  EXPECT_NE(readFile(dir.path("measured.json")), readFile(dir.path("defaults.json")));
  // A bad key stops it, naming file and key.
  const auto bad = dir.file("bad.toml", craneConfiguration("300.0") + "[advisor]\nrate_hz = 0\n");
  ToolRun run = trial(" --config " + bad, "bad.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("bad.toml: advisor.rate_hz"), std::string::npos) << run.output;
  // The IMU's datasheet is the filter's: another random walk changes the trial; a figure out of
  // range or a misspelt one is refused by name.
  const auto noisy = dir.file("noisy.toml", craneConfiguration("300.0") +
                                                "[imu]\nangle_random_walk_deg_per_sqrt_h = 0.01\n");
  ASSERT_EQ(trial(" --config " + noisy, "noisy.json").exit_code, 0);
  EXPECT_NE(readFile(dir.path("noisy.json")), readFile(dir.path("defaults.json")));
  const auto zero = dir.file(
      "zero.toml", craneConfiguration("300.0") + "[imu]\nangle_random_walk_deg_per_sqrt_h = 0\n");
  run = trial(" --config " + zero, "zero.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("zero.toml: imu.angle_random_walk_deg_per_sqrt_h: expected a value"),
            std::string::npos)
      << run.output;
  const auto misspelt =
      dir.file("misspelt.toml", craneConfiguration("300.0") + "[imu]\nangle_random_walk = 0.003\n");
  run = trial(" --config " + misspelt, "misspelt.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("misspelt.toml: imu.angle_random_walk: unknown key"), std::string::npos)
      << run.output;
  const auto grade =
      dir.file("grade.toml", craneConfiguration("300.0") + "[imu]\ngrade = \"nav\"\n");
  run = trial(" --config " + grade, "grade.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("imu.grade: expected paper-fog or tactical-mems, got 'nav'"),
            std::string::npos)
      << run.output;
}

TEST(StopTrialCli, RunsEveryMemberOfTheCraneFamilyWithItsOwnConfiguration) {
  // Each member of deploy/scenarios/family loads, validates and runs one stop with its crane's
  // file; the summary carries the integrity keys the campaign tabulates.
  testing::ScratchDirectory dir;
  const std::string family = std::string(MONORAIL_SOURCE_DIR) + "/deploy/scenarios/family/";
  for (const char* member : {"long-hang", "mems", "misplaced-tag"}) {
    const ToolRun run =
        runTool("stop-trial --scenario " + family + member + "/scenario.toml --config " + family +
                member + "/crane.toml --runs 1 --seed 5 --parked 5 --summary " +
                dir.path(std::string(member) + ".json"));
    ASSERT_EQ(run.exit_code, 0) << member << "\n" << run.output;
    const std::string summary = readFile(dir.path(std::string(member) + ".json"));
    for (const char* key :
         {"\"interval_coverage\"", "\"protection_coverage\"", "\"integrity_lost_share\"",
          "\"parked_drift_max_m\"", "\"parked_standing_runs\""}) {
      EXPECT_NE(summary.find(key), std::string::npos) << member << " " << key;
    }
  }
}

/// A list of numbers of the summary, by its key.
std::vector<double> summaryList(const std::string& summary, const std::string& key) {
  std::vector<double> values;
  const auto at = summary.find("\"" + key + "\": [");
  if (at == std::string::npos) return values;
  const char* cursor = summary.c_str() + at + key.size() + 5;
  while (*cursor != ']') {
    char* end = nullptr;
    values.push_back(std::strtod(cursor, &end));
    if (end == cursor) break;  // not a number: the list ends here
    cursor = end;
    while (*cursor == ',' || *cursor == ' ') ++cursor;
  }
  return values;
}

TEST(StopTrialCli, PlacesEachTargetTheAskedDistancePastATag) {
  // Tags every 100 m from 50 m, surveyed to 1 cm: each target 5 to 25 m past one.
  testing::ScratchDirectory dir;
  const auto scenario = dir.file("trial.toml", kTrialScenario);
  const ToolRun run =
      runTool("stop-trial --scenario " + scenario +
              " --runs 4 --seed 4 --past-tag 5 25 --summary " + dir.path("summary.json"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = readFile(dir.path("summary.json"));
  EXPECT_EQ(summaryList(summary, "past_tag_m"), (std::vector<double>{5.0, 25.0})) << summary;
  const std::vector<double> targets = summaryList(summary, "target_m");
  ASSERT_EQ(targets.size(), 4U) << summary;
  for (const double target : targets) {
    const double past_tag = std::fmod(target - 50.0, 100.0);
    EXPECT_GE(past_tag, 5.0 - 0.05) << target;
    EXPECT_LE(past_tag, 25.0 + 0.05) << target;
  }
}

TEST(StopTrialCli, BadInputExitsWithTwoAndSaysWhat) {
  testing::ScratchDirectory dir;
  // A track too short for a target 150 m past the first tag ahead.
  const auto short_track = dir.file("short.toml", "[motion]\ncruise_distance_m = 20.0\n");
  ToolRun run = runTool("stop-trial --scenario " + short_track + " --runs 1 --seed 1 --summary " +
                        dir.path("summary.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("the track is too short"), std::string::npos) << run.output;
  const auto scenario = dir.file("trial.toml", "[[track.segments]]\nlength_m = 400.0\n");
  run = runTool("stop-trial --scenario " + scenario + " --runs 1 --seed 1 --summary " +
                dir.path("no/such/folder/summary.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("cannot write the summary"), std::string::npos) << run.output;
  run = runTool("stop-trial --scenario " + scenario + " --runs 0 --seed 1 --summary " +
                dir.path("summary.json"));
  EXPECT_EQ(run.exit_code, 2);
  run = runTool("stop-trial --scenario " + scenario + " --runs 1 --seed 1 --past-tag 30 20" +
                " --summary " + dir.path("summary.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--past-tag: its MAX lies below its MIN"), std::string::npos)
      << run.output;
  // One number, a distance of nothing, and a word: each exits 2 naming the option.
  for (const char* past_tag : {"5", "0 25", "5 x"}) {
    run = runTool("stop-trial --scenario " + scenario + " --runs 1 --seed 1 --past-tag " +
                  past_tag + " --summary " + dir.path("summary.json"));
    EXPECT_EQ(run.exit_code, 2) << past_tag;
    EXPECT_NE(run.output.find("--past-tag"), std::string::npos) << past_tag << ": " << run.output;
  }
}

}  // namespace
}  // namespace monorail
