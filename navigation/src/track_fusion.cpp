#include "monorail/navigation/track_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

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

TrackFusion::TrackFusion(const TrackMap& map, const TrackNavigatorConfig& config)
    : map_(map), config_(config), passes_(map, config.pass) {}

NavigationCorrection TrackFusion::start(const AlignmentResult& alignment,
                                        std::int64_t sample_period_ns, double chainage_m,
                                        double sigma_m) {
  const Eigen::Matrix3d rail = map_.railFrame(chainage_m);
  EarthNavState state = alignment.state;
  state.position = map_.position(chainage_m, 0.0, -config_.hang_m);

  // The stand's position is known only as well as the chainage along the rail and the rail's
  // constraints across it; attitude, velocity and biases keep what the alignment found.
  ErrorMatrix p0 = alignment.covariance;
  p0.middleRows<3>(kPosition).setZero();
  p0.middleCols<3>(kPosition).setZero();
  const Eigen::Vector3d position_sigma(sigma_m, config_.cross_track_sigma_m,
                                       config_.vertical_sigma_m);
  p0.block<3, 3>(kPosition, kPosition) =
      rail * position_sigma.array().square().matrix().asDiagonal() * rail.transpose();
  const double period_s = secondsFromNanoseconds(sample_period_ns);
  TrackFilterNoise noise;
  noise.angle_random_walk = config_.gyro_noise_radps * config_.gyro_noise_radps * period_s;
  noise.velocity_random_walk = config_.accel_noise_mps2 * config_.accel_noise_mps2 * period_s;
  noise.gyro_bias_walk = 0.0;
  noise.accel_bias_walk = 0.0;
  filter_.emplace(p0, noise);
  calibration_ = alignment.estimated_biases;
  last_constraint_ns_ = state.t_ns;
  corrections_.clear();
  velocity_changes_.clear();
  along_track_correction_m_ = 0.0;
  consecutive_rejections_ = 0;
  integrity_lost_ = false;
  last_rejected_.reset();
  pending_reads_.clear();
  passes_.restart(chainage_m);
  latest_ = fusedState(state, true);
  return {state, calibration_};
}

NavigationCorrection TrackFusion::update(const InertialUpdate& update) {
  takeReadsUntil(update.state.t_ns);
  noteVelocityChange(update);
  EarthNavState state = update.state;
  filter_->predict(state, update.f_n, update.dt_s);
  filter_->addAccelBiasNoise(config_.vibration_bias_walk * std::abs(latest_.speed_mps) *
                             update.dt_s);

  const TrackProjection projection = map_.project(state.position);
  const double chainage = projection.chainage_m;
  const double speed = state.v_n.dot(map_.tangent(chainage));
  const bool still = standingStill(speed, update.stillness);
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
  // Remember how far the feedback moved the solution along the rail, for fixes of the past.
  const LocalFrame here(position_before);
  along_track_correction_m_ += here.enu(state.position).dot(before);
  corrections_.push_back({state.t_ns, along_track_correction_m_});
  while (corrections_.front().t_ns < state.t_ns - kCorrectionMemory_ns) corrections_.pop_front();
  latest_ = fusedState(state, still);
  return {state, calibration_};
}

void TrackFusion::noteVelocityChange(const InertialUpdate& update) {
  const Geodetic& at = update.state.position;
  const Eigen::Vector3d g_n(0.0, 0.0, -normalGravity_mps2(at.lat_rad, at.h_m));
  velocity_changes_.push_back({update.state.t_ns, (update.f_n + g_n) * update.dt_s, update.dt_s});
  const auto window_ns = static_cast<std::int64_t>(config_.still_window_s * kNanosecondsPerSecond);
  while (velocity_changes_.front().t_ns <= update.state.t_ns - window_ns) {
    velocity_changes_.pop_front();
  }
}

double TrackFusion::windowAcceleration_mps2() const {
  Eigen::Vector3d dv_n = Eigen::Vector3d::Zero();
  double dt_s = 0.0;
  for (const VelocityChange& change : velocity_changes_) {
    dv_n += change.dv_n;
    dt_s += change.dt_s;
  }
  return dv_n.norm() / dt_s;
}

bool TrackFusion::standingStill(double speed_mps, double stillness) const {
  // A quiet cab braking steadily shows no more spread than a standing one, so the spread alone
  // would hold a crane still for the last centimetres of its stop; the mean acceleration tells
  // them apart.
  return std::abs(speed_mps) <= config_.still_speed_mps && stillness < config_.still_threshold &&
         windowAcceleration_mps2() < config_.still_acceleration_mps2;
}

void TrackFusion::applyRailConstraints(const EarthNavState& state,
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

void TrackFusion::applyFix(const RfidFix& fix, const EarthNavState& state) {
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

FusedState TrackFusion::fusedState(const EarthNavState& state, bool standing_still) const {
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

double TrackFusion::chainageAt(std::int64_t t_ns) const {
  return latest_.chainage_m + latest_.speed_mps * secondsFromNanoseconds(t_ns - latest_.t_ns);
}

void TrackFusion::addRead(const RfidRead& read) {
  if (!filter_) return;
  const auto later = [](const RfidRead& a, const RfidRead& b) { return a.t_ns < b.t_ns; };
  pending_reads_.insert(std::upper_bound(pending_reads_.begin(), pending_reads_.end(), read, later),
                        read);
}

void TrackFusion::takeReadsUntil(std::int64_t t_ns) {
  auto end = pending_reads_.begin();
  for (; end != pending_reads_.end() && end->t_ns <= t_ns; ++end) {
    passes_.addRead(*end, chainageAt(end->t_ns));
  }
  pending_reads_.erase(pending_reads_.begin(), end);
}

std::vector<FixRecord> TrackFusion::takeFixRecords() {
  return std::exchange(fix_records_, {});
}

std::vector<RfidEvent> TrackFusion::takeRfidEvents() {
  return passes_.takeEvents();
}

}  // namespace monorail::navigation
