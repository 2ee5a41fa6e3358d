// The services' logic without DDS, in one process: the SINS, fusion and advisor nodes fed the
// IDL samples the services would hand them, wired to each other as `monorail reprocess` wires
// them. A standing crane's exact IMU keeps every expected figure a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "../../services/nodes/advisor_node.hpp"
#include "../../services/nodes/fusion_node.hpp"
#include "../../services/nodes/sins_node.hpp"
#include "../navigation/straight_track.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/simulation/classical_motion.hpp"

namespace monorail::nodes {
namespace {

constexpr char kCrane[] = "crane-7";
constexpr double kStand_m = 50.0;
constexpr std::int64_t kPeriod_ns = 10'000'000;  // 100 Hz
constexpr int kBatch = 10;                       // samples a batch: 10 batches a second

navigation::TrackNavigatorConfig standingNavigator() {
  navigation::TrackNavigatorConfig config;
  config.init_chainage_m = kStand_m;
  config.init_chainage_sigma_m = 0.02;  // a surveyed parking point
  config.align_s = 5.0;
  return config;
}

/// Exact increments of an IMU standing on the rail at kStand_m, body x along the rail.
class StandingCrane {
 public:
  explicit StandingCrane(const navigation::TrackMap& map)
      : motion_{map.position(kStand_m, 0.0, -standingNavigator().hang_m),
                {0.0, 0.0, map.yaw_rad(kStand_m)}} {}

  /// The next batch, numbered from 1.
  const monorail_ImuBatch& next(const std::string& crane = kCrane) {
    std::vector<navigation::ImuSample> samples;
    for (int i = 0; i < kBatch; ++i, ++k_) {
      samples.push_back(motion_.sample(k_ * kPeriod_ns, (k_ + 1) * kPeriod_ns));
      samples.back().t_ns -= stamps_behind_ns_;
      stamps_behind_ns_ += static_cast<std::int64_t>(kPeriod_ns * stamps_short_ppm_ * 1e-6);
    }
    dds::toDds(crane, ++sequence_, samples, 0, storage_, batch_);
    return batch_;
  }
  /// Batch numbers lost on the way while the samples go on.
  void skipNumbers(std::uint64_t batches) { sequence_ += batches; }
  /// Samples the device never sent, the batches' numbers going on.
  void skipSamples(std::int64_t samples) { k_ += samples; }
  /// From now on, each sample's stamp comes this much short of a period after the last, as a
  /// device clock slewing towards its model stamps them.
  void shortenStamps(double ppm) { stamps_short_ppm_ = ppm; }
  /// Samples the device never sent, numbers and all.
  void skipTime(std::uint64_t batches) {
    sequence_ += batches;
    k_ += static_cast<std::int64_t>(batches) * kBatch;
  }

 private:
  simulation::StationaryOnEarth motion_;
  std::int64_t k_ = 0;
  double stamps_short_ppm_ = 0.0;
  std::int64_t stamps_behind_ns_ = 0;
  std::uint64_t sequence_ = 0;
  std::vector<monorail_ImuIncrement> storage_;
  monorail_ImuBatch batch_{};
};

/// The three nodes of one crane wired as reprocessing wires them: the fusion answers each of
/// the SINS's updates before the next, its poses go to the advisor.
class Chain {
 public:
  Chain()
      : map_(navigation::straightTrack(200.0, {})),
        crane_(map_),
        sins_(
            {kCrane, standingNavigator()}, map_, sins_report_,
            [this](const monorail_NavState& state) { onState(state); },
            [this](std::uint64_t sequence) { answer(sequence); }),
        fusion_(
            {kCrane, standingNavigator()}, map_, fusion_report_,
            {[this](const monorail_NavCorrection& c) { corrections_.push_back(c); },
             [this](const monorail_FusedPose& p) { onPose(p); }, [](const monorail_RailFix&) {}}),
        advisor_({kCrane, {}, 50.0}, map_, advisor_report_,
                 [this](const monorail_StopAdvisory& a) { advisories_.push_back(a); }) {}

  void run_s(double seconds) {
    const int batches = static_cast<int>(std::lround(seconds * 1e9 / (kPeriod_ns * kBatch)));
    for (int i = 0; i < batches; ++i) sins_.onBatch(crane_.next());
  }

  navigation::TrackMap map_;
  StandingCrane crane_;
  Report sins_report_, fusion_report_, advisor_report_;
  SinsNode sins_;
  FusionNode fusion_;
  AdvisorNode advisor_;
  std::vector<monorail_NavState> states_;
  std::vector<monorail_NavCorrection> corrections_;
  std::vector<monorail_FusedPose> poses_;
  std::vector<monorail_StopAdvisory> advisories_;
  std::vector<std::uint64_t> answered_;  ///< the sequences whose correction the SINS took

 private:
  void onState(const monorail_NavState& state) {
    states_.push_back(state);
    fusion_.onState(state);
  }
  void answer(std::uint64_t sequence) {
    if (corrections_.empty() || corrections_.back().sequence_number != sequence) return;
    if (sins_.takeCorrection(corrections_.back(), sequence) == SinsNode::Taken::kAnswered) {
      answered_.push_back(sequence);
    }
  }
  void onPose(const monorail_FusedPose& pose) {
    poses_.push_back(pose);
    advisor_.onPose(pose);
  }
};

int countMode(const std::vector<monorail_NavState>& states, monorail_NavMode mode) {
  int count = 0;
  for (const auto& state : states) count += state.mode == mode ? 1 : 0;
  return count;
}

monorail_StopTarget target(const char* crane, const char* id, double chainage_m,
                           double tolerance_m) {
  monorail_StopTarget out{};
  std::snprintf(out.crane_id, sizeof out.crane_id, "%s", crane);
  std::snprintf(out.target_id, sizeof out.target_id, "%s", id);
  out.chainage_m = chainage_m;
  out.tolerance_m = tolerance_m;
  return out;
}

TEST(SinsNodeTest, AlignsForItsWindowThenPublishesEveryUpdateInSequence) {
  // GIVEN a standing crane's exact IMU, WHEN 8 s of batches come
  Chain chain;
  chain.run_s(8.0);
  // THEN an aligning state each second of sensor time within the 5 s window, the alignment's
  // result at its end as update 1, then the updates 2, 3, ... with no gap.
  EXPECT_EQ(countMode(chain.states_, monorail_NAV_ALIGNING), 4);
  ASSERT_EQ(countMode(chain.states_, monorail_NAV_ALIGNED), 1);
  std::uint64_t expected = 0;
  for (const auto& state : chain.states_) {
    if (state.mode == monorail_NAV_ALIGNING) continue;
    EXPECT_EQ(state.sequence_number, expected + 1);
    expected = state.sequence_number;
    if (state.mode == monorail_NAV_ALIGNED) {
      EXPECT_EQ(state.t_ns, 5'000'000'000);
    }
  }
  // The interpolated compensation (the default) updates at every sample: 100 a second over the
  // 3 s after alignment, less the samples it holds back for its look-ahead.
  const int updates = countMode(chain.states_, monorail_NAV_NAVIGATING);
  EXPECT_EQ(updates, 300 - standingNavigator().lookahead);
  EXPECT_EQ(chain.sins_report_.samples_rejected, 0u);
  EXPECT_EQ(chain.sins_report_.samples_in, 80u);
}

TEST(SinsNodeTest, IgnoresAnotherCranesBatchesAndCountsDuplicatesAndLostNumbers) {
  Chain chain;
  chain.run_s(1.0);
  // Another crane's batch is not this node's input: not even counted.
  StandingCrane other(chain.map_);
  chain.sins_.onBatch(other.next("crane-8"));
  EXPECT_EQ(chain.sins_report_.samples_in, 10u);
  // The same batch again is a duplicate: rejected, not processed twice.
  const monorail_ImuBatch& batch = chain.crane_.next();
  chain.sins_.onBatch(batch);
  chain.sins_.onBatch(batch);
  EXPECT_EQ(chain.sins_report_.samples_rejected, 1u);
  // Three batch numbers that never came are counted lost; the samples went on, so the run does.
  const std::uint64_t run = chain.sins_.runId();
  chain.crane_.skipNumbers(3);
  chain.sins_.onBatch(chain.crane_.next());
  EXPECT_EQ(chain.sins_report_.samples_lost, 3u);
  EXPECT_EQ(chain.sins_.runId(), run);
}

TEST(SinsNodeTest, BridgesAGapOfUpToMaxBridgedSamplesAndAlignsAnewAfterALongerOne) {
  // The default max_bridged_samples is 20: a gap of 20 missing samples is bridged, one of 21
  // starts a new alignment.
  for (const int missing : {20, 21}) {
    Chain chain;
    chain.run_s(6.0);
    const std::uint64_t run = chain.sins_.runId();
    chain.crane_.skipSamples(missing);
    chain.run_s(1.0);
    if (missing == 20) {
      EXPECT_EQ(chain.sins_.runId(), run);
      EXPECT_EQ(chain.states_.back().mode, monorail_NAV_NAVIGATING);
    } else {
      EXPECT_NE(chain.sins_.runId(), run);
      EXPECT_EQ(chain.states_.back().mode, monorail_NAV_ALIGNING);
    }
  }
}

TEST(SinsNodeTest, BridgesOneLostSampleOnStampsSlewedShortOfThePeriodLearnt) {
  // GIVEN a device clock that, after the period was learnt, slews its stamps 500 ppm short
  Chain chain;
  chain.run_s(1.0);
  chain.crane_.shortenStamps(500.0);
  chain.run_s(5.0);
  const std::uint64_t run = chain.sins_.runId();
  // WHEN one sample is lost: two periods less 1000 ppm of one between the samples either side
  chain.crane_.skipSamples(1);
  chain.run_s(1.0);
  // THEN it is bridged, and nothing after it is taken for a gap
  EXPECT_EQ(chain.sins_report_.samples_lost, 1u);
  EXPECT_EQ(chain.sins_report_.samples_rejected, 0u);
  EXPECT_EQ(chain.sins_.runId(), run);
  EXPECT_EQ(chain.states_.back().mode, monorail_NAV_NAVIGATING);
}

TEST(SinsNodeTest, LeavesOutABatchTheDeviceFlagsAsFaulty) {
  Chain chain;
  chain.run_s(6.0);
  const std::uint64_t run = chain.sins_.runId();
  monorail_ImuBatch faulty = chain.crane_.next();
  faulty.status_flags = monorail_IMU_STATUS_SENSOR_FAULT;
  chain.sins_.onBatch(faulty);
  EXPECT_EQ(chain.sins_report_.samples_rejected, 1u);
  EXPECT_NE(chain.sins_report_.lastError().find("the device reports a sensor fault, 10 samples"),
            std::string::npos);
  // Its 10 samples are a gap the next batch's samples come after: bridged.
  chain.run_s(1.0);
  EXPECT_EQ(chain.sins_report_.samples_lost, 10u);
  EXPECT_EQ(chain.sins_.runId(), run);
}

TEST(SinsNodeTest, TakesABatchOfNumbersLostAndTimeMissingAsANewAlignment) {
  Chain chain;
  chain.run_s(6.0);
  const std::uint64_t run = chain.sins_.runId();
  chain.crane_.skipTime(3);  // 3 batches, 30 samples, never sent
  chain.run_s(1.0);
  EXPECT_EQ(chain.sins_report_.samples_lost, 3u);
  EXPECT_NE(chain.sins_.runId(), run);
}

TEST(SinsNodeTest, RejectsABatchWithANonFiniteIncrement) {
  Chain chain;
  chain.run_s(1.0);
  monorail_ImuBatch batch = chain.crane_.next();
  std::vector<monorail_ImuIncrement> increments(batch.samples._buffer,
                                                batch.samples._buffer + batch.samples._length);
  increments[4].dtheta_rad[1] = std::nan("");
  batch.samples._buffer = increments.data();
  const std::size_t states = chain.states_.size();
  chain.sins_.onBatch(batch);
  EXPECT_EQ(chain.sins_report_.samples_rejected, 1u);
  EXPECT_EQ(chain.states_.size(), states);
}

TEST(FusionNodeTest, AnswersEveryUpdateAtOnceAndHoldsAStandingCraneWhereItStands) {
  Chain chain;
  chain.run_s(8.0);
  // The alignment's result and each update are answered by a correction before the next one
  // is computed, and give one pose each.
  const int updates = countMode(chain.states_, monorail_NAV_ALIGNED) +
                      countMode(chain.states_, monorail_NAV_NAVIGATING);
  ASSERT_GT(updates, 1);
  EXPECT_EQ(static_cast<int>(chain.corrections_.size()), updates);
  EXPECT_EQ(static_cast<int>(chain.answered_.size()), updates);
  EXPECT_EQ(static_cast<int>(chain.poses_.size()), updates);
  for (std::size_t i = 0; i < chain.poses_.size(); ++i) {
    EXPECT_EQ(chain.poses_[i].sequence_number, chain.corrections_[i].sequence_number);
  }
  // Exact increments of a standing IMU: every solution lies on the stand to rounding (measured
  // 1.6e-10 m; a micrometre leaves room for other compilers, a millimetre's regression fails).
  // Standing, the zero-velocity updates keep the sigma at the stand's survey: it grows by
  // process noise only (measured 1e-6 m in 3 s).
  for (const monorail_FusedPose& pose : chain.poses_) {
    EXPECT_EQ(pose.status, monorail_POSE_NAVIGATING);
    EXPECT_NEAR(pose.chainage_m, kStand_m, 1e-6);
  }
  EXPECT_NEAR(chain.poses_.back().sigma_chainage_m, standingNavigator().init_chainage_sigma_m,
              1e-5);
  EXPECT_EQ(chain.fusion_report_.samples_rejected, 0u);
}

TEST(FusionNodeTest, CountsTheReadsAndDriveStatesThatNeverCame) {
  Chain chain;
  const auto read = [&](std::int32_t reader, std::uint64_t sequence) {
    monorail_RfidRead r{};
    std::strcpy(r.crane_id, kCrane);
    r.reader_id = reader;
    r.sequence_number = sequence;
    std::strcpy(r.epc, "E28011606000000000000001");
    r.rssi_dbm = -52.0;
    chain.fusion_.onRead(r);
  };
  const auto drive = [&](std::uint64_t sequence) {
    monorail_DriveState d{};
    std::strcpy(d.crane_id, kCrane);
    d.sequence_number = sequence;
    chain.fusion_.onDrive(d);
  };
  const auto drive_with_speeds = [&](std::uint64_t sequence) {
    monorail_DriveState d{};
    std::strcpy(d.crane_id, kCrane);
    d.sequence_number = sequence;
    d.has_encoder_count = true;
    d.has_wheel_speed = true;  // both: refused
    chain.fusion_.onDrive(d);
  };
  // Reader 1 skips 3 and 4; reader 2 numbers its own reads; reader 1 starting again is no gap.
  for (std::uint64_t n : {1, 2, 5}) read(1, n);
  read(2, 1);
  read(1, 1);
  EXPECT_EQ(chain.fusion_report_.samples_lost, 2u);
  for (std::uint64_t n : {1, 2, 4}) drive(n);
  EXPECT_EQ(chain.fusion_report_.samples_lost, 3u);
  EXPECT_NE(chain.fusion_report_.lastError().find("DriveState crane 'crane-7': sequence 4 after 2"),
            std::string::npos)
      << chain.fusion_report_.lastError();
  // A sample its checks refuse counts nothing, whatever its number.
  drive_with_speeds(1'000'000);
  EXPECT_EQ(chain.fusion_report_.samples_lost, 3u);
}

TEST(AdvisorNodeTest, HoldsAStandingCraneAtItsTargetAndForgetsTheTargetWhenDisposed) {
  Chain chain;
  chain.run_s(6.0);
  chain.advisor_.onTarget(target(kCrane, "bay-3", kStand_m, 0.2), true, true);
  chain.run_s(2.0);
  ASSERT_FALSE(chain.advisories_.empty());
  const monorail_StopAdvisory held = chain.advisories_.back();
  EXPECT_STREQ(held.target_id, "bay-3");
  EXPECT_EQ(held.phase, monorail_STOP_HELD);
  // Standing, and the protection level of a 2 cm sigma (4.42 x 1.25 x 2 cm + 1 cm = 12 cm) lies
  // inside the 20 cm tolerance.
  EXPECT_TRUE(held.in_tolerance);
  EXPECT_NEAR(held.protection_level_m, 0.12, 0.005);
  EXPECT_DOUBLE_EQ(held.advised_speed_mps, 0.0);

  // A dispose carries the key only; the advice then follows no target.
  chain.advisor_.onTarget(target(kCrane, "bay-3", 0.0, 0.0), false, false);
  chain.run_s(0.5);
  EXPECT_STREQ(chain.advisories_.back().target_id, "");
  EXPECT_EQ(chain.advisories_.back().phase, monorail_STOP_IDLE);
  EXPECT_FALSE(chain.advisories_.back().in_tolerance);
}

TEST(AdvisorNodeTest, TheSameTargetWrittenAgainLeavesAHeldCraneHeld) {
  Chain chain;
  chain.run_s(6.0);
  chain.advisor_.onTarget(target(kCrane, "bay-3", kStand_m, 0.2), true, true);
  chain.run_s(2.0);
  ASSERT_EQ(chain.advisories_.back().phase, monorail_STOP_HELD);
  // WHEN dispatch writes the same target again, THEN the crane stays held, never creeping.
  const std::size_t before = chain.advisories_.size();
  chain.advisor_.onTarget(target(kCrane, "bay-3", kStand_m, 0.2), true, true);
  chain.run_s(1.0);
  for (std::size_t i = before; i < chain.advisories_.size(); ++i) {
    EXPECT_EQ(chain.advisories_[i].phase, monorail_STOP_HELD) << i;
    EXPECT_DOUBLE_EQ(chain.advisories_[i].advised_speed_mps, 0.0) << i;
  }
  // A changed target is a new stop: 5 cm on, the crane is told to move.
  chain.advisor_.onTarget(target(kCrane, "bay-3", kStand_m + 0.05, 0.01), true, true);
  chain.run_s(0.5);
  EXPECT_NE(chain.advisories_.back().phase, monorail_STOP_HELD);
}

TEST(AdvisorNodeTest, TakesNeitherTargetsNorPosesOfAnotherCrane) {
  Chain chain;
  chain.run_s(6.0);
  chain.advisor_.onTarget(target("crane-8", "bay-3", kStand_m, 0.1), true, true);
  chain.run_s(1.0);
  EXPECT_STREQ(chain.advisories_.back().target_id, "");
  monorail_FusedPose foreign = chain.poses_.back();
  std::snprintf(foreign.crane_id, sizeof foreign.crane_id, "%s", "crane-8");
  EXPECT_FALSE(chain.advisor_.onPose(foreign));
}

TEST(AdvisorNodeTest, AdvisesAtItsRateOfSensorTime) {
  Chain chain;
  chain.run_s(6.0);
  const std::size_t before = chain.advisories_.size();
  const std::int64_t from_ns = chain.poses_.back().t_ns;
  chain.run_s(4.0);
  const double seconds = (chain.poses_.back().t_ns - from_ns) * 1e-9;
  // 50 advisories a second of sensor time, the phase unchanged (idle) throughout: one more or
  // less at either end of the window.
  const double advised = static_cast<double>(chain.advisories_.size() - before);
  EXPECT_NEAR(advised, 50.0 * seconds, 1.0);
}

TEST(AdvisorNodeTest, AdvisesStandingWhenPosesStopComing) {
  Chain chain;
  chain.run_s(6.0);
  chain.advisor_.onTarget(target(kCrane, "bay-3", kStand_m + 20.0, 0.1), true, true);
  chain.run_s(1.0);
  EXPECT_GT(chain.advisories_.back().advised_speed_mps, 0.0);
  chain.advisor_.onPoseTimeout();
  EXPECT_EQ(chain.advisories_.back().phase, monorail_STOP_NO_POSE);
  EXPECT_DOUBLE_EQ(chain.advisories_.back().advised_speed_mps, 0.0);
}

}  // namespace
}  // namespace monorail::nodes
