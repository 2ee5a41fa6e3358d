#include "monorail/simulation/cab_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "monorail/navigation/rotation.hpp"

namespace monorail::simulation {

namespace {

using C = CraneState;

// Two-point Gauss-Legendre, exact to degree 3: over a 1 ms piece the vibration is a cubic
// Hermite, its rates and accelerations of lower degree; what is left above degree 3 are products
// of its milliradians with its accelerations (decision 0028).
constexpr std::array<double, 2> kNodes{-0.5773502691896258, 0.5773502691896258};
constexpr std::array<double, 2> kWeights{1.0, 1.0};

navigation::JetMatrix3 eulerMatrix(const navigation::Jet& roll, const navigation::Jet& pitch,
                                   const navigation::Jet& yaw) {
  // Rz(yaw) Ry(-pitch) Rx(roll), the body convention, multiplied out.
  const navigation::Jet cr = cos(roll), sr = sin(roll);
  const navigation::Jet cp = cos(pitch), sp = sin(pitch);
  const navigation::Jet cy = cos(yaw), sy = sin(yaw);
  navigation::JetMatrix3 c;
  c << cy * cp, -cy * sp * sr - sy * cr, -cy * sp * cr + sy * sr,  //
      sy * cp, -sy * sp * sr + cy * cr, -sy * sp * cr - cy * sr,   //
      sp, cp * sr, cp * cr;
  return c;
}

/// The classical coning attitude [cos a/2, sin a/2 cos Wt, sin a/2 sin Wt, 0] as a rotation
/// matrix of Jets in time, its angle opened smoothly (identity without an overlay).
navigation::JetMatrix3 coningMatrix(const ConingOverlay& coning, double t_s) {
  const double into = t_s - coning.start_s;
  navigation::Jet envelope(into >= coning.ramp_s ? 1.0 : 0.0);
  if (into > 0.0 && into < coning.ramp_s) {
    const double k = std::numbers::pi / coning.ramp_s;
    envelope = navigation::Jet(0.5 * (1.0 - std::cos(k * into)), 0.5 * k * std::sin(k * into),
                               0.5 * k * k * std::cos(k * into));
  }
  const navigation::Jet half_angle = 0.5 * coning.half_angle_rad * envelope;
  const navigation::Jet wt(coning.rate_radps * t_s, coning.rate_radps, 0.0);
  const navigation::Jet w = cos(half_angle);
  const navigation::Jet x = sin(half_angle) * cos(wt);
  const navigation::Jet y = sin(half_angle) * sin(wt);
  // Rotation matrix of the unit quaternion (w, x, y, 0).
  navigation::JetMatrix3 c;
  c << navigation::Jet(1.0) - 2.0 * y * y, 2.0 * x * y, 2.0 * w * y,  //
      2.0 * x * y, navigation::Jet(1.0) - 2.0 * x * x, -2.0 * w * x,  //
      -2.0 * w * y, 2.0 * w * x, navigation::Jet(1.0) - 2.0 * (x * x + y * y);
  return c;
}

Eigen::Matrix3d values(const navigation::JetMatrix3& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m(i, j).value;
  return out;
}

Eigen::Matrix3d rates(const navigation::JetMatrix3& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m(i, j).first;
  return out;
}

}  // namespace

CabVibration::CabVibration(const CraneParameters& parameters, const TrackIrregularity& vertical,
                           const TrackIrregularity& lateral, const navigation::TrackMotion& motion,
                           double duration_s)
    : parameters_(parameters),
      dynamics_(parameters),
      vertical_(vertical),
      lateral_(lateral),
      motion_(motion) {
  CraneState state;
  // At rest on the track, in equilibrium: the unit where the wheels hold it, turned to the
  // chord of its guide wheels, and the cab hanging straight below it.
  const TrackInput start = input(0.0);
  state.x(C::kCabHeave) = state.x(C::kUnitHeave) = start.z3_m;
  state.x(C::kUnitSway) = state.x(C::kCabSway) = 0.5 * (start.y3_front_m + start.y3_rear_m);
  state.x(C::kUnitYaw) = state.x(C::kCabYaw) =
      (start.y3_front_m - start.y3_rear_m) / (2.0 * parameters.guide_half_base_m);
  knots_.push_back(state);
  extendTo(duration_s);
}

TrackInput CabVibration::input(double t_s) const {
  const navigation::Jet s = motion_.chainage(t_s);
  if (!last_input_ || last_input_->first.value != s.value || last_input_->first.first != s.first) {
    last_input_.emplace(s, trackInput(parameters_, vertical_, lateral_, s.value, s.first));
  }
  return last_input_->second;
}

void CabVibration::extendTo(double t_s) {
  while (static_cast<double>(lastKnot()) * kStep_s < t_s) {
    const double t = static_cast<double>(lastKnot()) * kStep_s;
    knots_.push_back(dynamics_.step(knots_.back(), input(t), input(t + 0.5 * kStep_s),
                                    input(t + kStep_s), kStep_s));
  }
}

void CabVibration::forgetBefore(double t_s) {
  const double before = std::floor(t_s / kStep_s);
  while (knots_.size() > 2 && static_cast<double>(first_knot_ + 1) <= before) {
    knots_.pop_front();
    ++first_knot_;
  }
}

navigation::Jet CabVibration::coordinate(int index, double t_s) const {
  const double last_piece = static_cast<double>(lastKnot() - 1);
  const double position = std::clamp(t_s / kStep_s, 0.0, last_piece);
  if (position < static_cast<double>(first_knot_)) {
    throw std::logic_error("CabVibration: t = " + std::to_string(t_s) +
                           " s lies before the knots kept");
  }
  const auto k = std::min(static_cast<std::size_t>(position), lastKnot() - 1);
  const double tau = position - static_cast<double>(k);
  const double h = kStep_s;
  const double x0 = knot(k).position(index);
  const double v0 = knot(k).rate(index) * h;
  const double x1 = knot(k + 1).position(index);
  const double v1 = knot(k + 1).rate(index) * h;
  // Cubic Hermite basis and its derivatives in tau.
  const double t2 = tau * tau;
  const double t3 = t2 * tau;
  const double value = (2 * t3 - 3 * t2 + 1) * x0 + (t3 - 2 * t2 + tau) * v0 +
                       (-2 * t3 + 3 * t2) * x1 + (t3 - t2) * v1;
  const double first = (6 * t2 - 6 * tau) * x0 + (3 * t2 - 4 * tau + 1) * v0 +
                       (-6 * t2 + 6 * tau) * x1 + (3 * t2 - 2 * tau) * v1;
  const double second =
      (12 * tau - 6) * x0 + (6 * tau - 4) * v0 + (-12 * tau + 6) * x1 + (6 * tau - 2) * v1;
  return {value, first / h, second / (h * h)};
}

CabTrajectory::CabTrajectory(const TrackGeometry& geometry, const navigation::TrackMotion& motion,
                             const CabVibration* vibration, double hang_m, double wheelbase_m,
                             const ConingOverlay& coning, const SwayOverlay& sway)
    : geometry_(geometry),
      motion_(motion),
      vibration_(vibration),
      hang_m_(hang_m),
      wheelbase_m_(wheelbase_m),
      coning_(coning),
      sway_(sway) {}

navigation::Jet CabTrajectory::swayAngle(double t_s) const {
  if (sway_.amplitude_rad == 0.0) return navigation::Jet(0.0);
  const double w = 2.0 * std::numbers::pi / sway_.period_s;
  const double s = std::sin(w * t_s);
  return sway_.amplitude_rad * navigation::Jet(s, w * std::cos(w * t_s), -w * w * s);
}

TrackPose CabTrajectory::poseAt(const navigation::Jet& s_m) const {
  if (!last_pose_ || last_pose_->first.value != s_m.value || last_pose_->first.first != s_m.first ||
      last_pose_->first.second != s_m.second) {
    last_pose_.emplace(s_m, geometry_.pose(s_m, wheelbase_m_));
  }
  return last_pose_->second;
}

CabKinematics CabTrajectory::at(double t_s) const {
  const TrackPose pose = poseAt(motion_.chainage(t_s));
  const auto vibration = [&](int index) {
    return vibration_ != nullptr ? vibration_->coordinate(index, t_s) : navigation::Jet(0.0);
  };
  // The cab hangs below the rail and moves on its suspension in the track frame, and swings
  // about the rail on the arc of its hang.
  const navigation::Jet sway = swayAngle(t_s);
  navigation::JetVector3 offset_t;
  offset_t << navigation::Jet(0.0), vibration(C::kCabSway) + hang_m_ * sin(sway),
      vibration(C::kCabHeave) - hang_m_ * cos(sway);
  const navigation::JetVector3 p_a = pose.p_a + pose.c_at * offset_t;
  navigation::JetMatrix3 c_ab =
      pose.c_at *
      eulerMatrix(vibration(C::kCabRoll) + sway, vibration(C::kCabPitch), vibration(C::kCabYaw));
  if (coning_.half_angle_rad != 0.0) c_ab = c_ab * coningMatrix(coning_, t_s);
  CabKinematics out;
  out.c_ab = values(c_ab);
  // C' = C [omega x]: the body rate is the axial vector of C^T C'.
  const Eigen::Matrix3d omega_skew = out.c_ab.transpose() * rates(c_ab);
  out.omega_ab_b = 0.5 * Eigen::Vector3d(omega_skew(2, 1) - omega_skew(1, 2),
                                         omega_skew(0, 2) - omega_skew(2, 0),
                                         omega_skew(1, 0) - omega_skew(0, 1));
  for (int axis = 0; axis < 3; ++axis) {
    out.p_a(axis) = p_a(axis).value;
    out.v_a(axis) = p_a(axis).first;
    out.a_a(axis) = p_a(axis).second;
  }
  return out;
}

navigation::EarthNavState CabTrajectory::truth(std::int64_t t_ns) const {
  const CabKinematics k = at(navigation::secondsFromNanoseconds(t_ns));
  navigation::EarthNavState state;
  state.t_ns = t_ns;
  state.position = geometry_.geodetic(k.p_a);
  const Eigen::Matrix3d c_na = geometry_.localFromAnchor(state.position);
  state.v_n = c_na * k.v_a;
  state.q_nb = Eigen::Quaterniond(c_na * k.c_ab).normalized();
  return state;
}

ImuSynthesizer::ImuSynthesizer(const CabTrajectory& trajectory) : trajectory_(trajectory) {
  const double lat = trajectory.geometry().anchor().lat_rad;
  // Earth rate is constant in any Earth-fixed frame; in the anchor's ENU frame it is this.
  omega_ie_a_ = {0.0, navigation::wgs84::kEarthRate_radps * std::cos(lat),
                 navigation::wgs84::kEarthRate_radps * std::sin(lat)};
}

Eigen::Vector3d ImuSynthesizer::gravity_a(double t_s) const {
  const navigation::Geodetic position = trajectory_.geometry().geodetic(trajectory_.at(t_s).p_a);
  const Eigen::Matrix3d c_an = trajectory_.geometry().localFromAnchor(position).transpose();
  return c_an *
         Eigen::Vector3d(0.0, 0.0, -navigation::normalGravity_mps2(position.lat_rad, position.h_m));
}

void ImuSynthesizer::measure(double t_s, const Eigen::Vector3d& g_a, Eigen::Vector3d& omega_ib_b,
                             Eigen::Vector3d& f_b) const {
  const CabKinematics k = trajectory_.at(t_s);
  const Eigen::Matrix3d c_ba = k.c_ab.transpose();
  omega_ib_b = c_ba * omega_ie_a_ + k.omega_ab_b;
  // Specific force = acceleration relative to inertial space minus gravitation; in an Earth-
  // fixed frame with normal gravity (which holds the centrifugal term): a + 2 omega x v - g.
  f_b = c_ba * (k.a_a + 2.0 * omega_ie_a_.cross(k.v_a) - g_a);
}

navigation::ImuSample ImuSynthesizer::sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const {
  navigation::ImuSample out;
  out.t_ns = t_end_ns;
  // Pieces end on the vibration's knots (multiples of 1 ms), where its accelerations jump.
  constexpr std::int64_t kKnot_ns = 1'000'000;
  const Eigen::Vector3d g_a =
      gravity_a(0.5 * navigation::secondsFromNanoseconds(t_start_ns + t_end_ns));
  std::int64_t piece_start = t_start_ns;
  while (piece_start < t_end_ns) {
    const std::int64_t next_knot = (piece_start / kKnot_ns + 1) * kKnot_ns;
    const std::int64_t piece_end = std::min(next_knot, t_end_ns);
    const double a = navigation::secondsFromNanoseconds(piece_start);
    const double half = 0.5 * navigation::secondsFromNanoseconds(piece_end - piece_start);
    for (std::size_t i = 0; i < kNodes.size(); ++i) {
      Eigen::Vector3d omega_ib_b;
      Eigen::Vector3d f_b;
      measure(a + half * (1.0 + kNodes[i]), g_a, omega_ib_b, f_b);
      out.dtheta_b += kWeights[i] * half * omega_ib_b;
      out.dv_b += kWeights[i] * half * f_b;
    }
    piece_start = piece_end;
  }
  return out;
}

CompensationReference::CompensationReference(const CabTrajectory& trajectory,
                                             const ImuSynthesizer& imu)
    : trajectory_(trajectory),
      imu_(imu),
      ecef_from_anchor_(trajectory.geometry().ecefFromAnchor()) {}

Eigen::Matrix3d CompensationReference::inertialFromBody(double t_s) const {
  // The Earth turns about its axis, ECEF's z: C_ie(t) = Rz(omega_ie t).
  const Eigen::Matrix3d c_ie =
      Eigen::AngleAxisd(navigation::wgs84::kEarthRate_radps * t_s, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  return c_ie * ecef_from_anchor_ * trajectory_.at(t_s).c_ab;
}

Eigen::Vector3d CompensationReference::rotationVector(std::int64_t t_start_ns,
                                                      std::int64_t t_end_ns) const {
  const Eigen::Matrix3d c_start = inertialFromBody(navigation::secondsFromNanoseconds(t_start_ns));
  const Eigen::Matrix3d c_end = inertialFromBody(navigation::secondsFromNanoseconds(t_end_ns));
  return navigation::rotationVectorFromQuaternion(Eigen::Quaterniond(c_start.transpose() * c_end));
}

Eigen::Vector3d CompensationReference::velocityIncrement(std::int64_t t_start_ns,
                                                         std::int64_t t_end_ns) const {
  // int C_b(k-1)b(t) f_b(t) dt by the synthesizer's quadrature, on the same 1 ms pieces.
  const Eigen::Matrix3d c_start_transposed =
      inertialFromBody(navigation::secondsFromNanoseconds(t_start_ns)).transpose();
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  constexpr std::int64_t kKnot_ns = 1'000'000;
  const Eigen::Vector3d g_a =
      imu_.gravity_a(0.5 * navigation::secondsFromNanoseconds(t_start_ns + t_end_ns));
  for (std::int64_t piece = t_start_ns; piece < t_end_ns;) {
    const std::int64_t piece_end = std::min((piece / kKnot_ns + 1) * kKnot_ns, t_end_ns);
    const double a = navigation::secondsFromNanoseconds(piece);
    const double half = 0.5 * navigation::secondsFromNanoseconds(piece_end - piece);
    for (std::size_t i = 0; i < kNodes.size(); ++i) {
      const double t = a + half * (1.0 + kNodes[i]);
      Eigen::Vector3d omega_ib_b;
      Eigen::Vector3d f_b;
      imu_.measure(t, g_a, omega_ib_b, f_b);
      total += kWeights[i] * half * (c_start_transposed * inertialFromBody(t)) * f_b;
    }
    piece = piece_end;
  }
  return total;
}

}  // namespace monorail::simulation
