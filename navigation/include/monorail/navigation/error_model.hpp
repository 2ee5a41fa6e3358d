#pragma once
// The 15-state error model of the strapdown for the track-constrained filter: how errors of
// attitude, velocity, position and sensor biases grow, and how each measurement sees them.
//
// Errors are "navigation minus truth": C_nb_nav = (I - [phi x]) C_nb (phi in n, ENU), dv_n,
// dp_n in metres along East, North, Up, and the residual gyro and accelerometer biases in b.
// Measurement rows take the same form: (what the navigation predicts) - (what was measured)
// = H dx + noise.
#include <Eigen/Core>

#include "monorail/navigation/strapdown.hpp"

namespace monorail::navigation {

namespace error_state {
inline constexpr int kAttitude = 0;
inline constexpr int kVelocity = 3;
inline constexpr int kPosition = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
inline constexpr int kSize = 15;
static_assert(kAccelBias + 3 == kSize);
}  // namespace error_state

using ErrorVector = Eigen::Matrix<double, error_state::kSize, 1>;
using ErrorMatrix = Eigen::Matrix<double, error_state::kSize, error_state::kSize>;
template <int kRows>
using MeasurementJacobian = Eigen::Matrix<double, kRows, error_state::kSize>;

/// Continuous-time error dynamics F at a state with specific force f_n (Groves eq. 14.64 with
/// phi = -psi, position in local metres; the gravity gradient couples height to vertical
/// acceleration as 2 g / R).
ErrorMatrix errorDynamics(const EarthNavState& state, const Eigen::Vector3d& f_n);

/// The state with an error laid on it: what a navigation off by dx would say.
EarthNavState withError(const EarthNavState& truth, const ErrorVector& dx);

/// The error of a navigation state against the truth (attitude, velocity, position; biases
/// zero): the inverse of withError.
ErrorVector errorBetween(const EarthNavState& navigation, const EarthNavState& truth);

/// Chainage along the rail: the navigation's minus the fix's = t_n' dp.
MeasurementJacobian<1> alongTrackJacobian(const Eigen::Vector3d& tangent_n);
/// The rail constraint: cross-track and vertical offsets of the navigation from the rail.
MeasurementJacobian<2> trackConstraintJacobian(const Eigen::Vector3d& left_n,
                                               const Eigen::Vector3d& up_n);
/// No motion across the rail: the velocity's components along its left and up, at the rail
/// frame (along, left, up) of the navigation's chainage. That frame turns along the rail by
/// `rail_per_m` (its derivative in chainage), and an error dp moves the chainage by
/// `chord_n`' dp (the surveyed chord the position projects onto), so an error along the rail
/// shows across it too.
MeasurementJacobian<2> railVelocityJacobian(const Eigen::Matrix3d& rail,
                                            const Eigen::Matrix3d& rail_per_m,
                                            const Eigen::Vector3d& chord_n,
                                            const Eigen::Vector3d& v_n);
/// What the linear offsets miss in a curve of curvature k (across, up): the rail point of a
/// solution off by ds along it lies k ds^2 / 2 off the tangent there. Its mean square for ds
/// of variance s^2, 3 s^4 k k' / 4, m^2: across and up go together, both of ds^2.
Eigen::Matrix2d curveOffsetsMeanSquare_m2(const Eigen::Vector2d& curvature_per_m,
                                          double along_variance_m2);
/// Standing still: the velocity itself.
MeasurementJacobian<3> zeroVelocityJacobian();

}  // namespace monorail::navigation
