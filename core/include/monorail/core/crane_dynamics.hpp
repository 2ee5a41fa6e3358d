#pragma once
// The "track + driving unit + driver's cab" multi-body model of the paper's section 2.3, in the
// pitch plane (eq. 7), with the lateral/roll plane built the same way.
//
// Pitch plane, generalised coordinates z1 (cab heave), theta_c (cab pitch), z2 (driving unit
// heave); the track's vertical displacement z3 under the bearing wheels is the input:
//   m2 z2'' - 2k5 (zA - z2) - 2k5 (zB - z2) + 4k2 (z2 - z3)
//           - c5/2 (zA' - z2') - c5/2 (zB' - z2') + c2w (z2' - z3') = 0
//   m1 z1'' + 2k5 (zA - z2) + 2k5 (zB - z2) + c5/2 (zA' - z2') + c5/2 (zB' - z2') = 0
//   Jy theta'' + 2k5 a1 (zA - z2) - 2k5 a2 (zB - z2) + c5/2 a1 (zA' - z2') - c5/2 a2 (zB' - z2') =
//   0
// with zA = z1 + a1 theta, zB = z1 - a2 theta the cab's fore and aft mounts. The paper's
// garbled "c 2 3 4" wheel damping is read as the four bearing wheels' c2 in parallel, 4 c2,
// matching the stiffness 4 k2.
//
// Lateral/roll plane, the same way: y1 (cab sway at its centre of mass), gamma (cab roll about
// its centre of mass), y2 (driving unit sway); the guide wheels (k4, c4, four of them) hold the
// driving unit on the track's lateral irregularity y3; the mounts (k5y, c5y) sit a height
// `mount_height_m` above the cab's centre of mass, so sway and roll couple as in a pendulum,
// and gravity restores the hanging cab.
#include <Eigen/Core>

#include "monorail/core/result.hpp"

namespace monorail::core {

/// Defaults for a DC280-160Y class diesel monorail crane; the paper gives no values, so each
/// is an assumption stated beside it. Not yet fitted to the paper's Figures 12 and 13 (issue 3
/// is open): on the standard level-6 track at 2 m/s they give a cab heave of -0.45..0.44 m
/// absolute (-0.13..0.13 m relative to the track) and a pitch of -6.7..6.2 deg, with a
/// physically impossible 16 m/s^2 RMS cab acceleration from the track's short waves.
struct CraneParameters {
  double cab_mass_kg = 1200.0;            ///< m1: a steel driver's cab with driver and desk
  double driving_unit_mass_kg = 1500.0;   ///< m2: frame, 2 driving wheel pairs, motors, brakes
  double cab_pitch_inertia_kgm2 = 950.0;  ///< Jy: box 2.5 m long, 1.8 m high, uniform
  double cab_roll_inertia_kgm2 = 560.0;   ///< Jx: box 1.2 m wide, 1.8 m high, uniform
  double fore_mount_arm_m = 0.9;          ///< a1: centre of mass to the fore mount
  double aft_mount_arm_m = 0.6;           ///< a2: to the aft mount (the cab is not symmetric)
  double mount_height_m = 1.1;            ///< from the cab's centre of mass up to the mounts
  double wheel_stiffness_npm = 4.0e6;     ///< k2: polyurethane bearing wheel, radial
  double wheel_damping_nspm = 4.0e3;      ///< c2
  double guide_stiffness_npm = 2.0e6;     ///< k4: guide wheel on the web, radial
  double guide_damping_nspm = 3.0e3;      ///< c4
  double mount_stiffness_npm = 1.2e5;     ///< k5: each of the rubber-bushed hanger links, vertical
  double mount_damping_nspm = 2.5e3;      ///< c5
  double mount_lateral_stiffness_npm = 4.0e4;  ///< k5y: each hanger link, lateral
  double mount_lateral_damping_nspm = 1.5e3;   ///< c5y
};

Result<Success> validate(const CraneParameters& parameters);

/// Track displacement under the driving unit at one instant: vertical (z3) and lateral (y3),
/// with their rates of change.
struct TrackInput {
  double z3_m = 0.0;
  double z3_rate_mps = 0.0;
  double y3_m = 0.0;
  double y3_rate_mps = 0.0;
};

/// State of both planes: positions then velocities.
struct CraneState {
  static constexpr int kCabHeave = 0;
  static constexpr int kCabPitch = 1;
  static constexpr int kUnitHeave = 2;
  static constexpr int kCabSway = 3;
  static constexpr int kCabRoll = 4;
  static constexpr int kUnitSway = 5;
  static constexpr int kCoordinates = 6;
  static_assert(kUnitSway + 1 == kCoordinates);
  using Vector = Eigen::Matrix<double, 2 * kCoordinates, 1>;

  Vector x = Vector::Zero();  ///< [q; q'] in m, rad, m/s, rad/s
  double position(int coordinate) const { return x(coordinate); }
  double rate(int coordinate) const { return x(kCoordinates + coordinate); }
};

class CraneDynamics {
 public:
  explicit CraneDynamics(const CraneParameters& parameters);

  /// [q'; q''] for a state and a track input.
  CraneState::Vector derivative(const CraneState::Vector& x, const TrackInput& input) const;
  /// The generalised accelerations q'' alone, for the IMU's specific force and angular rate.
  Eigen::Matrix<double, CraneState::kCoordinates, 1> accelerations(const CraneState& state,
                                                                   const TrackInput& input) const;
  /// One classical Runge-Kutta step of dt_s with the inputs at its start, middle and end.
  CraneState step(const CraneState& state, const TrackInput& start, const TrackInput& middle,
                  const TrackInput& end, double dt_s) const;

 private:
  CraneParameters p_;
};

}  // namespace monorail::core
