#pragma once
// The track-constrained fusion of one crane, without its DDS: NavState, RfidRead and DriveState in;
// NavCorrection, FusedPose and RailFix out. monorail-rfid-fusion hosts it on DDS;
// reprocessing feeds it a SinsNode's states and a capture's reads.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>

#include "checkpoint.hpp"
#include "monorail.h"
#include "monorail/navigation/track_fusion.hpp"
#include "report.hpp"

namespace monorail::nodes {

struct FusionNodeSettings {
  std::string crane_id;
  navigation::TrackNavigatorConfig navigator;
  double restart_sigma_m = 10.0;  ///< the chainage sigma when the SINS aligns anew, m
  std::uint64_t fingerprint = 0;  ///< of the configuration and survey, for checkpoints
};

struct FusionOutputs {
  std::function<void(const monorail_NavCorrection&)> correction;
  std::function<void(const monorail_FusedPose&)> pose;
  std::function<void(const monorail_RailFix&)> fix;
};

class FusionNode {
 public:
  FusionNode(const FusionNodeSettings& settings, const navigation::TrackMap& map, Report& report,
             FusionOutputs outputs);
  /// Reads are taken at the first update at or after their time, whenever they arrive.
  void onRead(const monorail_RfidRead& read);
  /// Crane control's drive, taken as reads are.
  void onDrive(const monorail_DriveState& drive);
  /// Each state of an update is answered at once with its correction. A new run (the SINS
  /// aligned anew) starts the fusion again where its last solution was.
  void onState(const monorail_NavState& state);

  /// Called with a checkpoint after each update that CheckpointClock names.
  void onCheckpoint(std::function<void(const Checkpoint&)> sink) { checkpoint_ = std::move(sink); }
  /// Takes up the state of a checkpoint of this crane and configuration; the SINS's updates
  /// after it, and reads and drive states not yet seen, continue it. Refused whole, with the
  /// reason, when it does not fit or does not read.
  navigation::Result<navigation::Success> restore(const Checkpoint& checkpoint);

  /// The state a checkpoint holds. Not in it: the corrections kept for a restarted SINS.
  template <typename Archive>
  void archive(Archive& a) {
    a(fusion_, run_id_, sequence_, reads_, drive_, odometer_, clock_);
  }

 private:
  /// The last sample of a source: its number and time.
  struct SourceMark {
    std::uint64_t sequence = 0;
    std::int64_t t_ns = 0;
    /// A sample seen already, sent again (a writer's history to a restarted fusion): numbered
    /// and timed no later than the last. A restarted source numbers from 1, but later.
    bool repeats(std::uint64_t sequence_number, std::int64_t time_ns) const {
      return this->sequence != 0 && sequence_number <= this->sequence && time_ns <= t_ns;
    }
    template <typename Archive>
    void archive(Archive& a) {
      a(sequence, t_ns);
    }
  };
  /// Answers an update answered before with the correction sent then; false when it is not
  /// one kept.
  bool answerAgain(const monorail_NavState& state);
  bool continuesCheckpoint(const monorail_NavState& state);
  void forgetSourcesAhead(std::int64_t t_ns);
  void takeCheckpoint(std::int64_t t_ns);
  void start(const monorail_NavState& state, const navigation::AlignmentResult& alignment);
  void send(const navigation::NavigationCorrection& correction);
  void publishPose(const monorail_NavState& state);
  void publishFixes();
  /// Logs and reports a change of what the fusion makes of the odometer.
  void noteOdometer();
  /// Counts the numbers a source skipped as samples lost.
  void followSequence(const char* topic, std::uint64_t sequence, std::int64_t t_ns,
                      SourceMark& last);

  /// Corrections kept for a SINS restarted from its checkpoint: 20 s at 100 Hz, twenty times
  /// the checkpoints' interval.
  static constexpr std::size_t kSentKept = 2048;
  /// Updates the SINS may be ahead of a restored fusion's checkpoint and go on: a second's at
  /// 200 Hz, for files written a checkpoint apart.
  static constexpr std::uint64_t kGapAfterCheckpoint = 256;

  FusionNodeSettings settings_;
  const navigation::TrackMap& map_;
  navigation::TrackFusion fusion_;
  Report& report_;
  FusionOutputs outputs_;
  std::uint64_t run_id_ = 0;
  std::uint64_t sequence_ = 0;
  std::map<std::int32_t, SourceMark> reads_;  ///< by reader: each numbers its own
  SourceMark drive_;
  navigation::OdometerStatus odometer_ = navigation::OdometerStatus::kAbsent;
  CheckpointClock clock_;
  std::function<void(const Checkpoint&)> checkpoint_;
  std::deque<monorail_NavCorrection> sent_;  ///< for a SINS restarted from an earlier checkpoint
  bool resuming_ = false;  ///< restored, and no update after the checkpoint's seen yet
};

}  // namespace monorail::nodes
