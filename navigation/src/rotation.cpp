#include "monorail/navigation/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace monorail::navigation {

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_vector) {
  const double angle_squared = rotation_vector.squaredNorm();
  double half_cos = 0.0;
  double sin_half_over_angle = 0.0;
  // Below 1e-4 rad the Taylor series to the fourth order is exact in double precision and
  // avoids 0/0.
  if (angle_squared < 1e-8) {
    half_cos = 1.0 - angle_squared / 8.0 + angle_squared * angle_squared / 384.0;
    sin_half_over_angle = 0.5 - angle_squared / 48.0 + angle_squared * angle_squared / 3840.0;
  } else {
    const double angle = std::sqrt(angle_squared);
    half_cos = std::cos(0.5 * angle);
    sin_half_over_angle = std::sin(0.5 * angle) / angle;
  }
  return Eigen::Quaterniond(half_cos, sin_half_over_angle * rotation_vector.x(),
                            sin_half_over_angle * rotation_vector.y(),
                            sin_half_over_angle * rotation_vector.z());
}

Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q) {
  // Take the hemisphere with w >= 0 so that the angle is the short way round.
  const Eigen::Quaterniond p = q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
  const double sin_half = p.vec().norm();
  if (sin_half < 1e-12) {
    return 2.0 * p.vec() / p.w();
  }
  const double angle = 2.0 * std::atan2(sin_half, p.w());
  return p.vec() * (angle / sin_half);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond quaternionFromEuler(const EulerAngles& euler) {
  const Eigen::AngleAxisd yaw(euler.yaw_rad, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd pitch(-euler.pitch_rad, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd roll(euler.roll_rad, Eigen::Vector3d::UnitX());
  return Eigen::Quaterniond(yaw * pitch * roll).normalized();
}

EulerAngles eulerFromQuaternion(const Eigen::Quaterniond& q_nb) {
  const Eigen::Matrix3d c = q_nb.toRotationMatrix();
  EulerAngles euler;
  euler.pitch_rad = std::asin(std::clamp(c(2, 0), -1.0, 1.0));
  euler.roll_rad = std::atan2(c(2, 1), c(2, 2));
  euler.yaw_rad = std::atan2(c(1, 0), c(0, 0));
  return euler;
}

double remainderNearest(double x, double y) {
  return std::fma(-std::nearbyint(x / y), y, x);
}

}  // namespace monorail::navigation
