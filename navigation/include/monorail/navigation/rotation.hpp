#pragma once
// Rotations: Hamilton quaternions (scalar first), rotation vectors, direction cosine matrices,
// and Euler angles for the edges only.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace monorail::navigation {

/// Exact quaternion of a rotation vector (axis times angle), with a series near zero.
Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_vector);
/// Rotation vector of a unit quaternion, angle in [0, pi].
Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q);
/// Skew-symmetric matrix [v x] such that skew(v) * w = v.cross(w).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// x less the nearest multiple of y, as std::remainder gives it, exact as it is (x - n y is
/// representable, and fma rounds it once) at a fraction of glibc's cost; only for x within a
/// hair of a half-way point can n differ, which flips the sign of a y/2 result.
double remainderNearest(double x, double y);
/// An angle wrapped into [-pi, pi].
inline double wrappedAngle(double angle_rad) {
  return remainderNearest(angle_rad, 2.0 * std::numbers::pi);
}

/// Euler angles of q_nb for ENU navigation and forward-left-up body axes:
/// C_nb = Rz(yaw) * Ry(-pitch) * Rx(roll). Yaw is counter-clockwise from East (heading
/// clockwise from North is pi/2 - yaw), pitch is nose-up positive, roll is right side down
/// positive.
struct EulerAngles {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

Eigen::Quaterniond quaternionFromEuler(const EulerAngles& euler);
EulerAngles eulerFromQuaternion(const Eigen::Quaterniond& q_nb);

}  // namespace monorail::navigation
