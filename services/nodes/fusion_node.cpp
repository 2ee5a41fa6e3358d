#include "fusion_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "monorail/adapters/dds/convert.hpp"
#include "monorail/navigation/state_archive.hpp"

namespace monorail::nodes {

FusionNode::FusionNode(const FusionNodeSettings& settings, const navigation::TrackMap& map,
                       Report& report, FusionOutputs outputs)
    : settings_(settings),
      map_(map),
      fusion_(map, settings.navigator),
      report_(report),
      outputs_(std::move(outputs)) {}

void FusionNode::onRead(const monorail_RfidRead& read) {
  if (std::string(read.crane_id) != settings_.crane_id) return;
  ++report_.samples_in;
  auto converted = dds::fromDds(read);
  if (!converted) return report_.rejected(converted.error().message);
  // A crane has a reader or two: the numbers of more than 16 are not followed, so that a
  // stream of made-up reader ids cannot grow the map.
  constexpr std::size_t kFollowedReaders = 16;
  auto reader = reads_.find(read.reader_id);
  if (reader == reads_.end() && reads_.size() < kFollowedReaders) {
    reader = reads_.emplace(read.reader_id, SourceMark{}).first;
  }
  if (reader != reads_.end()) {
    if (reader->second.repeats(read.sequence_number, read.t_ns)) return;
    followSequence("RfidRead", read.sequence_number, read.t_ns, reader->second);
  }
  fusion_.addRead(converted.value());
}

void FusionNode::onDrive(const monorail_DriveState& drive) {
  if (std::string(drive.crane_id) != settings_.crane_id) return;
  ++report_.samples_in;
  auto converted = dds::fromDds(drive);
  if (!converted) return report_.rejected(converted.error().message);
  if (drive_.repeats(drive.sequence_number, drive.t_ns)) return;
  followSequence("DriveState", drive.sequence_number, drive.t_ns, drive_);
  fusion_.addDrive(converted.value());
}

// Reads and drive states are taken whenever they come, so a number below the last is a new run
// of the source (or a repeat), not an error; only a skipped number means samples never came.
// Followed after the sample passed its checks: a garbage number counts nothing.
void FusionNode::followSequence(const char* topic, std::uint64_t sequence, std::int64_t t_ns,
                                SourceMark& last) {
  if (last.sequence != 0 && sequence > last.sequence + 1) {
    report_.lost(sequence - last.sequence - 1,
                 std::string(topic) + " crane '" + settings_.crane_id + "': sequence " +
                     std::to_string(sequence) + " after " + std::to_string(last.sequence));
  }
  last = {sequence, t_ns};
}

void FusionNode::onState(const monorail_NavState& state) {
  if (std::string(state.crane_id) != settings_.crane_id) return;
  ++report_.samples_in;
  if (state.mode == monorail_NAV_ALIGNING) return;
  if (resuming_ && !continuesCheckpoint(state)) return;
  auto output = dds::fromDds(state);
  if (!output) return report_.rejected(output.error().message);
  if (output.value().alignment) return start(state, *output.value().alignment);
  if (state.run_id != run_id_ || !fusion_.started()) {
    return report_.rejected("NavState crane '" + settings_.crane_id + "' run " +
                            std::to_string(state.run_id) + " sequence " +
                            std::to_string(state.sequence_number) +
                            ": an update of a run whose alignment was not seen");
  }
  if (state.sequence_number <= sequence_ && answerAgain(state)) return;
  if (state.sequence_number != sequence_ + 1) {
    report_.samples_lost +=
        state.sequence_number > sequence_ + 1 ? state.sequence_number - sequence_ - 1 : 0;
    report_.rejected("NavState crane '" + settings_.crane_id + "': sequence " +
                     std::to_string(state.sequence_number) + " after " + std::to_string(sequence_));
    if (state.sequence_number <= sequence_) return;
  }
  sequence_ = state.sequence_number;
  send(fusion_.update(*output.value().update));
  publishPose(state);
  publishFixes();
  noteOdometer();
  if (clock_.due(run_id_, state.t_ns)) takeCheckpoint(state.t_ns);
}

// The SINS restarted from a checkpoint before this fusion's last update computes the same
// updates again, bit for bit: they get the corrections they got before, and the fusion's
// state, which is past them, is left alone.
bool FusionNode::answerAgain(const monorail_NavState& state) {
  for (const monorail_NavCorrection& sent : sent_) {
    if (sent.sequence_number != state.sequence_number) continue;
    if (sent.t_ns != state.t_ns) return false;
    outputs_.correction(sent);
    return true;
  }
  return false;
}

// Taken up, a checkpoint is handed the SINS's writer's history: the updates it holds already
// are skipped. The SINS goes on from the update after it, or a few later (its checkpoint file
// may be one newer than the fusion's), taken as any short gap. Else the crane went on unseen,
// further than the state can tell: the SINS's updates are not taken until it aligns anew,
// which starts the fusion again from the checkpoint's solution, widened.
bool FusionNode::continuesCheckpoint(const monorail_NavState& state) {
  const bool same_run = state.run_id == run_id_;
  if (same_run && state.sequence_number <= sequence_) return false;
  resuming_ = false;
  if (same_run && state.sequence_number <= sequence_ + kGapAfterCheckpoint) return true;
  report_.error("NavState run " + std::to_string(state.run_id) + " update " +
                std::to_string(state.sequence_number) + " does not continue the checkpoint (run " +
                std::to_string(run_id_) + " update " + std::to_string(sequence_) +
                "): waiting for the SINS to align anew");
  run_id_ = 0;
  return true;
}

void FusionNode::takeCheckpoint(std::int64_t t_ns) {
  if (!checkpoint_) return;
  checkpoint_(checkpointOf(*this, {CheckpointKind::kFusion,
                                   settings_.crane_id,
                                   settings_.fingerprint,
                                   run_id_,
                                   sequence_,
                                   t_ns,
                                   {}}));
}

navigation::Result<navigation::Success> FusionNode::restore(const Checkpoint& checkpoint) {
  Report scratch_report;
  FusionNode scratch(settings_, map_, scratch_report, {});
  if (auto read = readStateInto(scratch, *this, checkpoint, CheckpointKind::kFusion,
                                settings_.crane_id, settings_.fingerprint, "the fusion's");
      !read) {
    return read;
  }
  sent_.clear();
  resuming_ = true;
  report_.degraded = navigation::excluded(odometer_);
  return navigation::Success{};
}

void FusionNode::noteOdometer() {
  for (const std::string& error : fusion_.takeDriveErrors()) report_.rejected(error);
  const navigation::OdometerStatus now = fusion_.latest().odometer;
  if (now == odometer_) return;
  const bool was_excluded = navigation::excluded(odometer_);
  odometer_ = now;
  report_.degraded = navigation::excluded(now);
  if (report_.degraded && !was_excluded) {
    report_.error("odometer excluded (" + std::string(navigation::toString(now)) +
                  "): IMU and tags alone");
  } else if (was_excluded && !report_.degraded) {
    spdlog::info("odometer agrees with the IMU again: fused");
  }
}

void FusionNode::start(const monorail_NavState& state,
                       const navigation::AlignmentResult& alignment) {
  const navigation::TrackNavigatorConfig& config = settings_.navigator;
  // The first alignment stands where the configuration says; a later one (the SINS started
  // again) where the last solution was, widened by how far the crane may have moved unseen in
  // between: braking to a stand from cruise takes it some metres on.
  const bool again = fusion_.started();
  const double chainage = again ? fusion_.latest().chainage_m : config.init_chainage_m;
  const double sigma = again
                           ? std::max(fusion_.latest().sigma_chainage_m, settings_.restart_sigma_m)
                           : config.init_chainage_sigma_m;
  run_id_ = state.run_id;
  sequence_ = state.sequence_number;
  forgetSourcesAhead(state.t_ns);
  spdlog::info("run {}: aligned; starting at chainage {:.3f} m, sigma {:.3f} m", run_id_, chainage,
               sigma);
  sent_.clear();
  send(fusion_.start(alignment, chainage, sigma));
  publishPose(state);
  if (clock_.due(run_id_, state.t_ns)) takeCheckpoint(state.t_ns);
}

// A source last heard of later than a new alignment has a clock that started again (a
// simulation run anew): its numbers and times start afresh too, and are no repeats.
void FusionNode::forgetSourcesAhead(std::int64_t t_ns) {
  std::erase_if(reads_, [&](const auto& reader) { return reader.second.t_ns > t_ns; });
  if (drive_.t_ns > t_ns) drive_ = SourceMark{};
}

void FusionNode::send(const navigation::NavigationCorrection& correction) {
  monorail_NavCorrection sample;
  dds::toDds(settings_.crane_id, run_id_, sequence_, correction, sample);
  sent_.push_back(sample);
  if (sent_.size() > kSentKept) sent_.pop_front();
  outputs_.correction(sample);
}

void FusionNode::publishPose(const monorail_NavState& state) {
  monorail_FusedPose pose;
  dds::toDds(settings_.crane_id, fusion_.latest(),
             {state.run_id, state.sequence_number, state.input_t_ns}, pose);
  outputs_.pose(pose);
}

void FusionNode::publishFixes() {
  for (const navigation::FixRecord& record : fusion_.takeFixRecords()) {
    monorail_RailFix fix;
    dds::toDds(settings_.crane_id, record, fix);
    spdlog::info("tag {}: innovation {:+.3f} m, NIS {:.2f}, {}", record.fix.epc,
                 record.record.innovation(0), record.record.normalised_innovation_squared,
                 record.record.accepted ? "accepted" : "rejected");
    outputs_.fix(fix);
  }
  for (const navigation::RfidEvent& event : fusion_.takeRfidEvents()) {
    monorail_RailFix fix;
    dds::toDds(settings_.crane_id, event, fix);
    spdlog::warn("tag {}: {}", event.epc,
                 event.kind == navigation::RfidEvent::Kind::kMissedTag ? "missed" : "unknown");
    outputs_.fix(fix);
  }
}

}  // namespace monorail::nodes
