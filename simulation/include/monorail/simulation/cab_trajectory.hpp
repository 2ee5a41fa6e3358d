#pragma once
// The truth of a simulated run: where the driver's cab (and the IMU at its centre of mass) is,
// how it is turned, and what a perfect IMU in it measures.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/jet.hpp"
#include "monorail/navigation/strapdown.hpp"
#include "monorail/simulation/crane_dynamics.hpp"
#include "monorail/simulation/speed_profile.hpp"
#include "monorail/simulation/track_geometry.hpp"
#include "monorail/simulation/track_irregularity.hpp"

namespace monorail::simulation {

/// The crane's vibration along a run: the multi-body model integrated at fixed steps, read
/// back between steps by cubic Hermite interpolation of each coordinate and its rate, so that
/// positions, rates and accelerations are one consistent piecewise polynomial. One thread at a
/// time: it remembers the last track input.
class CabVibration {
 public:
  static constexpr double kStep_s = 1e-3;  ///< 1 kHz, the knots of the interpolation

  /// Integrates from t = 0 to `duration_s`, the crane starting at rest on the track. The
  /// motion must be known that far (a closed loop extends both as it goes).
  CabVibration(const CraneParameters& parameters, const TrackIrregularity& vertical,
               const TrackIrregularity& lateral, const navigation::TrackMotion& motion,
               double duration_s);

  /// Integrates on to t_s (the motion must be known that far).
  void extendTo(double t_s);
  /// Lets go of the knots before t_s, for a run read as it goes: a crane-hour's knots would
  /// be 460 MB.
  void forgetBefore(double t_s);
  /// One generalised coordinate (CraneState::k...) at t, with its derivatives; t not before
  /// what forgetBefore() let go of (std::logic_error).
  navigation::Jet coordinate(int index, double t_s) const;

 private:
  TrackInput input(double t_s) const;
  /// The last input, by chainage and speed: a standing crane meets the same track.
  mutable std::optional<std::pair<navigation::Jet, TrackInput>> last_input_;
  /// The knot of time k kStep_s.
  const CraneState& knot(std::size_t k) const { return knots_[k - first_knot_]; }
  std::size_t lastKnot() const { return first_knot_ + knots_.size() - 1; }
  CraneParameters parameters_;
  CraneDynamics dynamics_;
  const TrackIrregularity& vertical_;
  const TrackIrregularity& lateral_;
  const navigation::TrackMotion& motion_;
  std::deque<CraneState> knots_;
  std::size_t first_knot_ = 0;  ///< the time index of knots_.front()
};

/// The cab's kinematics in the anchor's ENU frame a (fixed to the Earth).
struct CabKinematics {
  Eigen::Matrix3d c_ab;        ///< body to anchor ENU
  Eigen::Vector3d omega_ab_b;  ///< rad/s, body relative to a (= to the Earth), in b
  Eigen::Vector3d p_a;         ///< m
  Eigen::Vector3d v_a;         ///< m/s
  Eigen::Vector3d a_a;         ///< m/s^2, relative to a
};

/// A classical coning motion laid over the cab's attitude, as the paper's section 4 case does
/// ("the angular frequency of cone motion is pi/10").
struct ConingOverlay {
  double half_angle_rad = 0.0;
  double rate_radps = 0.0;
  double start_s = 0.0;  ///< the cone opens from here ...
  double ramp_s = 0.0;   ///< ... to its full angle over this long, as a raised cosine
};

/// A swing the cab keeps whatever the crane does (the roadway's ventilation, a door slammed,
/// the driver climbing in): the hanging cab rolls about the rail's axis as a pendulum, the IMU
/// moving on the arc `hang_m` below it. The drive unit, and the rail point, stay where they are.
struct SwayOverlay {
  double amplitude_rad = 0.0;
  double period_s = 3.0;
};

/// One thread at a time: at() remembers the last chainage's pose.
class CabTrajectory {
 public:
  /// `vibration` may be null for a run on a perfect track; the cab's centre of mass hangs
  /// `hang_m` below the rail's centre line, from a driving unit of `wheelbase_m`.
  CabTrajectory(const TrackGeometry& geometry, const navigation::TrackMotion& motion,
                const CabVibration* vibration, double hang_m, double wheelbase_m,
                const ConingOverlay& coning = {}, const SwayOverlay& sway = {});

  CabKinematics at(double t_s) const;
  /// The navigation truth: geodetic position, ENU velocity and q_nb.
  navigation::EarthNavState truth(std::int64_t t_ns) const;
  double chainage_m(double t_s) const { return motion_.chainage(t_s).value; }
  double speed_mps(double t_s) const { return motion_.chainage(t_s).first; }
  const TrackGeometry& geometry() const { return geometry_; }

 private:
  const TrackGeometry& geometry_;
  const navigation::TrackMotion& motion_;
  const CabVibration* vibration_;
  double hang_m_;
  double wheelbase_m_;
  /// The sway's roll angle with its rates.
  navigation::Jet swayAngle(double t_s) const;
  ConingOverlay coning_;
  SwayOverlay sway_;
  /// The rail's pose at the last chainage asked: a standing crane, half of most runs, asks the
  /// same thirty times a sample.
  TrackPose poseAt(const navigation::Jet& s_m) const;
  mutable std::optional<std::pair<navigation::Jet, TrackPose>> last_pose_;
};

/// A perfect IMU at the cab's centre of mass: increments of body rate (Earth rate included)
/// and specific force (gravity and Coriolis included), by two-point Gauss-Legendre
/// quadrature over each 1 ms piece between the vibration's knots. Gravity is taken once per
/// sample, where the cab is at its middle: over the 2 cm a sample spans at 2 m/s, normal
/// gravity changes by 6e-8 m/s^2, and taken at the middle even that cancels to first order.
class ImuSynthesizer {
 public:
  explicit ImuSynthesizer(const CabTrajectory& trajectory);
  navigation::ImuSample sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
  /// Normal gravity where the cab is at t_s, in the anchor's frame.
  Eigen::Vector3d gravity_a(double t_s) const;
  /// Body rate and specific force at one instant, with gravity `g_a` there.
  void measure(double t_s, const Eigen::Vector3d& g_a, Eigen::Vector3d& omega_ib_b,
               Eigen::Vector3d& f_b) const;

 private:
  const CabTrajectory& trajectory_;
  Eigen::Vector3d omega_ie_a_;
};

/// The exact per-update quantities that coning and sculling compensation approximate, from
/// the truth: the rotation vector of b(k) relative to b(k-1) in inertial space, and the
/// specific-force velocity increment resolved in b(k-1).
class CompensationReference {
 public:
  CompensationReference(const CabTrajectory& trajectory, const ImuSynthesizer& imu);
  Eigen::Vector3d rotationVector(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
  Eigen::Vector3d velocityIncrement(std::int64_t t_start_ns, std::int64_t t_end_ns) const;

 private:
  /// Body to inertial (the ECEF axes at t = 0) at t.
  Eigen::Matrix3d inertialFromBody(double t_s) const;
  const CabTrajectory& trajectory_;
  const ImuSynthesizer& imu_;
  Eigen::Matrix3d ecef_from_anchor_;
};

}  // namespace monorail::simulation
