#include "monorail/navigation/track_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <utility>

#include "monorail/navigation/rotation.hpp"
#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

namespace {

using namespace error_state;

/// Corrections are remembered this long: a fix is applied when its burst has closed, a
/// fraction of a second to a few seconds after the pass.
constexpr std::int64_t kCorrectionMemory_ns = 30'000'000'000;
/// Chi-square, 1 degree of freedom, 0.1 %: a crane wrongly judged still is not held still.
constexpr double kZeroVelocityGate = 10.83;
/// Chi-square, 1 degree of freedom, 0.1 %: a window of wheel speed outside it slipped or slid.
constexpr double kWheelSpeedGate = 10.83;
/// Below this many times the slowest creep, a crane without mean acceleration is steady.
constexpr double kSteadyCreeps = 5.0;

Eigen::Matrix<double, 1, 1> scalar(double value) {
  return Eigen::Matrix<double, 1, 1>(value);
}

/// The covariance with the errors of one block (position or velocity) along the rail frame's
/// axes from `first_axis` on (along, left, up) replaced by `sigmas`, going with nothing else.
template <int kAxes>
ErrorMatrix withRailAxes(const ErrorMatrix& covariance, int block, const Eigen::Matrix3d& rail,
                         int first_axis, const Eigen::Matrix<double, kAxes, 1>& sigmas) {
  ErrorMatrix to_rail = ErrorMatrix::Identity();
  to_rail.block<3, 3>(block, block) = rail.transpose();
  ErrorMatrix in_rail = to_rail * covariance * to_rail.transpose();
  for (int axis = 0; axis < kAxes; ++axis) {
    const int row = block + first_axis + axis;
    in_rail.row(row).setZero();
    in_rail.col(row).setZero();
    in_rail(row, row) = sigmas(axis) * sigmas(axis);
  }
  return to_rail.transpose() * in_rail * to_rail;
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
    : map_(map),
      config_(config),
      imu_(filterNoise(config)),
      protection_(config.integrity),
      passes_(map, config.pass),
      odometer_(config.odometer) {}

void TrackFusion::emplaceFilter(const ErrorMatrix& covariance) {
  TrackFilterNoise noise;
  noise.angle_random_walk = imu_.angle_random_walk * imu_.angle_random_walk;
  noise.velocity_random_walk = imu_.velocity_random_walk * imu_.velocity_random_walk;
  noise.gyro_bias_walk = imu_.gyroBiasWalk();
  noise.accel_bias_walk = imu_.accelBiasWalk();
  // The wheel is the wheel, whatever the strapdown did: a restart keeps what the tags and the
  // IMU taught of it.
  const OdometerConfig& wheel = config_.odometer;
  const Eigen::Matrix2d odometer =
      filter_ ? filter_->odometerCovariance()
              : Eigen::Vector2d(wheel.scale_sigma * wheel.scale_sigma,
                                wheel.creep_sigma_per_mps2 * wheel.creep_sigma_per_mps2)
                    .asDiagonal()
                    .toDenseMatrix();
  filter_.emplace(covariance, noise, odometer);
}

NavigationCorrection TrackFusion::start(const AlignmentResult& alignment, double chainage_m,
                                        double sigma_m) {
  const Eigen::Matrix3d rail = map_.railFrame(chainage_m);
  EarthNavState state = alignment.state;
  state.position = map_.position(chainage_m, 0.0, -config_.hang_m);

  // The stand's position is known only as well as the chainage along the rail and the rail's
  // constraints across it. The alignment holds the IMU still, yet a swinging cab's IMU moves
  // across and up while the crane stands (3.3 cm/s at the middle of a 0.6 deg, 3 s swing 1.5 m
  // long): its velocity there is known only as well as the rail's constraints tell it. Taken as
  // known to be zero, the next seconds' cross-track offsets turned the heading 6 mrad, which
  // curves turned into centimetres along the rail (decision 0034). Attitude, biases and the
  // speed along the rail keep what the alignment found.
  ErrorMatrix p0 = withRailAxes<3>(
      alignment.covariance, kPosition, rail, 0,
      Eigen::Vector3d(sigma_m, config_.cross_track_sigma_m, config_.vertical_sigma_m));
  p0 = withRailAxes<2>(
      p0, kVelocity, rail, 1,
      Eigen::Vector2d(config_.across_velocity_sigma_mps, config_.vertical_velocity_sigma_mps));
  emplaceFilter(p0);
  last_chainage_m_ = chainage_m;
  calibration_ = alignment.estimated_biases;
  last_constraint_ns_ = state.t_ns;
  corrections_.clear();
  held_chainage_m_.reset();
  velocity_changes_.clear();
  along_track_correction_m_ = 0.0;
  consecutive_rejections_ = 0;
  integrity_lost_ = false;
  last_rejected_.reset();
  pending_reads_.clear();
  const auto before_start = [&](const DriveReading& r) { return r.t_ns <= state.t_ns; };
  pending_drive_.erase(std::remove_if(pending_drive_.begin(), pending_drive_.end(), before_start),
                       pending_drive_.end());
  passes_.restart(chainage_m);
  latest_ = fusedState(state, true);
  return {state, calibration_};
}

NavigationCorrection TrackFusion::update(const InertialUpdate& update) {
  takeReadsUntil(update.state.t_ns);
  noteVelocityChange(update);
  EarthNavState state = update.state;
  filter_->predict(state, update.f_n, update.dt_s);
  const double travelled_m = std::abs(latest_.speed_mps) * update.dt_s;
  filter_->addAccelBiasNoise(config_.vibration_bias_walk * travelled_m);
  filter_->addOdometerScaleNoise(config_.odometer.scale_variance_per_m * travelled_m);

  const TrackProjection projection = map_.project(state.position, latest_.chainage_m);
  const double chainage = projection.chainage_m;
  addRailTurnNoise(chainage);
  const Eigen::Vector3d tangent = map_.tangent(chainage);
  takeDriveUntil(state, projection, tangent);
  const double speed = state.v_n.dot(tangent);
  const double acceleration = windowAcceleration_mps2(tangent);
  // The brakes hold the drive unit, however the cab swings below it; without them, standing
  // must be proven from the IMU.
  const bool braked = odometer_.brakeHolds(driveTime_ns(state.t_ns), config_.still_window_s);
  const bool still =
      (braked || standingStill(speed, alongTrackSigma(kVelocity, tangent), acceleration)) &&
      takeZeroVelocity(state, tangent);
  if (!still && steady(speed, acceleration)) {
    takeZeroAcceleration(state, update.f_n, update.dt_s, tangent);
  }
  if (secondsFromNanoseconds(state.t_ns - last_constraint_ns_) >=
      config_.constraint_interval_s - 1e-9) {
    last_constraint_ns_ = state.t_ns;
    applyRailConstraints(state, projection);
  }
  passes_.advance(state.t_ns, chainage);
  for (const RfidFix& fix : passes_.takeFixes()) applyFix(fix, state);

  Eigen::Vector3d moved_m = filter_->feedback(state, calibration_, odometer_errors_);
  if (braked && still) {
    moved_m += holdWhereBraked(state);
  } else {
    held_chainage_m_.reset();
  }
  // Remember how far the feedback moved the solution along the rail, for fixes of the past:
  // centimetres, whose ENU metres match their geodetic change to the Earth's curvature over
  // them, parts in 10^9.
  along_track_correction_m_ += moved_m.dot(tangent);
  corrections_.push_back({state.t_ns, along_track_correction_m_});
  while (corrections_.front().t_ns < state.t_ns - kCorrectionMemory_ns) corrections_.pop_front();
  latest_ = fusedState(state, still);
  return {state, calibration_};
}

Eigen::Vector3d TrackFusion::holdWhereBraked(EarthNavState& state) {
  // The brakes hold the drive unit: the rail point does not move, and neither does the
  // solution's chainage. The zero velocity alone let it creep 1.5 cm in 300 s on the default
  // scenario, the accelerometer's residual bias integrated twice. The covariance goes on as the
  // filter has it, so the hold claims nothing the filter does not.
  const double chainage = map_.project(state.position, latest_.chainage_m).chainage_m;
  if (!held_chainage_m_) {
    held_chainage_m_ = chainage;
    return Eigen::Vector3d::Zero();
  }
  const LocalFrame here(state.position);
  const Eigen::Vector3d shift_m = (*held_chainage_m_ - chainage) * map_.tangent(chainage);
  state.position = here.geodetic(shift_m);
  return shift_m;
}

void TrackFusion::addRailTurnNoise(double chainage_m) {
  // Scale factor and misalignment turn what the IMU measures as it turns with the rail into an
  // error that adds up over a curve or a change of grade; the cab's swing and vibration turn it
  // back and forth, and their share averages out. The errors of one curve add coherently: a
  // variance of s^2 (pi/2) per radian bounds s^2 theta^2 for any turn theta of up to a quarter
  // circle. An accelerometer's share acts on gravity, which turns in the body with the grade.
  // A unit whose datasheet gives neither (the paper's) costs no map lookups on this path.
  constexpr double kCoherentTurn_rad = std::numbers::pi / 2.0;
  const double gyro_share = imu_.gyro_scale_factor * imu_.gyro_scale_factor +
                            2.0 * imu_.gyro_misalignment_rad * imu_.gyro_misalignment_rad;
  const double accel_share = imu_.accel_scale_factor * imu_.accel_scale_factor +
                             2.0 * imu_.accel_misalignment_rad * imu_.accel_misalignment_rad;
  if (gyro_share == 0.0 && accel_share == 0.0) return;
  const double yaw_change = wrappedAngle(map_.yaw_rad(chainage_m) - map_.yaw_rad(last_chainage_m_));
  const double pitch_change =
      std::atan(map_.grade(chainage_m)) - std::atan(map_.grade(last_chainage_m_));
  last_chainage_m_ = chainage_m;
  const double turned_rad = std::abs(yaw_change) + std::abs(pitch_change);
  if (turned_rad == 0.0) return;
  filter_->addAttitudeNoise(gyro_share * turned_rad * kCoherentTurn_rad);
  filter_->addAccelBiasNoise(accel_share * kStandardGravity_mps2 * kStandardGravity_mps2 *
                             std::abs(pitch_change) * kCoherentTurn_rad);
}

void TrackFusion::noteVelocityChange(const InertialUpdate& update) {
  const Geodetic& at = update.state.position;
  const Eigen::Vector3d g_n(0.0, 0.0, -normalGravity_mps2(at.lat_rad, at.h_m));
  velocity_changes_.push_back({update.state.t_ns, (update.f_n + g_n) * update.dt_s, update.dt_s});
  // As long as the standing window, and as far back as a wheel speed's middle may lie.
  const OdometerConfig& odometer = config_.odometer;
  const double memory_s = std::max(config_.still_window_s,
                                   odometer.delay_s + odometer.window_s + odometer.latency_s + 0.1);
  const auto memory_ns = static_cast<std::int64_t>(memory_s * kNanosecondsPerSecond);
  while (velocity_changes_.front().t_ns <= update.state.t_ns - memory_ns) {
    velocity_changes_.pop_front();
  }
}

double TrackFusion::windowAcceleration_mps2(const Eigen::Vector3d& tangent) const {
  const auto window_ns = static_cast<std::int64_t>(config_.still_window_s * kNanosecondsPerSecond);
  const std::int64_t since_ns = velocity_changes_.back().t_ns - window_ns;
  Eigen::Vector3d dv_n = Eigen::Vector3d::Zero();
  double dt_s = 0.0;
  for (auto it = velocity_changes_.rbegin(); it != velocity_changes_.rend() && it->t_ns > since_ns;
       ++it) {
    dv_n += it->dv_n;
    dt_s += it->dt_s;
  }
  return dv_n.dot(tangent) / dt_s;
}

std::optional<double> TrackFusion::speedAt(std::int64_t t_ns, const EarthNavState& state,
                                           const Eigen::Vector3d& tangent) const {
  // Back from now by what the IMU measured since: the same integration the strapdown did, so
  // the error then is the error now. The update that spans t_ns is taken off in the share of
  // it that lies after t_ns.
  if (velocity_changes_.front().t_ns - velocity_changes_.front().dt_s * kNanosecondsPerSecond >
      static_cast<double>(t_ns)) {
    return std::nullopt;  // before what is remembered: after a restart, or a late window
  }
  Eigen::Vector3d v_n = state.v_n;
  for (auto it = velocity_changes_.rbegin(); it != velocity_changes_.rend() && it->t_ns > t_ns;
       ++it) {
    const double after_s = secondsFromNanoseconds(it->t_ns - t_ns);
    v_n -= it->dv_n * std::min(1.0, after_s / it->dt_s);
  }
  return v_n.dot(tangent);
}

std::int64_t TrackFusion::driveTime_ns(std::int64_t t_ns) const {
  return t_ns - static_cast<std::int64_t>(config_.odometer.delay_s * kNanosecondsPerSecond);
}

void TrackFusion::takeDriveUntil(const EarthNavState& state, const TrackProjection& projection,
                                 const Eigen::Vector3d& tangent) {
  const std::int64_t until_ns = driveTime_ns(state.t_ns);
  auto end = pending_drive_.begin();
  for (; end != pending_drive_.end() && end->t_ns <= until_ns; ++end) {
    if (auto added = odometer_.add(*end); !added) {
      drive_errors_.push_back(added.error().message);
      continue;
    }
    if (const std::optional<WheelSpeed> wheel = odometer_.takeSpeed()) {
      applyWheelSpeed(*wheel, state, projection, tangent);
    }
  }
  pending_drive_.erase(pending_drive_.begin(), end);
  odometer_.checkStream(until_ns);
}

double TrackFusion::railSpeedShare(const TrackProjection& projection) const {
  // In a curve a point off the rail's centre line goes round on its own radius: the IMU
  // hanging below the rail and swung out by the cab goes faster than the drive on the outside
  // of a curve, slower on the inside (a 6 cm swing in a 100 m curve: 0.06 %, 3.5 cm over the
  // curve, decision 0020); a change of grade likewise. A share far from 1 would be an IMU
  // metres off a curve tighter than any rail's: it is bounded, so that a solution off its rail
  // cannot turn the comparison over.
  constexpr double kMostShare = 0.5;
  const Eigen::Vector2d curvature = map_.curvature_per_m(projection.chainage_m);
  const double share =
      1.0 - curvature.dot(Eigen::Vector2d(projection.cross_track_m, projection.vertical_m));
  return std::clamp(share, 1.0 - kMostShare, 1.0 + kMostShare);
}

void TrackFusion::applyWheelSpeed(const WheelSpeed& wheel, const EarthNavState& state,
                                  const TrackProjection& projection,
                                  const Eigen::Vector3d& tangent) {
  // The wheel counts (1 + k) (1 + c G) times the rail's speed, G gravity's pull along the rail
  // (a grade's creep lasts as long as the grade), plus slip: with the errors dk =
  // k_estimated - k and dc likewise, the navigation's speed less the wheel's corrected one is
  // t' dv + v dk + v G dc. The slip the creep state leaves, and the acceleration's creep, which
  // passes with it, grow with the traction T and are allowed for as noise. A creep state for
  // the acceleration took the accelerometer's bias for creep (decision 0020).
  const double pull = kStandardGravity_mps2 * std::sin(std::atan(map_.grade(latest_.chainage_m)));
  const double traction = windowAcceleration_mps2(tangent) + pull;
  const double scale =
      (1.0 + odometer_errors_.scale) * (1.0 + odometer_errors_.creep_per_mps2 * pull);
  const double rail_speed = wheel.speed_mps / scale;
  const std::optional<double> imu_speed = speedAt(wheel.middle_ns, state, tangent);
  if (!imu_speed) return;
  const double share = railSpeedShare(projection);
  const double navigation_speed = *imu_speed / share;
  const double innovation = navigation_speed - rail_speed;
  const OdometerConfig& c = config_.odometer;
  const double slip = (c.slip_fraction + c.slip_per_mps2 * std::abs(traction)) * rail_speed;
  const double variance = wheel.variance_m2ps2 / (scale * scale) + slip * slip;
  MeasurementJacobian<1> velocity = MeasurementJacobian<1>::Zero();
  velocity.block<1, 3>(0, kVelocity) = tangent.transpose() / share;
  const FilterJacobian<1> jacobian =
      withOdometer<1>(velocity, Eigen::RowVector2d(rail_speed, rail_speed * pull));
  const bool agreed =
      excluded(odometer_.status())
          ? filter_->judge<1>(scalar(innovation), jacobian, scalar(variance), kWheelSpeedGate)
                .accepted
          : filter_->update<1>(scalar(innovation), jacobian, scalar(variance), kWheelSpeedGate)
                .accepted;
  odometer_.judge(wheel, agreed, navigation_speed);
}

double TrackFusion::alongTrackSigma(int block, const Eigen::Vector3d& tangent) const {
  const FilterMatrix& p = filter_->covariance();
  return std::sqrt(tangent.dot(p.block<3, 3>(block, block) * tangent));
}

bool TrackFusion::standingStill(double speed_mps, double sigma_speed_mps,
                                double acceleration_mps2) const {
  // No steady acceleration along the rail (a quiet cab braking steadily shows as little spread
  // as a standing one), and a speed whose interval at the integrity risk lies below the
  // slowest creep: the IMU cannot tell a steady crawl from standing, the filter's speed can.
  return std::abs(acceleration_mps2) < config_.still_acceleration_mps2 &&
         std::abs(speed_mps) + protection_.quantile() * sigma_speed_mps < config_.slowest_creep_mps;
}

bool TrackFusion::steady(double speed_mps, double acceleration_mps2) const {
  // Slow, and no mean acceleration along the rail: standing, or creeping steadily. Either way
  // the acceleration along the rail is zero, whatever the speed the IMU cannot prove.
  return std::abs(speed_mps) < kSteadyCreeps * config_.slowest_creep_mps &&
         std::abs(acceleration_mps2) < config_.still_acceleration_mps2;
}

void TrackFusion::takeZeroAcceleration(const EarthNavState& state, const Eigen::Vector3d& f_n,
                                       double dt_s, const Eigen::Vector3d& tangent) {
  // The IMU's acceleration along the rail over this update is its error: tilt, bias and the
  // rest of the velocity error's dynamics, H = t' F_v. Its noise is the accelerometer's white
  // noise over the update and what a steady crane may still do, the detector's threshold.
  const Geodetic& at = state.position;
  const Eigen::Vector3d g_n(0.0, 0.0, -normalGravity_mps2(at.lat_rad, at.h_m));
  const ErrorMatrix dynamics = errorDynamics(state, f_n);
  MeasurementJacobian<1> jacobian = tangent.transpose() * dynamics.middleRows<3>(kVelocity);
  const double white = imu_.velocity_random_walk * imu_.velocity_random_walk / dt_s;
  const double steady = config_.still_acceleration_mps2 * config_.still_acceleration_mps2;
  filter_->update<1>(scalar((f_n + g_n).dot(tangent)), jacobian, scalar(white + steady),
                     kZeroVelocityGate);
}

bool TrackFusion::takeZeroVelocity(const EarthNavState& state, const Eigen::Vector3d& tangent) {
  // Along the rail only: across and up the swinging cab moves while the crane stands. A speed
  // the filter does not believe to be zero means the crane moves: it is not held.
  MeasurementJacobian<1> jacobian = MeasurementJacobian<1>::Zero();
  jacobian.block<1, 3>(0, kVelocity) = tangent.transpose();
  const double variance = config_.zero_velocity_sigma_mps * config_.zero_velocity_sigma_mps;
  return filter_
      ->update<1>(scalar(state.v_n.dot(tangent)), jacobian, scalar(variance), kZeroVelocityGate)
      .accepted;
}

void TrackFusion::applyRailConstraints(const EarthNavState& state,
                                       const TrackProjection& projection) {
  const Eigen::Matrix3d rail = map_.railFrame(projection.chainage_m);
  const Eigen::Matrix3d rail_per_m = map_.railFramePerMetre(projection.chainage_m);
  const Eigen::Matrix3d chord = map_.chordFrame(projection.chainage_m);
  const Eigen::Vector2d offsets(projection.cross_track_m, projection.vertical_m + config_.hang_m);
  // The constraints are the rail's geometry: they hold always, so they are not gated.
  const double kNoGate = std::numeric_limits<double>::infinity();
  filter_->update<2>(offsets, trackConstraintJacobian(chord.col(1), chord.col(2)),
                     offsetNoise(rail, rail_per_m), kNoGate);
  const Eigen::Vector2d across(state.v_n.dot(rail.col(1)), state.v_n.dot(rail.col(2)));
  const Eigen::Matrix2d velocity_noise =
      Eigen::Vector2d(config_.across_velocity_sigma_mps * config_.across_velocity_sigma_mps,
                      config_.vertical_velocity_sigma_mps * config_.vertical_velocity_sigma_mps)
          .asDiagonal();
  filter_->update<2>(across, railVelocityJacobian(rail, rail_per_m, chord.col(0), state.v_n),
                     velocity_noise, kNoGate);
}

Eigen::Matrix2d TrackFusion::offsetNoise(const Eigen::Matrix3d& rail,
                                         const Eigen::Matrix3d& rail_per_m) const {
  // The offsets are linear in an error along the rail only to first order. What they miss in
  // a curve (k s^2 / 2, well under a millimetre for a fibre-optic unit between tags) made a
  // tactical MEMS unit metres unsure along a 100 m curve read its offsets as chainage
  // (decision 0035).
  const Eigen::Vector3d tangent = rail.col(0);
  const double along_variance =
      tangent.dot(filter_->covariance().block<3, 3>(kPosition, kPosition) * tangent);
  const Eigen::Vector2d curvature = curvatureOf(rail, rail_per_m);
  const Eigen::Vector2d sigmas(config_.cross_track_sigma_m, config_.vertical_sigma_m);
  return Eigen::Matrix2d(sigmas.array().square().matrix().asDiagonal()) +
         curveOffsetsMeanSquare_m2(curvature, along_variance);
}

void TrackFusion::applyFix(const RfidFix& fix, const EarthNavState& state) {
  // The fix is of the past: the pass was found in its reads' frame, which no correction moves,
  // so the solution now puts it the corrections fed back so far further on. Its error then is
  // the error now less the velocity error over the time between.
  const double innovation =
      fix.navigation_chainage_m + along_track_correction_m_ - fix.imu_chainage_m;
  // For the record, the navigation's chainage at the pass as it stood then.
  RfidFix at_pass = fix;
  double correction_then = along_track_correction_m_;
  for (auto it = corrections_.rbegin(); it != corrections_.rend() && it->t_ns > fix.t_ns; ++it) {
    correction_then = it->along_track_m;
  }
  at_pass.navigation_chainage_m += correction_then;
  const Eigen::Vector3d tangent = map_.tangent(fix.imu_chainage_m);
  const double age_s = secondsFromNanoseconds(state.t_ns - fix.t_ns);
  MeasurementJacobian<1> jacobian = alongTrackJacobian(tangent);
  jacobian.block<1, 3>(0, kVelocity) = -age_s * tangent.transpose();
  const Eigen::Matrix<double, 1, 1> noise = scalar(fix.sigma_m * fix.sigma_m);

  FixRecord record{at_pass, state.t_ns,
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
    // next fix that agrees on its own. Within the fixes' own noise only: allowing for the
    // navigation's drift between them let a tag surveyed 1 m wrong and the next one agree
    // (decision 0018).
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
  fused.chainage_m = map_.project(state.position, latest_.chainage_m).chainage_m;
  const Eigen::Vector3d tangent = map_.tangent(fused.chainage_m);
  fused.speed_mps = state.v_n.dot(tangent);
  fused.sigma_chainage_m = alongTrackSigma(kPosition, tangent);
  fused.sigma_speed_mps = alongTrackSigma(kVelocity, tangent);
  fused.protection_level_m = protection_.of(fused.sigma_chainage_m);
  fused.odometer = odometer_.status();
  fused.brake_applied = odometer_.brakeApplied();
  fused.odometer_errors = odometer_errors_;
  const Eigen::Matrix2d odometer = filter_->odometerCovariance();
  fused.sigma_odometer_errors = {std::sqrt(odometer(0, 0)), std::sqrt(odometer(1, 1))};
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

void TrackFusion::addDrive(const DriveReading& reading) {
  // Kept before the start too: which readings a live service has received when the alignment
  // ends depends on thread timing, and the start keeps those after its time, so that a replay
  // of the same inputs fuses the same readings.
  const auto later = [](const DriveReading& a, const DriveReading& b) { return a.t_ns < b.t_ns; };
  pending_drive_.insert(
      std::upper_bound(pending_drive_.begin(), pending_drive_.end(), reading, later), reading);
}

std::vector<std::string> TrackFusion::takeDriveErrors() {
  return std::exchange(drive_errors_, {});
}

void TrackFusion::takeReadsUntil(std::int64_t t_ns) {
  auto end = pending_reads_.begin();
  for (; end != pending_reads_.end() && end->t_ns <= t_ns; ++end) {
    passes_.addRead(*end, chainageAt(end->t_ns) - along_track_correction_m_);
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
