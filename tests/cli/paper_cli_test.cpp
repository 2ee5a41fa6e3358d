// `monorail paper` writes its tables, figures and report (a short window keeps the test fast;
// the figures of the full case are measured by the command itself, see docs/numerics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "../adapters/test_files.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

TEST(PaperCli, WritesTablesFiguresAndAReportOfTheClaims) {
  testing::ScratchDirectory dir;
  const ToolRun run =
      runTool("paper --uniform-seconds 20 --align-seconds 60 --out-dir " + dir.path("paper"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string out = dir.path("paper");
  // Tables: three statistics for each of N = 2, 3, 4, as CSV and in the report.
  for (const char* table : {"/coning_error.csv", "/sculling_error.csv"}) {
    const std::string csv = readFile(out + table);
    EXPECT_EQ(csv.rfind("subsamples,statistic,x,y,z\n", 0), 0u) << table;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 10) << table;
    EXPECT_NE(csv.find("\n4,max,"), std::string::npos) << table;
  }
  const std::string report = readFile(out + "/report.md");
  for (const char* part : {"## What is compared with what", "Table 4's shape", "Table 5's shape",
                           "| position error within 0.16 m |", "| attitude error within 2 deg |",
                           "four-sample cuts the coning error",
                           "N = 4:", "## The other reading: a fixed update interval",
                           "| the same, fixed update interval |"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  // Figures: real PNG files from gnuplot.
  for (const char* figure :
       {"/fig10_excitation.png", "/fig12_cab_heave.png", "/fig13_cab_pitch.png",
        "/fig14_coning_error.png", "/fig15_sculling_error.png"}) {
    const std::string png = readFile(out + figure);
    ASSERT_GT(png.size(), 10'000u) << figure;
    EXPECT_EQ(png.substr(1, 3), "PNG") << figure;
  }
}

TEST(PaperCli, ABadWindowIsABadOption) {
  testing::ScratchDirectory dir;
  const ToolRun run = runTool("paper --uniform-seconds 1 --out-dir " + dir.path("paper"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--uniform-seconds"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace monorail
