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

#include "monorail.h"
#include "monorail/core/imu_sample_checker.hpp"
#include "monorail/core/inertial_navigator.hpp"
#include "monorail/core/track_map.hpp"
#include "report.hpp"

namespace monorail::nodes {

struct SinsNodeSettings {
  std::string crane_id;
  core::TrackNavigatorConfig navigator;
  int max_bridged_samples = 20;  ///< a longer gap starts a new alignment
};

class SinsNode {
 public:
  using Publish = std::function<void(const monorail_NavState&)>;
  /// Called after each update is published, with its sequence: the host takes the fusion's
  /// correction of it (takeCorrection) before it returns, when the fusion answers.
  using Answer = std::function<void(std::uint64_t sequence)>;

  /// Aligns where the configuration says the crane stands, heading along the rail there.
  SinsNode(const SinsNodeSettings& settings, const core::TrackMap& map, Report& report,
           Publish publish, Answer answer);

  void onBatch(const monorail_ImuBatch& batch);

  enum class Taken { kAnswered, kLate, kIgnored };
  /// A correction: of update `awaited` (answered), of an earlier one (taken as a change of the
  /// state now), or of another crane or run (ignored).
  Taken takeCorrection(const monorail_NavCorrection& correction, std::uint64_t awaited);

  /// Changes each time the SINS starts or aligns anew.
  std::uint64_t runId() const { return run_id_; }

 private:
  void restart();
  bool acceptSequence(std::uint64_t sequence);
  void onSample(const core::ImuSample& sample, std::uint64_t sequence);
  void accept(const core::ImuSample& sample);
  void process();
  void publish(const core::InertialOutput& output);
  void remember(std::uint64_t sequence, const core::EarthNavState& state);
  void takeLate(std::uint64_t sequence, const core::EarthNavState& corrected,
                const core::ImuCalibration& calibration);

  static constexpr std::size_t kRemembered = 4096;  ///< updates: tens of seconds

  SinsNodeSettings settings_;
  core::Geodetic stand_;
  double rail_yaw_rad_;
  Report& report_;
  Publish publish_;
  Answer answer_;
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
};

}  // namespace monorail::nodes
