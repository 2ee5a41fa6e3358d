// The bad-input edges of `monorail compare` and `monorail synth`: exit code 2 and a message
// that says what was wrong.
#include <gtest/gtest.h>

#include <string>

#include "../adapters/test_files.hpp"
#include "monorail/adapters/nav_csv.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

const std::string kEarth = std::string(adapters::kEarthNavCsvHeader) +
                           "\n1,1,0,0,0,0,0,0,39.9,116.3,0\n2,1,0,0,0,0,0,0,39.9,116.3,0\n";
const std::string kInertial =
    std::string(adapters::kInertialNavCsvHeader) + "\n1,1,0,0,0,0,0,0,0,0,0\n";

TEST(CompareCli, RefusesAMissingFile) {
  testing::ScratchDirectory dir;
  const auto nav = dir.file("nav.csv", kEarth);
  const ToolRun run = runTool("compare --nav " + nav + " --truth " + dir.path("none.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail compare: " + dir.path("none.csv") +
                            ": cannot open for reading: No such file or directory\n");
}

TEST(CompareCli, RefusesFilesOfDifferentFrames) {
  testing::ScratchDirectory dir;
  const auto nav = dir.file("nav.csv", kEarth);
  const auto truth = dir.file("truth.csv", kInertial);
  const ToolRun run = runTool("compare --nav " + nav + " --truth " + truth);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output,
            "monorail compare: " + nav + " and " + truth + " are of different frames\n");
}

TEST(CompareCli, RefusesFilesWithoutACommonTime) {
  testing::ScratchDirectory dir;
  const auto nav = dir.file("nav.csv", kEarth);
  const auto truth = dir.file("truth.csv", std::string(adapters::kEarthNavCsvHeader) +
                                               "\n1.5,1,0,0,0,0,0,0,39.9,116.3,0\n");
  const ToolRun run = runTool("compare --nav " + nav + " --truth " + truth);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail compare: no time of the navigation file is in the truth file\n");
}

TEST(CompareCli, ReportsABadRowWithItsLine) {
  testing::ScratchDirectory dir;
  const auto nav = dir.file("nav.csv", kEarth + "3,1,0,0,0,0,0,0,39.9,oops,0\n");
  const auto truth = dir.file("truth.csv", kEarth);
  const ToolRun run = runTool("compare --nav " + nav + " --truth " + truth);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output,
            "monorail compare: " + nav + ":4: column 10: expected a finite number, got 'oops'\n");
}

TEST(SynthCli, RefusesALatitudeNearThePole) {
  testing::ScratchDirectory dir;
  const ToolRun run = runTool("synth --motion stationary --lla 89.5,0,0 --imu-out " +
                              dir.path("imu.csv") + " --truth-out " + dir.path("truth.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "monorail synth: --lla: latitude must be within 89 deg of the equator\n");
}

TEST(SynthCli, RefusesAnUnknownMotionAndAnUnwritableOutput) {
  testing::ScratchDirectory dir;
  const ToolRun motion = runTool("synth --motion orbit --imu-out " + dir.path("imu.csv") +
                                 " --truth-out " + dir.path("truth.csv"));
  EXPECT_EQ(motion.exit_code, 2);
  EXPECT_NE(motion.output.find("--motion"), std::string::npos) << motion.output;
  const ToolRun output = runTool(
      "synth --motion stationary --seconds 1 --imu-out /nonexistent/imu.csv"
      " --truth-out " +
      dir.path("truth.csv"));
  EXPECT_EQ(output.exit_code, 2);
  EXPECT_NE(output.output.find("/nonexistent/imu.csv: cannot open for writing"), std::string::npos)
      << output.output;
}

}  // namespace
}  // namespace monorail
