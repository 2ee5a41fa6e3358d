#pragma once
// The inertial half of the track navigation, as the SINS service runs it: a standing alignment,
// then the compensated strapdown, one update at a time. After each update the fusion
// (track_fusion.hpp) answers with a corrected state and calibration, which must be taken
// before the next update: that lockstep makes the distributed navigation compute exactly what
// the offline one does.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "monorail/navigation/alignment.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/strapdown.hpp"
#include "monorail/navigation/track_navigator_config.hpp"

namespace monorail::navigation {

/// One strapdown update, with what the fusion needs to propagate its error model.
struct InertialUpdate {
  EarthNavState state;
  /// The sample that completed the update: later than the state's time with the
  /// interpolated compensation, which looks ahead.
  std::int64_t input_t_ns = 0;
  Eigen::Vector3d f_n = Eigen::Vector3d::Zero();  ///< mean specific force over the update, m/s^2
  double dt_s = 0.0;
};

struct InertialOutput {
  /// The alignment has just finished (`alignment`), or an update was made (`update`).
  std::optional<AlignmentResult> alignment;
  std::optional<InertialUpdate> update;
};

/// A correction that came too late to be taken before the next update: what the fusion did to
/// the state it answered (`answered` became `corrected`) done to the state now. Position and
/// velocity move by the same amounts, the attitude turns by the same rotation in n. A first
/// order way back into step, not the exact lockstep.
EarthNavState applyLateCorrection(const EarthNavState& now, const EarthNavState& answered,
                                  const EarthNavState& corrected);

class InertialNavigator {
 public:
  /// Aligns at `stand`, heading along the rail's yaw there (TrackMap::yaw_rad); `config` must
  /// be valid.
  InertialNavigator(const TrackNavigatorConfig& config, const Geodetic& stand, double rail_yaw_rad);

  /// Queues one checked sample (finite, time increasing).
  void addImu(const ImuSample& sample);
  /// Works through the queue until the alignment finishes or an update is made; nothing when
  /// the queue ran dry first. An alignment that fails is an error, and starts again.
  Result<std::optional<InertialOutput>> next();
  /// The fusion's answer to the last output.
  void correct(const EarthNavState& state, const ImuCalibration& calibration);
  /// The state now, for a late correction (applyLateCorrection).
  const EarthNavState& state() const { return strapdown_->state(); }

  bool aligned() const { return strapdown_.has_value(); }
  std::int64_t samplePeriod_ns() const { return sample_period_ns_; }
  const ImuCalibration& calibration() const { return calibration_; }

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    bool aligned = strapdown_.has_value();
    a(queue_, alignment_window_, calibration_, sample_period_ns_, last_sample_ns_, last_update_ns_,
      aligned);
    if (!aligned) strapdown_.reset();
    if (aligned && !strapdown_) emplaceStrapdown(EarthNavState{});
    if (strapdown_) a(*strapdown_);
    a.require(sample_period_ns_ >= 0 && (!strapdown_ || sample_period_ns_ > 0),
              "the navigator's sample period");
    a.require(timesNear(last_sample_ns_), "the navigator's samples' times");
  }

 private:
  /// Whether every time it holds lies within kStateSpan_ns of `t_ns`.
  bool timesNear(std::int64_t t_ns) const;
  /// The strapdown of the configured compensation, starting at `initial`.
  void emplaceStrapdown(const EarthNavState& initial);
  void notePeriod(const ImuSample& sample);
  Result<std::optional<InertialOutput>> align(const ImuSample& sample);
  void startStrapdown(const AlignmentResult& aligned);

  TrackNavigatorConfig config_;
  Geodetic stand_;
  double rail_yaw_rad_;
  std::deque<ImuSample> queue_;
  std::vector<ImuSample> alignment_window_;
  std::optional<Strapdown<EarthFrame>> strapdown_;
  ImuCalibration calibration_;
  std::int64_t sample_period_ns_ = 0;
  std::int64_t last_sample_ns_ = 0;
  std::int64_t last_update_ns_ = 0;
};

}  // namespace monorail::navigation
