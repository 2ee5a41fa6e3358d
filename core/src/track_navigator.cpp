#include "monorail/core/track_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "monorail/core/validation.hpp"

namespace monorail::core {

namespace {

using namespace error_state;

/// Corrections are remembered this long: a fix is applied when its burst has closed, a
/// fraction of a second to a few seconds after the pass.
constexpr std::int64_t kCorrectionMemory_ns = 30'000'000'000;
/// Chi-square, 3 degrees of freedom, 0.1 %: a crane wrongly judged still is not held still.
constexpr double kZeroVelocityGate = 16.27;

Eigen::Matrix<double, 1, 1> scalar(double value) {
  return Eigen::Matrix<double, 1, 1>(value);
}

}  // namespace

Result<Success> validate(const TrackNavigatorConfig& c) {
  for (auto check : {
           requireInRange("init_chainage_sigma_m", c.init_chainage_sigma_m, 1e-4, 100.0),
           requireInRange("align_s", c.align_s, 1.0, 3600.0),
           requireInRange("subsamples", c.subsamples, 1.0, kMaxSubsamples),
           requireInRange("lookahead", c.lookahead, 1.0, kMaxLookahead),
           requireInRange("hang_m", c.hang_m, 0.0, 5.0),
           requireInRange("gyro_noise_radps", c.gyro_noise_radps, 1e-12, 1.0),
           requireInRange("accel_noise_mps2", c.accel_noise_mps2, 1e-9, 10.0),
           requireInRange("gyro_bias_sigma_radps", c.gyro_bias_sigma_radps, 1e-12, 1.0),
           requireInRange("accel_bias_sigma_mps2", c.accel_bias_sigma_mps2, 1e-9, 10.0),
           requireInRange("vibration_bias_walk", c.vibration_bias_walk, 0.0, 1.0),
           requireInRange("cross_track_sigma_m", c.cross_track_sigma_m, 1e-4, 10.0),
           requireInRange("vertical_sigma_m", c.vertical_sigma_m, 1e-4, 10.0),
           requireInRange("across_velocity_sigma_mps", c.across_velocity_sigma_mps, 1e-5, 10.0),
           requireInRange("vertical_velocity_sigma_mps", c.vertical_velocity_sigma_mps, 1e-5, 10.0),
           requireInRange("constraint_interval_s", c.constraint_interval_s, 0.0, 60.0),
           requireInRange("still_window_s", c.still_window_s, 0.05, 10.0),
           requireInRange("still_threshold", c.still_threshold, 1.0, 1e6),
           requireInRange("still_speed_mps", c.still_speed_mps, 0.0, 1.0),
           requireInRange("zero_velocity_sigma_mps", c.zero_velocity_sigma_mps, 1e-6, 1.0),
           requireInRange("fix_gate", c.fix_gate, 1.0, 1e6),
           requireInRange("integrity_rejections", c.integrity_rejections, 1.0, 100.0),
       }) {
    if (!check) return check;
  }
  if (auto pass = validate(c.pass); !pass) return Error{"pass." + pass.error().message};
  return Success{};
}

const char* toString(NavigationStatus status) {
  switch (status) {
    case NavigationStatus::kAligning:
      return "aligning";
    case NavigationStatus::kNavigating:
      return "navigating";
    case NavigationStatus::kIntegrityLost:
      return "integrity-lost";
  }
  return "unknown";
}

TrackNavigator::TrackNavigator(const TrackMap& map, const TrackNavigatorConfig& config)
    : map_(map), config_(config), passes_(map, config.pass) {}

Result<std::optional<FusedState>> TrackNavigator::addImu(const ImuSample& sample) {
  if (sample_period_ns_ == 0 && last_sample_ns_ != 0) {
    sample_period_ns_ = sample.t_ns - last_sample_ns_;
  }
  last_sample_ns_ = sample.t_ns;
  still_window_.push_back(sample);
  while (static_cast<double>(still_window_.size()) * secondsFromNanoseconds(sample_period_ns_) >
         config_.still_window_s) {
    still_window_.pop_front();
  }
  if (!strapdown_) {
    alignment_window_.push_back(sample);
    const double aligned_s =
        secondsFromNanoseconds(sample.t_ns - alignment_window_.front().t_ns + sample_period_ns_);
    if (aligned_s < config_.align_s) return std::optional<FusedState>{};
    if (auto aligned = finishAlignment(); !aligned) return aligned.error();
    return std::optional<FusedState>{latest_};
  }
  const auto update = strapdown_->push(sample);
  if (!update) return std::optional<FusedState>{};
  navigate(*update);
  return std::optional<FusedState>{latest_};
}

Result<Success> TrackNavigator::finishAlignment() {
  AlignmentConfig alignment;
  const Eigen::Matrix3d rail = map_.railFrame(config_.init_chainage_m);
  alignment.position = map_.position(config_.init_chainage_m, 0.0, -config_.hang_m);
  alignment.subsamples = config_.subsamples;
  alignment.gyro_noise_radps = config_.gyro_noise_radps;
  alignment.accel_noise_mps2 = config_.accel_noise_mps2;
  alignment.gyro_bias_sigma_radps = config_.gyro_bias_sigma_radps;
  alignment.accel_bias_sigma_mps2 = config_.accel_bias_sigma_mps2;
  const Result<AlignmentResult> aligned = alignStationary(alignment_window_, alignment);
  if (!aligned) return Error{"alignment: " + aligned.error().message};
  const AlignmentResult& result = aligned.value();

  // The stand's position is known only as well as the start chainage along the rail and the
  // rail's constraints across it; attitude, velocity and biases keep what the alignment found.
  ErrorMatrix p0 = result.covariance;
  p0.middleRows<3>(kPosition).setZero();
  p0.middleCols<3>(kPosition).setZero();
  const Eigen::Vector3d position_sigma(config_.init_chainage_sigma_m, config_.cross_track_sigma_m,
                                       config_.vertical_sigma_m);
  p0.block<3, 3>(kPosition, kPosition) =
      rail * position_sigma.array().square().matrix().asDiagonal() * rail.transpose();
  const double period_s = secondsFromNanoseconds(sample_period_ns_);
  TrackFilterNoise noise;
  noise.angle_random_walk = config_.gyro_noise_radps * config_.gyro_noise_radps * period_s;
  noise.velocity_random_walk = config_.accel_noise_mps2 * config_.accel_noise_mps2 * period_s;
  noise.gyro_bias_walk = 0.0;
  noise.accel_bias_walk = 0.0;
  filter_.emplace(p0, noise);
  calibration_ = result.estimated_biases;
  last_update_ns_ = last_constraint_ns_ = result.state.t_ns;
  latest_ = fusedState(result.state, true);
  startStrapdown(result);
  return Success{};
}

void TrackNavigator::startStrapdown(const AlignmentResult& aligned) {
  const std::span<const ImuSample> used(alignment_window_.data(), aligned.samples_used);
  if (config_.compensation == TrackNavigatorConfig::Compensation::kInterpolated) {
    // The end of the window is the interpolation's context for the first samples after it.
    strapdown_.emplace(InterpolatedCompensation{config_.lookahead}, aligned.state, calibration_);
    const std::size_t context = std::min<std::size_t>(used.size(), config_.lookahead);
    for (const ImuSample& sample : used.last(context)) {
      strapdown_->addHistory(sample, secondsFromNanoseconds(sample_period_ns_));
    }
  } else {
    strapdown_.emplace(config_.subsamples, aligned.state, calibration_);
  }
  // Samples of the window the alignment's updates left over (fewer than N) come next.
  const std::vector<ImuSample> rest(alignment_window_.begin() + aligned.samples_used,
                                    alignment_window_.end());
  alignment_window_.clear();
  alignment_window_.shrink_to_fit();
  for (const ImuSample& sample : rest) {
    if (const auto update = strapdown_->push(sample)) navigate(*update);
  }
}

void TrackNavigator::navigate(const Strapdown<EarthFrame>::Update& update) {
  EarthNavState state = update.state;
  const double dt_s = secondsFromNanoseconds(state.t_ns - last_update_ns_);
  last_update_ns_ = state.t_ns;
  const Eigen::Vector3d f_n = state.q_nb * update.increment.velocityIncrement() / dt_s;
  filter_->predict(state, f_n, dt_s);
  filter_->addAccelBiasNoise(config_.vibration_bias_walk * std::abs(latest_.speed_mps) * dt_s);

  const TrackProjection projection = map_.project(state.position);
  const double chainage = projection.chainage_m;
  const double speed = state.v_n.dot(map_.tangent(chainage));
  const bool still = standingStill(speed);
  if (still) {
    const Eigen::Matrix3d noise = Eigen::Matrix3d::Identity() * config_.zero_velocity_sigma_mps *
                                  config_.zero_velocity_sigma_mps;
    filter_->update<3>(state.v_n, zeroVelocityJacobian(), noise, kZeroVelocityGate);
  }
  if (secondsFromNanoseconds(state.t_ns - last_constraint_ns_) >=
      config_.constraint_interval_s - 1e-9) {
    last_constraint_ns_ = state.t_ns;
    applyRailConstraints(state, projection);
  }
  passes_.advance(state.t_ns, chainage);
  for (const RfidFix& fix : passes_.takeFixes()) applyFix(fix, state);

  const Eigen::Vector3d before = map_.railFrame(chainage).col(0);
  const Geodetic position_before = state.position;
  filter_->feedback(state, calibration_);
  strapdown_->setState(state);
  strapdown_->setCalibration(calibration_);
  // Remember how far the feedback moved the solution along the rail, for fixes of the past.
  const LocalFrame here(position_before);
  along_track_correction_m_ += here.enu(state.position).dot(before);
  corrections_.push_back({state.t_ns, along_track_correction_m_});
  while (corrections_.front().t_ns < state.t_ns - kCorrectionMemory_ns) corrections_.pop_front();
  latest_ = fusedState(state, still);
}

bool TrackNavigator::standingStill(double speed_mps) const {
  if (std::abs(speed_mps) > config_.still_speed_mps || still_window_.size() < 3) return false;
  // The sample variance of rate and specific force on every axis against the white noise
  // alone: a moving crane vibrates, and a standing one shows only the sensor's noise.
  const double n = static_cast<double>(still_window_.size());
  const double period_s = secondsFromNanoseconds(sample_period_ns_);
  Eigen::Vector3d mean_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_f = Eigen::Vector3d::Zero();
  for (const ImuSample& s : still_window_) {
    mean_w += s.dtheta_b / period_s;
    mean_f += s.dv_b / period_s;
  }
  mean_w /= n;
  mean_f /= n;
  double spread_w = 0.0;
  double spread_f = 0.0;
  for (const ImuSample& s : still_window_) {
    spread_w += (s.dtheta_b / period_s - mean_w).squaredNorm();
    spread_f += (s.dv_b / period_s - mean_f).squaredNorm();
  }
  const double ratio_w =
      spread_w / (3.0 * (n - 1.0)) / (config_.gyro_noise_radps * config_.gyro_noise_radps);
  const double ratio_f =
      spread_f / (3.0 * (n - 1.0)) / (config_.accel_noise_mps2 * config_.accel_noise_mps2);
  return 0.5 * (ratio_w + ratio_f) < config_.still_threshold;
}

void TrackNavigator::applyRailConstraints(const EarthNavState& state,
                                          const TrackProjection& projection) {
  const Eigen::Matrix3d rail = map_.railFrame(projection.chainage_m);
  const Eigen::Vector2d offsets(projection.cross_track_m, projection.vertical_m + config_.hang_m);
  const Eigen::Matrix2d offset_noise =
      Eigen::Vector2d(config_.cross_track_sigma_m * config_.cross_track_sigma_m,
                      config_.vertical_sigma_m * config_.vertical_sigma_m)
          .asDiagonal();
  // The constraints are the rail's geometry: they hold always, so they are not gated.
  const double kNoGate = std::numeric_limits<double>::infinity();
  filter_->update<2>(offsets, trackConstraintJacobian(rail.col(1), rail.col(2)), offset_noise,
                     kNoGate);
  const Eigen::Vector2d across(state.v_n.dot(rail.col(1)), state.v_n.dot(rail.col(2)));
  const Eigen::Matrix2d velocity_noise =
      Eigen::Vector2d(config_.across_velocity_sigma_mps * config_.across_velocity_sigma_mps,
                      config_.vertical_velocity_sigma_mps * config_.vertical_velocity_sigma_mps)
          .asDiagonal();
  filter_->update<2>(across, railVelocityJacobian(rail.col(1), rail.col(2)), velocity_noise,
                     kNoGate);
}

void TrackNavigator::applyFix(const RfidFix& fix, const EarthNavState& state) {
  // The fix is of the past: the navigation's chainage then, moved by the corrections fed back
  // since, against the surveyed one. Its error then is the error now less the velocity error
  // over the time between.
  double correction_then = along_track_correction_m_;
  for (auto it = corrections_.rbegin(); it != corrections_.rend() && it->t_ns > fix.t_ns; ++it) {
    correction_then = it->along_track_m;
  }
  const double innovation = fix.navigation_chainage_m +
                            (along_track_correction_m_ - correction_then) - fix.imu_chainage_m;
  const Eigen::Vector3d tangent = map_.tangent(fix.imu_chainage_m);
  const double age_s = secondsFromNanoseconds(state.t_ns - fix.t_ns);
  MeasurementJacobian<1> jacobian = alongTrackJacobian(tangent);
  jacobian.block<1, 3>(0, kVelocity) = -age_s * tangent.transpose();
  const Eigen::Matrix<double, 1, 1> noise = scalar(fix.sigma_m * fix.sigma_m);

  FixRecord record{fix, state.t_ns,
                   filter_->update<1>(scalar(innovation), jacobian, noise, config_.fix_gate),
                   false};
  if (record.record.accepted) {
    consecutive_rejections_ = 0;
    last_rejected_.reset();
    integrity_lost_ = false;
  } else {
    if (++consecutive_rejections_ >= config_.integrity_rejections) integrity_lost_ = true;
    // Fixes in a row that say the same: the navigation is wrong, not the tags. Open the
    // along-track variance to what they say and take this one; integrity returns with the
    // next fix that agrees on its own.
    const bool agrees =
        last_rejected_ && integrity_lost_ &&
        std::abs(record.record.innovation(0) - last_rejected_->record.innovation(0)) <
            3.0 * std::hypot(last_rejected_->fix.sigma_m, fix.sigma_m);
    if (agrees) {
      filter_->inflateAlongTrack(tangent, innovation * innovation);
      record.record = filter_->update<1>(scalar(innovation), jacobian, noise, config_.fix_gate);
      record.reacquired = record.record.accepted;
    }
    if (record.reacquired) {
      consecutive_rejections_ = 0;
      last_rejected_.reset();
    } else {
      last_rejected_ = record;
    }
  }
  fix_records_.push_back(record);
}

FusedState TrackNavigator::fusedState(const EarthNavState& state, bool standing_still) const {
  FusedState fused;
  fused.t_ns = state.t_ns;
  fused.status = integrity_lost_ ? NavigationStatus::kIntegrityLost : NavigationStatus::kNavigating;
  fused.chainage_m = map_.project(state.position).chainage_m;
  const Eigen::Vector3d tangent = map_.tangent(fused.chainage_m);
  fused.speed_mps = state.v_n.dot(tangent);
  const ErrorMatrix& p = filter_->covariance();
  fused.sigma_chainage_m = std::sqrt(tangent.dot(p.block<3, 3>(kPosition, kPosition) * tangent));
  fused.sigma_speed_mps = std::sqrt(tangent.dot(p.block<3, 3>(kVelocity, kVelocity) * tangent));
  fused.standing_still = standing_still;
  fused.position = state.position;
  fused.v_n = state.v_n;
  fused.q_nb = state.q_nb;
  return fused;
}

double TrackNavigator::chainageAt(std::int64_t t_ns) const {
  return latest_.chainage_m + latest_.speed_mps * secondsFromNanoseconds(t_ns - latest_.t_ns);
}

void TrackNavigator::addRead(const RfidRead& read) {
  if (!strapdown_) return;  // no chainage yet to time a pass by
  passes_.addRead(read, chainageAt(read.t_ns));
}

std::vector<FixRecord> TrackNavigator::takeFixRecords() {
  return std::exchange(fix_records_, {});
}

std::vector<RfidEvent> TrackNavigator::takeRfidEvents() {
  return passes_.takeEvents();
}

}  // namespace monorail::core
