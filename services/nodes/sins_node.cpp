// Bad samples are counted and skipped; short gaps are bridged by holding the last sample,
// long ones start a new alignment.
#include "sins_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "monorail/adapters/dds/convert.hpp"
#include "monorail/navigation/state_archive.hpp"

namespace monorail::nodes {

SinsNode::SinsNode(const SinsNodeSettings& settings, const navigation::TrackMap& map,
                   Report& report, Publish publish, Answer answer)
    : settings_(settings),
      map_(map),
      stand_(map.position(settings.navigator.init_chainage_m, 0.0, -settings.navigator.hang_m)),
      rail_yaw_rad_(map.yaw_rad(settings.navigator.init_chainage_m)),
      report_(report),
      publish_(std::move(publish)),
      answer_(std::move(answer)) {
  restart();
}

void SinsNode::restart() {
  navigator_.emplace(settings_.navigator, stand_, rail_yaw_rad_);
  checker_ = navigation::ImuSampleChecker();
  run_id_ = 0;
  sequence_ = 0;
  corrected_through_ = 0;
  last_aligning_ns_ = 0;
  alignment_logged_ns_ = 0;
}

void SinsNode::onBatch(const monorail_ImuBatch& batch) {
  if (std::string(batch.crane_id) != settings_.crane_id) return;
  ++report_.samples_in;
  if (integratedBeforeRestore(batch)) return;
  if (!acceptSequence(batch.sequence_number)) return;
  // The device says its numbers are not measurements: they are left out, and the next good
  // sample then comes after a gap, bridged or starting a new alignment as any gap does.
  if ((batch.status_flags & monorail_IMU_STATUS_SENSOR_FAULT) != 0) {
    return report_.rejected("ImuBatch crane '" + settings_.crane_id + "' sequence " +
                            std::to_string(batch.sequence_number) +
                            ": the device reports a sensor fault, " +
                            std::to_string(batch.samples._length) + " samples left out");
  }
  auto samples = dds::fromDds(batch);
  if (!samples) return report_.rejected(samples.error().message);
  for (const navigation::ImuSample& sample : samples.value())
    onSample(sample, batch.sequence_number);
  process();
}

// A restored SINS may be sent again what its state already holds (the IMU writer's history,
// a capture's batches before the checkpoint): a number up to the checkpoint's, ending no later
// than its last sample. A restarted IMU numbers from 1 again, but its samples come later; one
// whose samples come earlier has a clock that started again (a simulation run anew), and
// continues nothing the checkpoint holds.
bool SinsNode::integratedBeforeRestore(const monorail_ImuBatch& batch) {
  if (!resuming_ || batch.samples._length == 0) return false;
  const std::int64_t first_ns = batch.samples._buffer[0].t_ns;
  const std::int64_t last_ns = batch.samples._buffer[batch.samples._length - 1].t_ns;
  if (batch.sequence_number <= batch_sequence_ && last_ns <= last_sample_.t_ns) {
    ++skipped_after_restore_;
    return true;
  }
  resuming_ = false;
  spdlog::info("went on from the checkpoint at ImuBatch sequence {}, {} batches it held skipped",
               batch.sequence_number, skipped_after_restore_);
  if (first_ns <= last_sample_.t_ns) {
    report_.error("ImuBatch crane '" + settings_.crane_id + "' sequence " +
                  std::to_string(batch.sequence_number) + ": its samples start at " +
                  std::to_string(first_ns) + " ns, before the checkpoint's last, " +
                  std::to_string(last_sample_.t_ns) +
                  " ns: the IMU's clock started again; aligning anew");
    restart();
  }
  return false;
}

/// Judges a batch's sequence number: a duplicate is skipped, a gap counted (the samples' times
/// then tell how long it was), a number below the last is a new run of the source.
bool SinsNode::acceptSequence(std::uint64_t sequence) {
  const std::string at = "ImuBatch crane '" + settings_.crane_id + "': sequence " +
                         std::to_string(sequence) + " after " + std::to_string(batch_sequence_);
  const bool first = batch_sequence_ == 0;
  const std::uint64_t last = std::exchange(batch_sequence_, sequence);
  if (first || sequence == last + 1) return true;
  if (sequence == last) {
    report_.rejected(at + ": a duplicate, skipped");
    return false;
  }
  if (sequence > last) {
    report_.samples_lost += sequence - last - 1;
    report_.rejected(at + ": " + std::to_string(sequence - last - 1) + " batches lost");
  } else {
    spdlog::warn("{}: the source started again", at);
  }
  return true;
}

void SinsNode::onSample(const navigation::ImuSample& sample, std::uint64_t sequence) {
  const auto rejection = checker_.check(sample);
  if (!rejection) return accept(sample);
  const std::string sample_at = "ImuBatch crane '" + settings_.crane_id + "' sequence " +
                                std::to_string(sequence) + " t " + std::to_string(sample.t_ns) +
                                " ns: ";
  const std::string at =
      sample_at + navigation::toString(rejection->fault) + ": " + rejection->detail;
  if (rejection->fault != navigation::ImuFault::kGap) return report_.rejected(at);
  const std::int64_t period = *checker_.samplePeriod_ns();
  // Rounded, not truncated: a device clock's stamps are slewed, so two periods may come a few
  // hundred ppm short of twice the period learnt; what is left after bridging is then within
  // half a period of one, and the sample is taken.
  const std::int64_t missing =
      std::llround((static_cast<double>(sample.t_ns) - static_cast<double>(last_sample_.t_ns)) /
                   static_cast<double>(period)) -
      1;
  if (missing > settings_.max_bridged_samples) {
    report_.error(at + ": too long to bridge, aligning anew");
    restart();
    accept(sample);
    return;
  }
  // A short gap: the crane moved on meanwhile, so the lost samples are held at the last one,
  // which keeps the compensation's uniform time base.
  report_.samples_lost += static_cast<std::uint64_t>(missing);
  for (std::int64_t i = 1; i <= missing; ++i) {
    navigation::ImuSample held = last_sample_;
    held.t_ns = last_sample_.t_ns + period;
    static_cast<void>(checker_.check(held));
    accept(held);
  }
  // Bridged, the sample is judged again, now for what the gap hid (its range, say).
  if (const auto after_gap = checker_.check(sample)) {
    return report_.rejected(sample_at + navigation::toString(after_gap->fault) + ": " +
                            after_gap->detail);
  }
  accept(sample);
}

void SinsNode::accept(const navigation::ImuSample& sample) {
  if (run_id_ == 0) run_id_ = static_cast<std::uint64_t>(sample.t_ns);
  last_sample_ = sample;
  navigator_->addImu(sample);
}

void SinsNode::process() {
  for (;;) {
    auto output = navigator_->next();
    if (!output) {
      report_.error(output.error().message);
      return restart();
    }
    if (!output.value()) break;
    ++sequence_;
    publish(*output.value());
    answer_(sequence_);
    if (clock_.due(run_id_, published_t_ns_)) takeCheckpoint(published_t_ns_);
  }
  if (!navigator_->aligned() && last_sample_.t_ns - last_aligning_ns_ >= 1'000'000'000) {
    last_aligning_ns_ = last_sample_.t_ns;
    monorail_NavState state;
    dds::toDdsAligning(settings_.crane_id, run_id_, 0, last_sample_.t_ns, state);
    publish_(state);
    logAlignment();
  }
}

// Every 10 s of sensor time, how far the alignment has come: what an operator watching the
// service's log (and deploy/run-cranes's progress) has of it, since no pose comes before.
void SinsNode::logAlignment() {
  constexpr std::int64_t kEvery_ns = 10'000'000'000;
  if (last_sample_.t_ns < alignment_logged_ns_ + kEvery_ns) return;
  alignment_logged_ns_ = last_sample_.t_ns;
  // The alignment ends once its window spans align_s (InertialNavigator::align): from the run's
  // first sample, which is its id, to the latest, and that sample's period.
  const double done_s = navigation::secondsFromNanoseconds(
      last_sample_.t_ns - static_cast<std::int64_t>(run_id_) + navigator_->samplePeriod_ns());
  const double align_s = settings_.navigator.align_s;
  spdlog::info("aligning: {:.0f} s of {:.0f} s, {:.0f} s left", done_s, align_s,
               std::max(0.0, align_s - done_s));
}

void SinsNode::publish(const navigation::InertialOutput& output) {
  monorail_NavState state;
  dds::toDds(settings_.crane_id, run_id_, sequence_, navigator_->samplePeriod_ns(), output,
             navigator_->calibration(), covariance_storage_, state);
  published_t_ns_ = state.t_ns;
  remember(sequence_, output.alignment ? output.alignment->state : output.update->state);
  publish_(state);
}

void SinsNode::takeCheckpoint(std::int64_t t_ns) {
  if (!checkpoint_) return;
  checkpoint_(checkpointOf(*this, {CheckpointKind::kSins,
                                   settings_.crane_id,
                                   settings_.fingerprint,
                                   run_id_,
                                   sequence_,
                                   t_ns,
                                   {}}));
}

navigation::Result<navigation::Success> SinsNode::restore(const Checkpoint& checkpoint) {
  Report scratch_report;
  SinsNode scratch(
      settings_, map_, scratch_report, [](const monorail_NavState&) {}, [](std::uint64_t) {});
  if (auto read = readStateInto(scratch, *this, checkpoint, CheckpointKind::kSins,
                                settings_.crane_id, settings_.fingerprint, "the SINS's");
      !read) {
    return read;
  }
  published_.clear();
  resuming_ = true;
  return navigation::Success{};
}

SinsNode::Taken SinsNode::takeCorrection(const monorail_NavCorrection& c, std::uint64_t awaited) {
  // A correction taken already comes again when a restarted fusion answers the updates from
  // its checkpoint on: it changes nothing.
  if (std::string(c.crane_id) != settings_.crane_id || c.run_id != run_id_ ||
      c.sequence_number <= corrected_through_) {
    return Taken::kIgnored;
  }
  auto correction = dds::fromDds(c);
  if (!correction) {
    report_.rejected(correction.error().message);
    return Taken::kIgnored;
  }
  navigation::ImuCalibration calibration = navigator_->calibration();
  calibration.gyro.bias = correction.value().calibration.gyro.bias;
  calibration.accel.bias = correction.value().calibration.accel.bias;
  corrected_through_ = c.sequence_number;
  if (c.sequence_number == awaited) {
    navigator_->correct(correction.value().state, calibration);
    return Taken::kAnswered;
  }
  takeLate(c.sequence_number, correction.value().state, calibration);
  return Taken::kLate;
}

/// Remembers what update `sequence` published, for a correction that comes late.
void SinsNode::remember(std::uint64_t sequence, const navigation::EarthNavState& state) {
  published_.push_back({sequence, state});
  while (published_.size() > kRemembered) published_.pop_front();
}

void SinsNode::takeLate(std::uint64_t sequence, const navigation::EarthNavState& corrected,
                        const navigation::ImuCalibration& calibration) {
  for (const auto& [published_sequence, answered] : published_) {
    if (published_sequence != sequence) continue;
    navigator_->correct(navigation::applyLateCorrection(navigator_->state(), answered, corrected),
                        calibration);
    ++late_corrections_;
    if (late_corrections_ <= 10 || late_corrections_ % 1000 == 0) {
      spdlog::warn("correction of update {} came late ({} so far): taken as a change of now",
                   sequence, late_corrections_);
    }
    return;
  }
  report_.rejected("NavCorrection of update " + std::to_string(sequence) +
                   " came too late to be taken");
}

}  // namespace monorail::nodes
