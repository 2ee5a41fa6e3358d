// When the recorded advisor took each stop target, from a capture's poses and advice: the
// order reprocessing feeds the advisor in and replay sends in.
#include "monorail/adapters/dds/capture_targets.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "monorail/adapters/dds/cdr.hpp"

namespace monorail::dds {
namespace {

enum Channel : std::uint16_t { kPose = 1, kAdvisory, kTarget, kTargetDispose, kOtherPose };

class CaptureTargets : public ::testing::Test {
 protected:
  CaptureTargets() {
    addChannel(kPose, "FusedPose", "crane-1", "data");
    addChannel(kAdvisory, "StopAdvisory", "crane-1", "data");
    addChannel(kTarget, "StopTarget", "crane-1", "data");
    addChannel(kTargetDispose, "StopTarget", "crane-1", "dispose");
    addChannel(kOtherPose, "FusedPose", "crane-2", "data");
  }
  void addChannel(std::uint16_t id, const std::string& topic, const std::string& crane,
                  const std::string& kind) {
    capture_.channels[id] = {
        id,
        1,
        kind == "data" ? topic : topic + "/" + kind,
        "cdr",
        {{"dds_topic", topic}, {"partition", crane}, {"monorail.sample", kind}}};
  }
  void add(std::uint16_t channel, std::vector<std::uint8_t> cdr) {
    capture_.messages.push_back({channel, 0, ++log_ns_, 0, std::move(cdr)});
  }
  void pose(std::int64_t t_ns, std::uint16_t channel = kPose) {
    monorail_FusedPose p{};
    std::strcpy(p.crane_id, channel == kPose ? "crane-1" : "crane-2");
    p.t_ns = t_ns;
    p.input_t_ns = t_ns + 30;
    p.q_nb[0] = 1.0;
    add(channel, encode(p));
  }
  void advisory(std::int64_t t_ns, const char* target_id,
                monorail_StopPhase phase = monorail_STOP_CRUISE) {
    monorail_StopAdvisory a{};
    std::strcpy(a.crane_id, "crane-1");
    std::strcpy(a.target_id, target_id);
    a.t_ns = t_ns;
    a.phase = phase;
    add(kAdvisory, encode(a));
  }
  void target(std::uint16_t channel, const char* target_id) {
    monorail_StopTarget t{};
    std::strcpy(t.crane_id, "crane-1");
    std::strcpy(t.target_id, target_id);
    add(channel, encode(t));
  }

  mcap::Contents capture_;
  std::uint64_t log_ns_ = 0;
};

TEST_F(CaptureTargets, EachTargetIsTakenAtThePoseWhereTheRecordedAdviceChanged) {
  pose(10);
  target(kTarget, "stop-1");  // the recorder had it before pose 20, the advisor after
  pose(20);
  advisory(20, "");
  pose(30);
  advisory(30, "stop-1");
  pose(40);
  pose(99, kOtherPose);  // another crane's: no part of this one's order
  target(kTargetDispose, "stop-1");
  pose(50);
  advisory(50, "", monorail_STOP_NO_POSE);  // from the advisor's clock: not a change
  advisory(50, "stop-1");
  pose(60);
  advisory(60, "");

  const std::vector<TimedTarget> targets = timedTargets(capture_, "crane-1");
  ASSERT_EQ(targets.size(), 2u);
  EXPECT_EQ(targets[0].kind, SampleKind::kData);
  EXPECT_EQ(targets[0].after_pose_ns, 10);
  EXPECT_EQ(targets[0].at_pose_ns, 30);
  EXPECT_FALSE(targets[0].dueAt(20));
  EXPECT_TRUE(targets[0].dueAt(30));
  EXPECT_EQ(targets[1].kind, SampleKind::kDispose);
  EXPECT_EQ(targets[1].after_pose_ns, 40);
  EXPECT_EQ(targets[1].at_pose_ns, 60);
  EXPECT_TRUE(timedTargets(capture_, "crane-2").empty());
}

TEST_F(CaptureTargets, WithoutAdviceATargetIsTakenAfterThePoseRecordedBeforeIt) {
  pose(10);
  target(kTarget, "stop-1");
  pose(20);
  const std::vector<TimedTarget> targets = timedTargets(capture_, "crane-1");
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_FALSE(targets[0].at_pose_ns);
  EXPECT_FALSE(targets[0].dueAt(10));
  EXPECT_TRUE(targets[0].dueAt(20));
}

TEST_F(CaptureTargets, DamagedPosesAndAdviceAreLeftOut) {
  pose(10);
  target(kTarget, "stop-1");
  add(kPose, {0x00, 0x01, 0x00, 0x00, 0xde, 0xad});      // cut short
  add(kAdvisory, {0x00, 0x01, 0x00, 0x00, 0xff, 0xff});  // not an advisory
  pose(20);
  advisory(20, "stop-1");
  const std::vector<TimedTarget> targets = timedTargets(capture_, "crane-1");
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].after_pose_ns, 10);
  EXPECT_EQ(targets[0].at_pose_ns, 20);
  EXPECT_EQ(recordedPoses(capture_, "crane-1").size(), 2u);
}

TEST_F(CaptureTargets, RecordedPosesKeepTheIMUSampleTheyReflect) {
  pose(10);
  pose(99, kOtherPose);
  pose(20);
  const std::vector<RecordedPose> poses = recordedPoses(capture_, "crane-1");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].t_ns, 20);
  EXPECT_EQ(poses[1].input_t_ns, 50);
}

}  // namespace
}  // namespace monorail::dds
