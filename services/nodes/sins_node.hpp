#pragma once
// The SINS of one crane, without its DDS: ImuBatch in, NavState out, each update corrected by
// the fusion's NavCorrection before the next. monorail-sins hosts it on DDS; reprocessing
// feeds it a capture's batches and answers it from a FusionNode directly.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "monorail.h"
#include "monorail/navigation/imu_sample_checker.hpp"
#include "monorail/navigation/inertial_navigator.hpp"
#include "monorail/navigation/track_map.hpp"
#include "report.hpp"

namespace monorail::nodes {

struct SinsNodeSettings {
  std::string crane_id;
  navigation::TrackNavigatorConfig navigator;
  int max_bridged_samples = 20;   ///< a longer gap starts a new alignment
  std::uint64_t fingerprint = 0;  ///< of the configuration and survey, for checkpoints
};

class SinsNode {
 public:
  using Publish = std::function<void(const monorail_NavState&)>;
  /// Called after each update is published, with its sequence: the host takes the fusion's
  /// correction of it (takeCorrection) before it returns, when the fusion answers.
  using Answer = std::function<void(std::uint64_t sequence)>;

  /// Aligns where the configuration says the crane stands, heading along the rail there.
  SinsNode(const SinsNodeSettings& settings, const navigation::TrackMap& map, Report& report,
           Publish publish, Answer answer);

  void onBatch(const monorail_ImuBatch& batch);

  enum class Taken { kAnswered, kLate, kIgnored };
  /// A correction: of update `awaited` (answered), of an earlier one (taken as a change of the
  /// state now), or of another crane or run (ignored).
  Taken takeCorrection(const monorail_NavCorrection& correction, std::uint64_t awaited);

  /// Changes each time the SINS starts or aligns anew.
  std::uint64_t runId() const { return run_id_; }
  /// Whether a fusion corrected this run (also before the checkpoint taken up).
  bool fusionCorrected() const { return corrected_through_ > 0; }

  /// Called with a checkpoint after the correction of each update that CheckpointClock names,
  /// while navigating.
  void onCheckpoint(std::function<void(const Checkpoint&)> sink) { checkpoint_ = std::move(sink); }
  /// Takes up the state of a checkpoint of this crane and configuration: the batches it
  /// integrated, when they come again (a writer's history), are then skipped, and the SINS
  /// goes on from the next one as if it had never stopped. Refused whole, with the reason,
  /// when it does not fit or does not read.
  navigation::Result<navigation::Success> restore(const Checkpoint& checkpoint);

  /// The state a checkpoint holds. Not in it: the updates remembered for corrections that come
  /// late (a correction of an update before the checkpoint is refused as too late).
  template <typename Archive>
  void archive(Archive& a) {
    a(*navigator_, checker_, last_sample_, late_corrections_, run_id_, sequence_, batch_sequence_,
      corrected_through_, last_aligning_ns_, alignment_logged_ns_, clock_);
    a.require(!checker_.lastTime_ns() ||
                  (*checker_.lastTime_ns() == last_sample_.t_ns &&
                   (!navigator_->aligned() ||
                    navigation::timesWithin(navigator_->state().t_ns, last_sample_.t_ns,
                                            navigation::kStateSpan_ns))),
              "the SINS's last sample, far from its state");
    // The run's id is its first sample's time, unsigned: a time as any other.
    a.require(run_id_ <= static_cast<std::uint64_t>(navigation::kLatestStateTime_ns),
              "the SINS's run, an id beyond any sensor time");
  }

 private:
  /// Whether a batch is one the state restored already integrated, sent again.
  bool integratedBeforeRestore(const monorail_ImuBatch& batch);
  void takeCheckpoint(std::int64_t t_ns);
  void restart();
  bool acceptSequence(std::uint64_t sequence);
  void onSample(const navigation::ImuSample& sample, std::uint64_t sequence);
  void accept(const navigation::ImuSample& sample);
  void process();
  void logAlignment();
  void publish(const navigation::InertialOutput& output);
  void remember(std::uint64_t sequence, const navigation::EarthNavState& state);
  void takeLate(std::uint64_t sequence, const navigation::EarthNavState& corrected,
                const navigation::ImuCalibration& calibration);

  static constexpr std::size_t kRemembered = 4096;  ///< updates: tens of seconds

  SinsNodeSettings settings_;
  const navigation::TrackMap& map_;
  navigation::Geodetic stand_;
  double rail_yaw_rad_;
  Report& report_;
  Publish publish_;
  Answer answer_;
  std::optional<navigation::InertialNavigator> navigator_;
  navigation::ImuSampleChecker checker_;
  navigation::ImuSample last_sample_;
  std::vector<double> covariance_storage_;
  std::deque<std::pair<std::uint64_t, navigation::EarthNavState>> published_;
  std::uint64_t late_corrections_ = 0;
  std::uint64_t run_id_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t batch_sequence_ = 0;
  std::uint64_t corrected_through_ = 0;  ///< the last update whose correction was taken
  std::int64_t published_t_ns_ = 0;      ///< of the last update published
  CheckpointClock clock_;
  std::function<void(const Checkpoint&)> checkpoint_;
  bool resuming_ = false;  ///< restored, and no batch after the checkpoint's taken yet
  std::uint64_t skipped_after_restore_ = 0;
  std::int64_t last_aligning_ns_ = 0;
  std::int64_t alignment_logged_ns_ = 0;  ///< sensor time of the last alignment progress logged
};

}  // namespace monorail::nodes
