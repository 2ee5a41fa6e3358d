// monorail-sins: ImuBatch in, NavState out. Aligns while the crane stands, then runs the
// compensated strapdown; after each update it waits for the fusion's NavCorrection of that
// update (when a fusion is there) and takes it before the next, so the distributed navigation
// computes what the offline one does. Bad samples are counted and skipped; short gaps are
// bridged by holding the last sample, long ones start a new alignment.
#include <cmath>
#include <cstdio>
#include <deque>
#include <utility>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/core/imu_sample_checker.hpp"
#include "monorail/core/inertial_navigator.hpp"

namespace monorail {
namespace {

struct SinsSettings {
  service::ServiceSettings service;
  service::NavigationSettings navigation;
  double correction_timeout_s = 5.0;
  int max_bridged_samples = 20;
};

core::Result<SinsSettings> readSettings(const service::Startup& startup) {
  SinsSettings settings;
  settings.service = startup.settings();
  auto nav = service::readNavigationSettings(startup.config());
  if (!nav) return nav.error();
  settings.navigation = nav.value();
  service::Section s = startup.config().section("sins");
  settings.correction_timeout_s = s.number("correction_timeout_s", 5.0, 0.001, 60.0);
  settings.max_bridged_samples = static_cast<int>(s.integer("max_bridged_samples", 20, 0, 1000));
  if (auto done = s.finish(); !done) return done.error();
  return settings;
}

class Sins {
 public:
  /// Aligns where the configuration says the crane stands, heading along the rail there.
  Sins(const SinsSettings& settings, const core::TrackMap& map, dds::Participant& participant)
      : settings_(settings),
        stand_(map.position(settings.navigation.navigator.init_chainage_m, 0.0,
                            -settings.navigation.navigator.hang_m)),
        rail_yaw_rad_(map.yaw_rad(settings.navigation.navigator.init_chainage_m)),
        imu_topic_(participant),
        state_topic_(participant),
        correction_topic_(participant),
        imu_(participant, imu_topic_, settings_.service.crane_id),
        states_(participant, state_topic_, settings_.service.crane_id),
        corrections_(participant, correction_topic_, settings_.service.crane_id),
        correction_wait_(participant),
        status_(participant, "monorail-sins", settings.service.crane_id) {
    correction_wait_.attach(corrections_.handle());
    restart();
  }

  dds_entity_t imuReader() const { return imu_.handle(); }
  service::Status& status() { return status_; }

  void onWake() {
    imu_.updateStatus(status_.wire);
    imu_.takeAll([&](const monorail_ImuBatch& batch, const dds_sample_info_t& info) {
      if (info.valid_data) onBatch(batch);
    });
  }

 private:
  void restart() {
    navigator_.emplace(settings_.navigation.navigator, stand_, rail_yaw_rad_);
    checker_ = core::ImuSampleChecker();
    run_id_ = 0;
    sequence_ = 0;
    last_aligning_ns_ = 0;
    fusion_answers_ = true;
  }

  void onBatch(const monorail_ImuBatch& batch) {
    if (std::string(batch.crane_id) != settings_.service.crane_id) return;
    ++status_.samples_in;
    if (!acceptSequence(batch.sequence_number)) return;
    auto samples = dds::fromDds(batch);
    if (!samples) return status_.rejected(samples.error().message);
    for (const core::ImuSample& sample : samples.value()) onSample(sample, batch.sequence_number);
    process();
  }

  /// Judges a batch's sequence number: a duplicate is skipped, a gap counted (the samples'
  /// times then tell how long it was), a number below the last is a new run of the source.
  bool acceptSequence(std::uint64_t sequence) {
    const std::string at = "ImuBatch crane '" + settings_.service.crane_id + "': sequence " +
                           std::to_string(sequence) + " after " + std::to_string(batch_sequence_);
    const bool first = batch_sequence_ == 0;
    const std::uint64_t last = std::exchange(batch_sequence_, sequence);
    if (first || sequence == last + 1) return true;
    if (sequence == last) {
      status_.rejected(at + ": a duplicate, skipped");
      return false;
    }
    if (sequence > last) {
      status_.samples_lost += sequence - last - 1;
      status_.rejected(at + ": " + std::to_string(sequence - last - 1) + " batches lost");
    } else {
      spdlog::warn("{}: the source started again", at);
    }
    return true;
  }

  void onSample(const core::ImuSample& sample, std::uint64_t sequence) {
    const auto rejection = checker_.check(sample);
    if (!rejection) return accept(sample);
    const std::string sample_at = "ImuBatch crane '" + settings_.service.crane_id + "' sequence " +
                                  std::to_string(sequence) + " t " + std::to_string(sample.t_ns) +
                                  " ns: ";
    const std::string at = sample_at + core::toString(rejection->fault) + ": " + rejection->detail;
    if (rejection->fault != core::ImuFault::kGap) return status_.rejected(at);
    const std::int64_t period = *checker_.samplePeriod_ns();
    const std::int64_t missing = (sample.t_ns - last_sample_.t_ns) / period - 1;
    if (missing > settings_.max_bridged_samples) {
      status_.error(at + ": too long to bridge, aligning anew");
      restart();
      accept(sample);
      return;
    }
    // A short gap: the crane moved on meanwhile, so the lost samples are held at the last
    // one, which keeps the compensation's uniform time base.
    status_.samples_lost += static_cast<std::uint64_t>(missing);
    for (std::int64_t i = 1; i <= missing; ++i) {
      core::ImuSample held = last_sample_;
      held.t_ns = last_sample_.t_ns + period;
      static_cast<void>(checker_.check(held));
      accept(held);
    }
    // Bridged, the sample is judged again, now for what the gap hid (its range, say).
    if (const auto after_gap = checker_.check(sample)) {
      return status_.rejected(sample_at + core::toString(after_gap->fault) + ": " +
                              after_gap->detail);
    }
    accept(sample);
  }

  void accept(const core::ImuSample& sample) {
    if (run_id_ == 0) run_id_ = static_cast<std::uint64_t>(sample.t_ns);
    last_sample_ = sample;
    navigator_->addImu(sample);
  }

  void process() {
    for (;;) {
      auto output = navigator_->next();
      if (!output) {
        status_.error(output.error().message);
        return restart();
      }
      if (!output.value()) break;
      ++sequence_;
      publish(*output.value());
      answer(sequence_);
    }
    if (!navigator_->aligned() && last_sample_.t_ns - last_aligning_ns_ >= 1'000'000'000) {
      last_aligning_ns_ = last_sample_.t_ns;
      monorail_NavState state;
      dds::toDdsAligning(settings_.service.crane_id, run_id_, 0, last_sample_.t_ns, state);
      status_.send(states_, state);
    }
  }

  void publish(const core::InertialOutput& output) {
    monorail_NavState state;
    dds::toDds(settings_.service.crane_id, run_id_, sequence_, navigator_->samplePeriod_ns(),
               output, navigator_->calibration(), covariance_storage_, state);
    remember(sequence_, output.alignment ? output.alignment->state : output.update->state);
    status_.send(states_, state);
  }

  /// Waits for the correction of update `sequence` while a fusion is matched and alive; after
  /// one that did not come in time, goes on uncorrected until the fusion answers again. A
  /// correction that comes late is taken as a change of the state now (applyLateCorrection).
  void answer(std::uint64_t sequence) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(settings_.correction_timeout_s);
    for (;;) {
      corrections_.updateStatus(correction_status_);
      bool answered = false;
      corrections_.takeAll([&](const monorail_NavCorrection& c, const dds_sample_info_t& info) {
        if (!info.valid_data || std::string(c.crane_id) != settings_.service.crane_id ||
            c.run_id != run_id_) {
          return;
        }
        fusion_answers_ = true;
        auto correction = dds::fromDds(c);
        if (!correction) return status_.rejected(correction.error().message);
        core::ImuCalibration calibration = navigator_->calibration();
        calibration.gyro.bias = correction.value().calibration.gyro.bias;
        calibration.accel.bias = correction.value().calibration.accel.bias;
        if (c.sequence_number == sequence) {
          navigator_->correct(correction.value().state, calibration);
          answered = true;
        } else {
          takeLate(c.sequence_number, correction.value().state, calibration);
        }
      });
      const bool fusion_there =
          correction_status_.matched_endpoints > 0 && correction_status_.alive_writers > 0;
      if (answered || !fusion_answers_ || !fusion_there) return;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) {
        status_.error("no NavCorrection for update " + std::to_string(sequence) + " within " +
                      std::to_string(settings_.correction_timeout_s) +
                      " s: going on uncorrected until the fusion answers");
        fusion_answers_ = false;
        return;
      }
      correction_wait_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    }
  }

  /// Remembers what update `sequence` published, for a correction that comes late.
  void remember(std::uint64_t sequence, const core::EarthNavState& state) {
    published_.push_back({sequence, state});
    while (published_.size() > kRemembered) published_.pop_front();
  }

  void takeLate(std::uint64_t sequence, const core::EarthNavState& corrected,
                const core::ImuCalibration& calibration) {
    for (const auto& [published_sequence, answered] : published_) {
      if (published_sequence != sequence) continue;
      navigator_->correct(core::applyLateCorrection(navigator_->state(), answered, corrected),
                          calibration);
      ++late_corrections_;
      if (late_corrections_ <= 10 || late_corrections_ % 1000 == 0) {
        spdlog::warn("correction of update {} came late ({} so far): taken as a change of now",
                     sequence, late_corrections_);
      }
      return;
    }
    status_.rejected("NavCorrection of update " + std::to_string(sequence) +
                     " came too late to be taken");
  }

  static constexpr std::size_t kRemembered = 4096;  ///< updates: tens of seconds

  SinsSettings settings_;
  core::Geodetic stand_;
  double rail_yaw_rad_;
  dds::Topic<monorail_ImuBatch> imu_topic_;
  dds::Topic<monorail_NavState> state_topic_;
  dds::Topic<monorail_NavCorrection> correction_topic_;
  dds::Reader<monorail_ImuBatch> imu_;
  dds::Writer<monorail_NavState> states_;
  dds::Reader<monorail_NavCorrection> corrections_;
  dds::WaitSet correction_wait_;
  service::Status status_;
  std::optional<core::InertialNavigator> navigator_;
  core::ImuSampleChecker checker_;
  core::ImuSample last_sample_;
  std::vector<double> covariance_storage_;
  std::deque<std::pair<std::uint64_t, core::EarthNavState>> published_;
  std::uint64_t late_corrections_ = 0;
  std::uint64_t run_id_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t batch_sequence_ = 0;
  std::int64_t last_aligning_ns_ = 0;
  dds::StatusCounts correction_status_;  ///< of the corrections reader: is a fusion there
  bool fusion_answers_ = true;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-sins", "the compensated strapdown of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto settings = readSettings(startup);
  if (!settings) return startup.fail(settings.error().message);
  auto map = service::loadMap(settings.value().navigation);
  if (!map) return startup.fail(map.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    Sins sins(settings.value(), map.value(), participant);
    dds::WaitSet waitset(participant);
    waitset.attach(sins.imuReader());
    startup.signals().notify(waitset);
    service::runLoop(waitset, sins.status(), [&](const auto&) { sins.onWake(); });
  });
}
