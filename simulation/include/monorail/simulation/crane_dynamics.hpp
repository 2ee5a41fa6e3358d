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
// Lateral plane with roll and yaw, the same way: y1 (cab sway at its centre of mass), gamma
// (cab roll), psi1 (cab yaw), y2 and psi2 (driving unit sway and yaw). Two guide wheels in front
// and two behind, half a guide base either side of the unit's centre (k4, c4 each), hold it on
// the track's lateral irregularity there; the hanger links, two fore at a1 and two aft at a2
// (k5y, c5y each laterally), sit `mount_height_m` above the cab's centre of mass, so sway and
// roll couple as in a pendulum and gravity restores the hanging cab.
#include <Eigen/Core>

#include "monorail/navigation/result.hpp"

namespace monorail::simulation {

/// Defaults for a DC280-160Y class diesel monorail crane; the paper gives no values, so each
/// is an assumption stated beside it. The mount arms were fitted to the paper's Figures 12 and
/// 13: on the crane's default track (level 6, corner n00 = 0.05 1/m, lateral level 3) at 2 m/s
/// five seeds give a cab heave of -0.157..-0.193 m to 0.175..0.220 m and a pitch of
/// -1.12..-1.30 deg to 1.12..1.40 deg (paper: -0.18..0.19 m, -1.1..1.6 deg). The price, stated
/// plainly: level 6 is far rougher than a steel beam, and the cab's vertical acceleration is
/// about 5 m/s^2 RMS.
struct CraneParameters {
  double cab_mass_kg = 1200.0;            ///< m1: a steel driver's cab with driver and desk
  double driving_unit_mass_kg = 1500.0;   ///< m2: frame, 2 driving wheel pairs, motors, brakes
  double cab_pitch_inertia_kgm2 = 950.0;  ///< Jy: box 2.5 m long, 1.8 m high, uniform
  double cab_roll_inertia_kgm2 = 560.0;   ///< Jx: box 1.2 m wide, 1.8 m high, uniform
  double cab_yaw_inertia_kgm2 = 770.0;    ///< Jz: box 2.5 m long, 1.2 m wide, uniform
  double unit_yaw_inertia_kgm2 = 500.0;   ///< the driving unit as a 2 m long uniform bar
  double wheelbase_m = 1.2;               ///< span of the bearing wheel pairs along the track
  int bearing_wheel_pairs = 4;            ///< evenly over the wheelbase; they average the track
  double guide_half_base_m = 0.6;         ///< centre of the unit to the front (rear) guide wheels
  double fore_mount_arm_m = 1.1;          ///< a1: centre of mass to the fore hanger pair
  double aft_mount_arm_m = 0.4;           ///< a2: to the aft pair; seat, desk and door sit aft
  double mount_height_m = 1.1;            ///< from the cab's centre of mass up to the mounts
  double wheel_stiffness_npm = 4.0e6;     ///< k2: polyurethane bearing wheel, radial
  double wheel_damping_nspm = 4.0e3;      ///< c2
  double guide_stiffness_npm = 2.0e6;     ///< k4: guide wheel on the web, radial
  double guide_damping_nspm = 3.0e3;      ///< c4
  double mount_stiffness_npm = 1.2e5;     ///< k5: each of the rubber-bushed hanger links, vertical
  double mount_damping_nspm = 2.5e3;      ///< c5
  double mount_lateral_stiffness_npm = 4.0e4;  ///< k5y: each of the four hanger links, lateral
  double mount_lateral_damping_nspm = 1.5e3;   ///< c5y: each
  /// Friction in the hanger pins against the cab's swing relative to the unit, taken as 5 % of
  /// critical for the pendulum mode (0.40 Hz): 2 * 0.05 * sqrt(m g h (Jx + m h^2)).
  double mount_roll_damping_nmsprad = 510.0;
};

navigation::Result<navigation::Success> validate(const CraneParameters& parameters);

/// Track displacement under the driving unit at one instant, with rates of change: vertical
/// (z3, the mean under the bearing wheels) and lateral at the front and rear guide wheels.
struct TrackInput {
  double z3_m = 0.0;
  double z3_rate_mps = 0.0;
  double y3_front_m = 0.0;
  double y3_front_rate_mps = 0.0;
  double y3_rear_m = 0.0;
  double y3_rear_rate_mps = 0.0;
};

class TrackIrregularity;

/// What the driving unit meets at chainage s, moving at `speed_mps`: the vertical profile
/// averaged over its bearing wheels (which filters the short waves a single point would feel)
/// and the lateral profile at its guide wheels.
TrackInput trackInput(const CraneParameters& parameters, const TrackIrregularity& vertical,
                      const TrackIrregularity& lateral, double s_m, double speed_mps);

/// State of both planes: positions then velocities.
struct CraneState {
  static constexpr int kCabHeave = 0;
  static constexpr int kCabPitch = 1;
  static constexpr int kUnitHeave = 2;
  static constexpr int kCabSway = 3;
  static constexpr int kCabRoll = 4;
  static constexpr int kCabYaw = 5;
  static constexpr int kUnitSway = 6;
  static constexpr int kUnitYaw = 7;
  static constexpr int kCoordinates = 8;
  static_assert(kUnitYaw + 1 == kCoordinates);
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

}  // namespace monorail::simulation
