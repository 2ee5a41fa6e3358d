// Checkpoints of the SINS and the fusion: a pair restored into new nodes, fed the same inputs,
// continues the run bit for bit; a checkpoint of another crane, configuration or layout, or
// damaged, is refused and leaves the node as it was.
#include "../../services/nodes/checkpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../../services/nodes/fusion_node.hpp"
#include "../../services/nodes/sins_node.hpp"
#include "monorail/adapters/dds/cdr.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/navigation/state_archive.hpp"
#include "monorail/simulation/simulated_crane.hpp"

namespace monorail::nodes {
namespace {

constexpr char kCrane[] = "crane-3";
constexpr std::uint64_t kFingerprint = 0x5eed;
constexpr int kBatch = 10;
constexpr double kAlign_s = 20.0;
constexpr double kDrive_s = 70.0;  // past the tag at 100 m and the crane's brakes and odometer

/// One input as a service receives it.
struct Input {
  enum class Kind { kBatch, kRead, kDrive } kind;
  std::vector<navigation::ImuSample> samples;
  navigation::RfidRead read;
  navigation::DriveReading drive;
  std::uint64_t sequence = 0;
};

/// The default scenario's crane standing for its alignment, then driven at 1.5 m/s: its
/// batches, and its reads and drive states before the batch that reaches their time.
struct CraneRun {
  navigation::TrackMap map;
  navigation::TrackNavigatorConfig config;
  std::vector<Input> inputs;
};

const CraneRun& simulatedRun() {
  static const CraneRun run = [] {
    const simulation::SimulationScenario scenario;
    simulation::SimulatedCrane crane(scenario, {}, 7);
    CraneRun out{crane.surveyedMap(), {}, {}};
    out.config.init_chainage_m = scenario.motion.start_chainage_m;
    out.config.align_s = kAlign_s;
    crane.command(kAlign_s, 1.5);
    std::uint64_t batches = 0, reads = 0, drives = 0;
    Input batch{Input::Kind::kBatch, {}, {}, {}, 0};
    while (crane.now_ns() < static_cast<std::int64_t>((kAlign_s + kDrive_s) * 1e9)) {
      simulation::SimulatedCrane::Step step = crane.step();
      for (const auto& read : step.reads)
        out.inputs.push_back({Input::Kind::kRead, {}, read, {}, ++reads});
      for (const auto& drive : step.drive)
        out.inputs.push_back({Input::Kind::kDrive, {}, {}, drive, ++drives});
      batch.samples.push_back(step.imu);
      if (batch.samples.size() < kBatch) continue;
      batch.sequence = ++batches;
      out.inputs.push_back(batch);
      batch.samples.clear();
    }
    return out;
  }();
  return run;
}

/// A SINS and a fusion answering each other, recording what they publish as CDR.
class Pair {
 public:
  explicit Pair(const CraneRun& run)
      : sins_(
            {kCrane, run.config, 20, kFingerprint}, run.map, sins_report_,
            [this](const monorail_NavState& s) { onState(s); },
            [this](std::uint64_t sequence) { answer(sequence); }),
        fusion_({kCrane, run.config, 10.0, kFingerprint}, run.map, fusion_report_,
                {[this](const monorail_NavCorrection& c) {
                   corrections_.push_back(dds::encode(c));
                   pending_ = c;
                 },
                 [this](const monorail_FusedPose& p) { poses_.push_back(dds::encode(p)); },
                 [this](const monorail_RailFix& f) {
                   fixes_.push_back(dds::encode(f));
                   fix_sequences_.push_back(state_sequences_.back());
                 }}) {
    sins_.onCheckpoint([this](const Checkpoint& c) { sins_checkpoints_.push_back(c); });
    fusion_.onCheckpoint([this](const Checkpoint& c) { fusion_checkpoints_.push_back(c); });
  }

  void feed(const Input& input) {
    switch (input.kind) {
      case Input::Kind::kBatch: {
        std::vector<monorail_ImuIncrement> storage;
        monorail_ImuBatch batch{};
        dds::toDds(kCrane, input.sequence, input.samples, 0, storage, batch);
        return sins_.onBatch(batch);
      }
      case Input::Kind::kRead: {
        monorail_RfidRead read{};
        dds::toDds(kCrane, input.sequence, input.read, read);
        return fusion_.onRead(read);
      }
      case Input::Kind::kDrive: {
        monorail_DriveState drive{};
        dds::toDds(kCrane, input.sequence, input.drive, drive);
        return fusion_.onDrive(drive);
      }
    }
  }
  void feedAll(const CraneRun& run) {
    for (const Input& input : run.inputs) feed(input);
  }

  Report sins_report_, fusion_report_;
  SinsNode sins_;
  FusionNode fusion_;
  std::vector<std::vector<std::uint8_t>> states_, corrections_, poses_, fixes_;
  std::vector<std::uint64_t> state_sequences_;
  std::vector<std::uint64_t> fix_sequences_;  ///< the update each fix came with
  std::vector<Checkpoint> sins_checkpoints_, fusion_checkpoints_;

 private:
  void onState(const monorail_NavState& state) {
    states_.push_back(dds::encode(state));
    state_sequences_.push_back(state.sequence_number);
    fusion_.onState(state);
  }
  void answer(std::uint64_t sequence) {
    if (pending_) static_cast<void>(sins_.takeCorrection(*pending_, sequence));
    pending_.reset();
  }
  std::optional<monorail_NavCorrection> pending_;
};

/// The outputs after update `sequence`: the states numbered after it, and as many of the last
/// corrections and poses (one each per update).
std::vector<std::vector<std::uint8_t>> lastOf(const std::vector<std::vector<std::uint8_t>>& all,
                                              std::size_t count) {
  return {all.end() - static_cast<std::ptrdiff_t>(std::min(count, all.size())), all.end()};
}

const Pair& uninterrupted() {
  static const Pair* pair = [] {
    auto* p = new Pair(simulatedRun());
    p->feedAll(simulatedRun());
    return p;
  }();
  return *pair;
}

/// The checkpoint of `kind` taken after update `sequence`.
const Checkpoint& checkpointAfter(const std::vector<Checkpoint>& checkpoints,
                                  std::uint64_t sequence) {
  const auto it = std::find_if(checkpoints.begin(), checkpoints.end(),
                               [&](const Checkpoint& c) { return c.sequence == sequence; });
  EXPECT_NE(it, checkpoints.end()) << "no checkpoint after update " << sequence;
  return *it;
}

TEST(CheckpointTest, TheSinsAndTheFusionTakeOneAfterTheSameUpdatesEverySecondOfSensorTime) {
  const Pair& run = uninterrupted();
  ASSERT_EQ(run.sins_checkpoints_.size(), run.fusion_checkpoints_.size());
  // One after the alignment, then one a second until the end: 70 s of driving.
  EXPECT_NEAR(static_cast<double>(run.sins_checkpoints_.size()), kDrive_s + 1.0, 1.0);
  for (std::size_t i = 0; i < run.sins_checkpoints_.size(); ++i) {
    EXPECT_EQ(run.sins_checkpoints_[i].sequence, run.fusion_checkpoints_[i].sequence);
    EXPECT_EQ(run.sins_checkpoints_[i].t_ns, run.fusion_checkpoints_[i].t_ns);
  }
  // Far below the bound a reader accepts: the fusion's grows with its 30 s of along-track
  // corrections, 54 kB at 100 Hz (measured), a fifth of the bound at 1 kHz.
  for (const auto* all : {&run.sins_checkpoints_, &run.fusion_checkpoints_}) {
    for (const Checkpoint& c : *all) EXPECT_LT(encodeCheckpoint(c).size(), kMaxCheckpointBytes / 8);
  }
}

// GIVEN the checkpoints both nodes took after one update of a run with tags and the drive
// WHEN new nodes take them up and are fed the whole run again (what they hold comes again)
// THEN every state, correction, pose and fix after that update is the uninterrupted run's.
TEST(CheckpointTest, APairRestoredMidRunContinuesItBitForBit) {
  const Pair& reference = uninterrupted();
  ASSERT_GE(reference.fixes_.size(), 1u) << "the run passes no tag";
  for (const double at_s : {kAlign_s + 5.0, kAlign_s + 33.3, kAlign_s + 61.7}) {
    const auto t_ns = static_cast<std::int64_t>(at_s * 1e9);
    const auto sins_it =
        std::find_if(reference.sins_checkpoints_.begin(), reference.sins_checkpoints_.end(),
                     [&](const Checkpoint& c) { return c.t_ns >= t_ns; });
    ASSERT_NE(sins_it, reference.sins_checkpoints_.end());
    const std::uint64_t after = sins_it->sequence;
    // Through their bytes, as a file or a topic carries them.
    const Checkpoint sins = decodeCheckpoint(encodeCheckpoint(*sins_it)).value();
    const Checkpoint fusion =
        decodeCheckpoint(encodeCheckpoint(checkpointAfter(reference.fusion_checkpoints_, after)))
            .value();

    Pair restored(simulatedRun());
    ASSERT_TRUE(restored.sins_.restore(sins)) << at_s;
    ASSERT_TRUE(restored.fusion_.restore(fusion)) << at_s;
    restored.feedAll(simulatedRun());

    const std::size_t updates_after = static_cast<std::size_t>(
        std::count_if(reference.state_sequences_.begin(), reference.state_sequences_.end(),
                      [&](std::uint64_t s) { return s > after; }));
    ASSERT_GT(updates_after, 100u);
    EXPECT_EQ(restored.states_, lastOf(reference.states_, updates_after)) << at_s;
    EXPECT_EQ(restored.corrections_, lastOf(reference.corrections_, updates_after)) << at_s;
    EXPECT_EQ(restored.poses_, lastOf(reference.poses_, updates_after)) << at_s;
    const std::size_t fixes_after = static_cast<std::size_t>(
        std::count_if(reference.fix_sequences_.begin(), reference.fix_sequences_.end(),
                      [&](std::uint64_t s) { return s > after; }));
    EXPECT_EQ(restored.fixes_, lastOf(reference.fixes_, fixes_after)) << at_s;
    EXPECT_EQ(restored.sins_report_.samples_rejected + restored.fusion_report_.samples_rejected,
              0u);
  }
}

// GIVEN a SINS restarted from a checkpoint an update or more before where the fusion is
// WHEN it computes those updates again
// THEN the fusion answers each with the correction it sent then, and the run goes on as
// uninterrupted.
TEST(CheckpointTest, TheFusionAnswersUpdatesComputedAgainWithTheCorrectionsItSentThen) {
  const Pair& reference = uninterrupted();
  const CraneRun& run = simulatedRun();
  Pair pair(run);
  const std::int64_t kill_ns = static_cast<std::int64_t>((kAlign_s + 40.0) * 1e9);
  std::size_t next = 0;
  while (next < run.inputs.size() && (run.inputs[next].kind != Input::Kind::kBatch ||
                                      run.inputs[next].samples.back().t_ns < kill_ns)) {
    pair.feed(run.inputs[next++]);
  }
  // The SINS dies after a checkpoint and more updates; a new one takes up its last checkpoint.
  const Checkpoint last = pair.sins_checkpoints_.back();
  Report report;
  std::optional<monorail_NavCorrection> pending;
  std::vector<std::vector<std::uint8_t>> states;
  SinsNode again(
      {kCrane, run.config, 20, kFingerprint}, run.map, report,
      [&](const monorail_NavState& s) {
        states.push_back(dds::encode(s));
        pair.fusion_.onState(s);
      },
      [&](std::uint64_t sequence) {
        if (!pair.corrections_.empty()) {
          pending = *dds::decode<monorail_NavCorrection>(pair.corrections_.back()).value();
        }
        if (pending) static_cast<void>(again.takeCorrection(*pending, sequence));
      });
  ASSERT_TRUE(again.restore(last));
  const std::size_t corrections_before = pair.corrections_.size();
  for (const Input& input : run.inputs) {
    if (input.kind == Input::Kind::kBatch) {
      std::vector<monorail_ImuIncrement> storage;
      monorail_ImuBatch batch{};
      dds::toDds(kCrane, input.sequence, input.samples, 0, storage, batch);
      again.onBatch(batch);
    } else if (&input >= &run.inputs[next]) {
      pair.feed(input);
    }
  }
  const std::size_t updates_after = static_cast<std::size_t>(
      std::count_if(reference.state_sequences_.begin(), reference.state_sequences_.end(),
                    [&](std::uint64_t s) { return s > last.sequence; }));
  EXPECT_EQ(states, lastOf(reference.states_, updates_after));
  EXPECT_EQ(pair.poses_, reference.poses_);
  EXPECT_EQ(pair.fusion_report_.samples_rejected, 0u);
  EXPECT_GT(pair.corrections_.size(), corrections_before);
}

// GIVEN a fusion restored from a checkpoint
// WHEN the SINS's next update is far beyond it (the fusion was away longer than the history)
// THEN it takes none of that run's updates, publishing no pose, and says why.
TEST(CheckpointTest, AFusionWhoseCheckpointTheSinsHasLeftFarBehindTakesNoneOfItsUpdates) {
  const Pair& reference = uninterrupted();
  const CraneRun& run = simulatedRun();
  const Checkpoint& checkpoint = reference.fusion_checkpoints_[20];
  Report report;
  std::size_t poses = 0;
  FusionNode fusion({kCrane, run.config, 10.0, kFingerprint}, run.map, report,
                    {[](const monorail_NavCorrection&) {},
                     [&](const monorail_FusedPose&) { ++poses; }, [](const monorail_RailFix&) {}});
  ASSERT_TRUE(fusion.restore(checkpoint));
  for (std::size_t i = 0; i < reference.states_.size(); ++i) {
    if (reference.state_sequences_[i] <= checkpoint.sequence + 1000) continue;
    fusion.onState(*dds::decode<monorail_NavState>(reference.states_[i]).value());
  }
  EXPECT_EQ(poses, 0u);
  EXPECT_NE(report.lastError().find("an update of a run whose alignment was not seen"),
            std::string::npos)
      << report.lastError();
  EXPECT_GT(report.samples_rejected, 100u);
}

TEST(CheckpointTest, AStateOfAnotherCraneConfigurationOrKindIsRefusedSayingWhich) {
  const Pair& reference = uninterrupted();
  const CraneRun& run = simulatedRun();
  Checkpoint checkpoint = reference.sins_checkpoints_[10];
  Report report;
  SinsNode sins({"crane-4", run.config, 20, kFingerprint}, run.map, report, {}, {});
  auto refused = sins.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "of crane 'crane-3', not 'crane-4'");
  SinsNode other_config({kCrane, run.config, 20, kFingerprint + 1}, run.map, report, {}, {});
  refused = other_config.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("of another configuration or survey"), std::string::npos);
  FusionNode fusion({kCrane, run.config, 10.0, kFingerprint}, run.map, report, {});
  refused = fusion.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "a SINS checkpoint, not a fusion one");
}

TEST(CheckpointTest, CutDamagedOrForeignBytesAreRefusedSayingWhy) {
  const std::vector<std::uint8_t> good = encodeCheckpoint(uninterrupted().fusion_checkpoints_[5]);
  ASSERT_TRUE(decodeCheckpoint(good));
  std::vector<std::uint8_t> cut(good.begin(), good.end() - 100);
  EXPECT_EQ(decodeCheckpoint(cut).error().message, "damaged: its CRC-32 does not match its bytes");
  std::vector<std::uint8_t> flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_EQ(decodeCheckpoint(flipped).error().message,
            "damaged: its CRC-32 does not match its bytes");
  EXPECT_EQ(decodeCheckpoint({'{', '"', 'a', '"', '}'}).error().message,
            "not a checkpoint (no MRCK at its start)");
  EXPECT_EQ(decodeCheckpoint({}).error().message, "not a checkpoint (no MRCK at its start)");
}

// A checkpoint whose envelope is sound but whose state is of another layout (a build whose
// state changed without its format): refused, and the node goes on from where it was.
TEST(CheckpointTest, AStateThatDoesNotReadIsRefusedWholeAndTheNodeGoesOnAsItWas) {
  const CraneRun& run = simulatedRun();
  Checkpoint checkpoint = uninterrupted().sins_checkpoints_[10];
  checkpoint.state.resize(checkpoint.state.size() / 2);
  Pair pair(run);
  auto refused = pair.sins_.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("the SINS's state does not read: the state ends early"),
            std::string::npos)
      << refused.error().message;
  checkpoint = uninterrupted().sins_checkpoints_[10];
  checkpoint.state.push_back(0);
  refused = pair.sins_.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "the SINS's state does not read: bytes left over");
  pair.feedAll(run);
  EXPECT_EQ(pair.states_, uninterrupted().states_);
}

// The fingerprint tells another survey; were it to miss one, the state's own checks refuse a
// pass detector with another number of tags, which would index past its arrays.
TEST(CheckpointTest, AStateImpossibleForItsNodeIsRefusedSayingWhat) {
  const CraneRun& run = simulatedRun();
  const Checkpoint& checkpoint = uninterrupted().fusion_checkpoints_[10];
  const navigation::TrackMap untagged =
      navigation::TrackMap::build(
          {{0.0, run.map.position(0.0, 0.0, 0.0)}, {500.0, run.map.position(500.0, 0.0, 0.0)}}, {})
          .value();
  Report report;
  FusionNode fusion({kCrane, run.config, 10.0, kFingerprint}, untagged, report, {});
  auto refused = fusion.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find(
                "an impossible state: the pass detector's tags, of another survey"),
            std::string::npos)
      << refused.error().message;
}

// The SINS's run id is its first sample's time, held unsigned: one of 2^63 overflowed the
// alignment's progress (found by fuzzing the checkpoint file).
TEST(CheckpointTest, ASinsRunIdBeyondAnySensorTimeIsRefused) {
  const CraneRun& run = simulatedRun();
  Checkpoint checkpoint = uninterrupted().sins_checkpoints_[10];
  // The state holds the run id and then the update's number, each a little-endian u64.
  std::vector<std::uint8_t> pattern;
  for (const std::uint64_t value : {checkpoint.run_id, checkpoint.sequence}) {
    for (int i = 0; i < 8; ++i) pattern.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
  auto at = std::search(checkpoint.state.begin(), checkpoint.state.end(), pattern.begin(),
                        pattern.end());
  ASSERT_NE(at, checkpoint.state.end());
  std::fill(at, at + 7, 0);
  *(at + 7) = 0x80;  // 2^63
  Report report;
  SinsNode sins({kCrane, run.config, 20, kFingerprint}, run.map, report, {}, {});
  auto refused = sins.restore(checkpoint);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("the SINS's run, an id beyond any sensor time"),
            std::string::npos)
      << refused.error().message;
}

TEST(StateArchiveTest, AContainerClaimingMoreElementsThanBytesLeftStopsTheReader) {
  std::vector<std::uint8_t> bytes;
  navigation::StateWriter writer(bytes);
  std::uint64_t claimed = 1'000'000'000'000;
  writer.integer(claimed);
  std::vector<double> values;
  navigation::StateReader reader(bytes.data(), bytes.size());
  reader(values);
  EXPECT_FALSE(reader.ok());
  EXPECT_TRUE(values.empty());
  EXPECT_EQ(reader.error(), "a container claims 1000000000000 elements with 0 bytes left (byte 8)");
}

// Every signed 64-bit value of a state is a time in ns: one beyond +-2^61 ns would overflow
// the difference with another (found by fuzzing the checkpoint file).
TEST(StateArchiveTest, ATimeBeyondSeventyThreeYearsStopsTheReader) {
  std::vector<std::uint8_t> bytes;
  navigation::StateWriter writer(bytes);
  std::int64_t far = std::numeric_limits<std::int64_t>::min() + 199;
  writer(far);
  std::int64_t read = 1;
  navigation::StateReader reader(bytes.data(), bytes.size());
  reader(read);
  EXPECT_FALSE(reader.ok());
  EXPECT_EQ(read, 0);
  EXPECT_EQ(reader.error(), "a time of -9223372036854775609 ns, beyond +-2^61 ns (byte 0)");
}

TEST(StateArchiveTest, DoublesOptionalsAndMapsReadBackBitForBit) {
  std::vector<double> values{0.1, -0.0, std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::quiet_NaN()};
  std::optional<std::map<std::string, std::int64_t>> map{{{"a", -1}, {"b", 1LL << 60}}};
  Eigen::Quaterniond q(0.5, -0.5, 0.5, 0.5);
  std::vector<std::uint8_t> bytes;
  navigation::StateWriter writer(bytes);
  writer(values, map, q);
  std::vector<double> values_read;
  std::optional<std::map<std::string, std::int64_t>> map_read;
  Eigen::Quaterniond q_read;
  navigation::StateReader reader(bytes.data(), bytes.size());
  reader(values_read, map_read, q_read);
  ASSERT_TRUE(reader.finished());
  ASSERT_EQ(values_read.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(values_read[i]),
              std::bit_cast<std::uint64_t>(values[i]));
  }
  EXPECT_EQ(map_read, map);
  EXPECT_EQ(q_read.coeffs(), q.coeffs());
}

}  // namespace
}  // namespace monorail::nodes
