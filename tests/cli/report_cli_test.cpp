// `monorail report` states each stop as it happened: from the advice given for it with poses,
// not from the advice for want of poses that follows the end of every run, and each target
// apart, also where dispatch sets a target of the same id again. The captures are written
// here, as monorail-record writes them, with what a simulated run publishes near its stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>

#include "../adapters/test_files.hpp"
#include "monorail/adapters/dds/capture_schemas.hpp"
#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/adapters/mcap.hpp"
#include "tool_runner.hpp"

namespace monorail {
namespace {

constexpr std::int64_t kMs = 1'000'000;  ///< ns

/// A capture of crane-1's StopTarget, StopAdvisory, FusedPose and CraneTruth, each message
/// logged 1 ms after its sensor time.
class CraneCapture {
 public:
  explicit CraneCapture(const std::string& path) {
    mcap::WriterOptions options;
    options.sync_chunks = false;
    auto opened = mcap::Writer::open(path, options);
    EXPECT_TRUE(opened) << opened.error().message;
    writer_ = std::move(opened).value();
    for (const char* topic : {"StopTarget", "StopAdvisory", "FusedPose", "CraneTruth"}) {
      auto schema = dds::channelSchemaOf(*dds::projectTopicNamed(topic), dds::SampleKind::kData);
      const auto schema_id = writer_->addSchema(schema.value().name, "omgidl", schema.value().idl);
      const auto channel = writer_->addChannel(
          schema_id.value(), topic, "cdr",
          {{"dds_topic", topic}, {"partition", "crane-1"}, {"monorail.sample", "data"}});
      channels_[topic] = channel.value();
    }
  }

  void target(std::int64_t t_ns, const char* id, double chainage_m) {
    monorail_StopTarget target{};
    std::strcpy(target.crane_id, "crane-1");
    std::strcpy(target.target_id, id);
    target.chainage_m = chainage_m;
    target.tolerance_m = 0.1;
    write("StopTarget", t_ns, dds::encode(target));
  }
  void advice(std::int64_t t_ns, const char* id, monorail_StopPhase phase, double to_go_m) {
    monorail_StopAdvisory advisory{};
    std::strcpy(advisory.crane_id, "crane-1");
    std::strcpy(advisory.target_id, id);
    advisory.t_ns = t_ns;
    advisory.phase = phase;
    advisory.distance_to_go_m = to_go_m;
    advisory.in_tolerance = phase == monorail_STOP_HELD;
    write("StopAdvisory", t_ns, dds::encode(advisory));
  }
  void pose(std::int64_t t_ns, double chainage_m) {
    monorail_FusedPose pose{};
    std::strcpy(pose.crane_id, "crane-1");
    pose.t_ns = t_ns;
    pose.status = monorail_POSE_NAVIGATING;
    pose.chainage_m = chainage_m;
    pose.sigma_chainage_m = 0.02;
    pose.q_nb[0] = 1.0;
    write("FusedPose", t_ns, dds::encode(pose));
  }
  void truth(std::int64_t t_ns, double chainage_m, double speed_mps) {
    monorail_CraneTruth truth{};
    std::strcpy(truth.crane_id, "crane-1");
    truth.t_ns = t_ns;
    truth.chainage_m = chainage_m;
    truth.speed_mps = speed_mps;
    write("CraneTruth", t_ns, dds::encode(truth));
  }
  void finish() { ASSERT_TRUE(writer_->finish()); }

 private:
  void write(const std::string& topic, std::int64_t t_ns, const std::vector<std::uint8_t>& cdr) {
    const auto t = static_cast<std::uint64_t>(t_ns);
    ASSERT_TRUE(writer_->write(channels_.at(topic), t + kMs, t, cdr));
  }
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, std::uint16_t> channels_;
};

/// A simulated run's approach to a target 10 m on, from `from_ms` on: driving at 1.24525 m/s
/// from `start_m` for 8 s, then standing, 9.962 m on (3.8 cm short); truth every 0.1 s, a pose
/// and an advice 10 ms after each: CRUISE, then STOP with the 13.9 cm to go the navigation
/// believes. The last truth sample comes 10 s after `from_ms`, the last pose 10 ms later.
void approach(CraneCapture& capture, const char* id, std::int64_t from_ms, double start_m) {
  for (int k = 0; k <= 100; ++k) {
    const bool driving = k < 80;
    const double driven_m = 1.24525 * 0.1 * std::min(k, 80);
    const std::int64_t t_ns = (from_ms + 100 * k) * kMs;
    capture.truth(t_ns, start_m + driven_m, driving ? 1.24525 : 0.0);
    capture.pose(t_ns + 10 * kMs, start_m + driven_m - 0.1);
    capture.advice(t_ns + 10 * kMs, id, driving ? monorail_STOP_CRUISE : monorail_STOP_STOP,
                   driving ? 10.0 - driven_m + 0.1 : 0.139);
  }
}

/// `monorail report` of the capture FOLDER/run.mcap: the rows of its table of stops of target
/// `id`, each from "| ID |" to the end of its line, in turn. (The plots want series these
/// captures leave out, IMU and tag fixes: only the table counts.)
std::vector<std::string> reportedStops(const testing::ScratchDirectory& dir,
                                       const std::string& id) {
  const ToolRun run = runTool("report " + dir.path("run.mcap") + " --out-dir " + dir.path("r"));
  EXPECT_NE(run.output.find("report of 1 crane(s)"), std::string::npos) << run.output;
  const std::string report = readFile(dir.path("r/report.md"));
  std::vector<std::string> rows;
  for (std::size_t at = report.find("| " + id + " |"); at != std::string::npos;
       at = report.find("| " + id + " |", at + 1)) {
    rows.push_back(report.substr(at, report.find('\n', at) - at));
  }
  return rows;
}

/// Dispatch's "stop-1" at 50 m; the crane standing 2 cm past it for 5 s, told STOP, held from
/// 4 s on; the same target written again at step `rewrite_at` (every 100 ms) where given.
void standHeldAtFifty(CraneCapture& capture, int rewrite_at = -1) {
  capture.target(0, "stop-1", 50.0);
  for (int k = 0; k <= 50; ++k) {
    const std::int64_t t_ns = 100 * k * kMs;
    if (k == rewrite_at) capture.target(t_ns, "stop-1", 50.0);
    capture.truth(t_ns, 50.02, 0.0);
    capture.pose(t_ns + 10 * kMs, 50.02);
    capture.advice(t_ns + 10 * kMs, "stop-1", k < 40 ? monorail_STOP_STOP : monorail_STOP_HELD,
                   -0.02);
  }
}

TEST(ReportCli, AStopIsWhereTheCraneStoodNotTheAdviceWithoutPosesAfterTheRun) {
  // GIVEN a run that stops 3.8 cm short of its target at 100 m, the advisor saying STOP
  // (unconfirmed), then the simulator ending: the advisor's STOP_NO_POSE at the time of the
  // last pose, 10 ms past the last truth sample.
  testing::ScratchDirectory dir;
  {
    CraneCapture capture(dir.path("run.mcap"));
    capture.target(0, "stop-1", 100.0);
    approach(capture, "stop-1", 0, 90.0);
    for (int i = 0; i < 3; ++i) capture.advice(10'010 * kMs, "stop-1", monorail_STOP_NO_POSE, 0.0);
    capture.finish();
  }
  // WHEN it is reported
  const auto rows = reportedStops(dir, "stop-1");
  // THEN the stop is stated as it ended: stopped at 8.01 s, never held, STOP with 0.139 m to
  // go, truth less target 99.962 - 100 = -0.038 m (the standing crane's last truth sample);
  // the advice without poses is said, after it.
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], "| stop-1 | 100.000 | 8.01 | never | stop, then no pose | 0.139 | -0.038 |");
}

TEST(ReportCli, ATargetSetAgainUnderTheSameIdIsAStopOfItsOwn) {
  // GIVEN dispatch's default id used for two stops: the first at 50 m, held from 4 s, the
  // crane standing 2 cm past; then one at 60.02 m, approached as above from 5.1 s and ended
  // without poses.
  testing::ScratchDirectory dir;
  {
    CraneCapture capture(dir.path("run.mcap"));
    standHeldAtFifty(capture);
    capture.target(5'050 * kMs, "stop-1", 60.02);
    approach(capture, "stop-1", 5'100, 50.02);
    capture.advice(15'110 * kMs, "stop-1", monorail_STOP_NO_POSE, 0.0);
    capture.finish();
  }
  // WHEN it is reported
  const auto rows = reportedStops(dir, "stop-1");
  // THEN each stop has a row of its own: the first stopped from 0.01 s, held at 4.01 s, 2 cm
  // past; the second as in the test above, 5.1 s later.
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], "| stop-1 | 50.000 | 0.01 | 4.01 | held | -0.020 | +0.020 |");
  EXPECT_EQ(rows[1], "| stop-1 | 60.020 | 13.11 | never | stop, then no pose | 0.139 | -0.038 |");
}

TEST(ReportCli, TheSameTargetWrittenAgainGoesOnWithItsStop) {
  // GIVEN a stop at 50 m held from 4 s, its target written again at 2 s, unchanged
  testing::ScratchDirectory dir;
  {
    CraneCapture capture(dir.path("run.mcap"));
    standHeldAtFifty(capture, 20);
    capture.finish();
  }
  // THEN it is one stop, stopped from 0.01 s and held at 4.01 s, as the advisor went on with it.
  const auto rows = reportedStops(dir, "stop-1");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], "| stop-1 | 50.000 | 0.01 | 4.01 | held | -0.020 | +0.020 |");
}

TEST(ReportCli, ACaptureCutShortIsDrawnAsFarAsItGoesAndSaysWhatIsMissing) {
  // GIVEN the golden capture cut after 30 % of its bytes: past the first poses and advice,
  // before the first tag fix (a recorder killed early, a copy cut short)
  testing::ScratchDirectory dir;
  {
    std::ifstream golden(std::string(MONORAIL_SOURCE_DIR) + "/tests/golden/demo.mcap",
                         std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(golden)), {});
    ASSERT_GT(bytes.size(), 1000u);
    std::ofstream(dir.path("cut.mcap"), std::ios::binary) << bytes.substr(0, bytes.size() * 3 / 10);
  }
  // WHEN it is reported
  const ToolRun run = runTool("report " + dir.path("cut.mcap") + " --out-dir " + dir.path("r"));
  // THEN the report succeeds, draws what the capture has, and names the figure it cannot
  // draw, leaving no image of it
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const std::string report = readFile(dir.path("r/report.md"));
  EXPECT_NE(report.find("the file is NOT complete"), std::string::npos) << report;
  EXPECT_NE(report.find("- Not drawn, fixes: no tag fix (RailFix accepted or rejected)."),
            std::string::npos)
      << report;
  EXPECT_FALSE(std::filesystem::exists(dir.path("r/crane-1/fixes.png")));
  for (const char* drawn : {"chainage", "speed", "compensation", "advisory", "stop"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path("r/crane-1/" + std::string(drawn) + ".png")))
        << drawn;
  }
}

}  // namespace
}  // namespace monorail
