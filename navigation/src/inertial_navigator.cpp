#include "monorail/navigation/inertial_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace monorail::navigation {

EarthNavState applyLateCorrection(const EarthNavState& now, const EarthNavState& answered,
                                  const EarthNavState& corrected) {
  const LocalFrame there(answered.position);
  const Eigen::Vector3d moved_m = there.enu(corrected.position);
  EarthNavState shifted = now;
  shifted.position = LocalFrame(now.position).geodetic(moved_m);
  shifted.v_n = now.v_n + (corrected.v_n - answered.v_n);
  shifted.q_nb = (corrected.q_nb * answered.q_nb.conjugate() * now.q_nb).normalized();
  return shifted;
}

InertialNavigator::InertialNavigator(const TrackNavigatorConfig& config, const Geodetic& stand,
                                     double rail_yaw_rad)
    : config_(config), stand_(stand), rail_yaw_rad_(rail_yaw_rad) {}

void InertialNavigator::addImu(const ImuSample& sample) {
  queue_.push_back(sample);
}

Result<std::optional<InertialOutput>> InertialNavigator::next() {
  while (!queue_.empty()) {
    const ImuSample sample = queue_.front();
    queue_.pop_front();
    if (!strapdown_) {
      auto aligned = align(sample);
      if (!aligned || aligned.value()) return aligned;
      continue;
    }
    notePeriod(sample);
    const auto update = strapdown_->push(sample);
    if (!update) continue;
    const double dt_s = secondsFromNanoseconds(update->state.t_ns - last_update_ns_);
    last_update_ns_ = update->state.t_ns;
    InertialUpdate out;
    out.state = update->state;
    out.input_t_ns = sample.t_ns;
    out.dt_s = dt_s;
    out.f_n = update->state.q_nb * update->increment.velocityIncrement() / dt_s;
    return std::optional<InertialOutput>{InertialOutput{std::nullopt, out}};
  }
  return std::optional<InertialOutput>{};
}

void InertialNavigator::notePeriod(const ImuSample& sample) {
  if (sample_period_ns_ == 0 && last_sample_ns_ != 0) {
    sample_period_ns_ = sample.t_ns - last_sample_ns_;
  }
  last_sample_ns_ = sample.t_ns;
}

Result<std::optional<InertialOutput>> InertialNavigator::align(const ImuSample& sample) {
  notePeriod(sample);
  alignment_window_.push_back(sample);
  const double aligned_s =
      secondsFromNanoseconds(sample.t_ns - alignment_window_.front().t_ns + sample_period_ns_);
  if (aligned_s < config_.align_s) return std::optional<InertialOutput>{};

  AlignmentConfig alignment;
  alignment.position = stand_;
  alignment.rail_yaw_rad = rail_yaw_rad_;
  alignment.zero_velocity_sigma_mps = config_.standing_sway_sigma_mps;
  alignment.stand_position_sigma_m = config_.standing_sway_sigma_m;
  alignment.along_rail_velocity_sigma_mps = config_.zero_velocity_sigma_mps;
  alignment.subsamples = config_.subsamples;
  const ImuNoise imu = filterNoise(config_);
  const double period_s = secondsFromNanoseconds(sample_period_ns_);
  alignment.gyro_noise_radps = imu.gyroSampleSigma_radps(period_s);
  alignment.accel_noise_mps2 = imu.accelSampleSigma_mps2(period_s);
  alignment.gyro_bias_sigma_radps = imu.gyroBiasPrior_radps();
  alignment.accel_bias_sigma_mps2 = imu.accelBiasPrior_mps2();
  alignment.gyro_bias_walk = imu.gyroBiasWalk();
  alignment.accel_bias_walk = imu.accelBiasWalk();
  const Result<AlignmentResult> aligned = alignStationary(alignment_window_, alignment);
  if (!aligned) {
    alignment_window_.clear();
    return Error{"alignment: " + aligned.error().message};
  }
  startStrapdown(aligned.value());
  return std::optional<InertialOutput>{InertialOutput{aligned.value(), std::nullopt}};
}

bool InertialNavigator::timesNear(std::int64_t t_ns) const {
  const auto near = [&](const ImuSample& sample) {
    return timesWithin(sample.t_ns, t_ns, kStateSpan_ns);
  };
  return std::all_of(queue_.begin(), queue_.end(), near) &&
         std::all_of(alignment_window_.begin(), alignment_window_.end(), near) &&
         timesWithin(last_update_ns_, t_ns, kStateSpan_ns) &&
         (!strapdown_ || timesWithin(strapdown_->state().t_ns, t_ns, kStateSpan_ns));
}

void InertialNavigator::emplaceStrapdown(const EarthNavState& initial) {
  if (config_.compensation == TrackNavigatorConfig::Compensation::kInterpolated) {
    strapdown_.emplace(InterpolatedCompensation{config_.lookahead}, initial, calibration_);
  } else {
    strapdown_.emplace(config_.subsamples, initial, calibration_);
  }
}

void InertialNavigator::startStrapdown(const AlignmentResult& aligned) {
  calibration_ = aligned.estimated_biases;
  last_update_ns_ = aligned.state.t_ns;
  const std::span<const ImuSample> used(alignment_window_.data(), aligned.samples_used);
  emplaceStrapdown(aligned.state);
  if (config_.compensation == TrackNavigatorConfig::Compensation::kInterpolated) {
    // The end of the window is the interpolation's context for the first samples after it.
    const std::size_t context = std::min<std::size_t>(used.size(), config_.lookahead);
    for (const ImuSample& sample : used.last(context)) {
      strapdown_->addHistory(sample, secondsFromNanoseconds(sample_period_ns_));
    }
  }
  // Samples of the window the alignment's updates left over (fewer than N) come next.
  queue_.insert(queue_.begin(), alignment_window_.begin() + aligned.samples_used,
                alignment_window_.end());
  last_sample_ns_ = alignment_window_[aligned.samples_used - 1].t_ns;
  alignment_window_.clear();
  alignment_window_.shrink_to_fit();
}

void InertialNavigator::correct(const EarthNavState& state, const ImuCalibration& calibration) {
  calibration_ = calibration;
  strapdown_->setState(state);
  strapdown_->setCalibration(calibration);
}

}  // namespace monorail::navigation
