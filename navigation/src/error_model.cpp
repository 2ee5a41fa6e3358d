#include "monorail/navigation/error_model.hpp"

#include <cmath>

#include "monorail/navigation/rotation.hpp"

namespace monorail::navigation {

using namespace error_state;

ErrorMatrix errorDynamics(const EarthNavState& state, const Eigen::Vector3d& f_n) {
  const EarthQuantities earth = earthQuantities(state.position, state.v_n);
  const Eigen::Matrix3d c_nb = state.q_nb.toRotationMatrix();
  const double rm_h = earth.meridian_radius_m + state.position.h_m;
  const double rn_h = earth.prime_vertical_radius_m + state.position.h_m;
  Eigen::Matrix3d transport_sensitivity = Eigen::Matrix3d::Zero();
  transport_sensitivity(0, 1) = -1.0 / rm_h;
  transport_sensitivity(1, 0) = 1.0 / rn_h;
  transport_sensitivity(2, 0) = std::tan(state.position.lat_rad) / rn_h;

  ErrorMatrix f = ErrorMatrix::Zero();
  f.block<3, 3>(kAttitude, kAttitude) = -skew(earth.omegaIn_n());
  f.block<3, 3>(kAttitude, kVelocity) = transport_sensitivity;
  f.block<3, 3>(kAttitude, kGyroBias) = -c_nb;
  f.block<3, 3>(kVelocity, kAttitude) = skew(f_n);
  f.block<3, 3>(kVelocity, kVelocity) = -skew(2.0 * earth.omega_ie_n + earth.omega_en_n);
  f(kVelocity + 2, kPosition + 2) = 2.0 * -earth.g_n.z() / std::sqrt(rm_h * rn_h);
  f.block<3, 3>(kVelocity, kAccelBias) = c_nb;
  f.block<3, 3>(kPosition, kVelocity) = Eigen::Matrix3d::Identity();
  return f;
}

EarthNavState withError(const EarthNavState& truth, const ErrorVector& dx) {
  EarthNavState nav = truth;
  // C_nav = (I - [phi x]) C: the navigation's frame is turned by -phi.
  nav.q_nb = (quaternionFromRotationVector(-dx.segment<3>(kAttitude)) * truth.q_nb).normalized();
  nav.v_n = truth.v_n + dx.segment<3>(kVelocity);
  const double rm_h = meridianRadius_m(truth.position.lat_rad) + truth.position.h_m;
  const double rn_h = primeVerticalRadius_m(truth.position.lat_rad) + truth.position.h_m;
  nav.position.lon_rad += dx(kPosition) / (rn_h * std::cos(truth.position.lat_rad));
  nav.position.lat_rad += dx(kPosition + 1) / rm_h;
  nav.position.h_m += dx(kPosition + 2);
  return nav;
}

ErrorVector errorBetween(const EarthNavState& navigation, const EarthNavState& truth) {
  ErrorVector dx = ErrorVector::Zero();
  dx.segment<3>(kAttitude) =
      -rotationVectorFromQuaternion(navigation.q_nb * truth.q_nb.conjugate());
  dx.segment<3>(kVelocity) = navigation.v_n - truth.v_n;
  const double rm_h = meridianRadius_m(truth.position.lat_rad) + truth.position.h_m;
  const double rn_h = primeVerticalRadius_m(truth.position.lat_rad) + truth.position.h_m;
  dx(kPosition) = (navigation.position.lon_rad - truth.position.lon_rad) * rn_h *
                  std::cos(truth.position.lat_rad);
  dx(kPosition + 1) = (navigation.position.lat_rad - truth.position.lat_rad) * rm_h;
  dx(kPosition + 2) = navigation.position.h_m - truth.position.h_m;
  return dx;
}

MeasurementJacobian<1> alongTrackJacobian(const Eigen::Vector3d& tangent_n) {
  MeasurementJacobian<1> h = MeasurementJacobian<1>::Zero();
  h.block<1, 3>(0, kPosition) = tangent_n.transpose();
  return h;
}

MeasurementJacobian<2> trackConstraintJacobian(const Eigen::Vector3d& left_n,
                                               const Eigen::Vector3d& up_n) {
  MeasurementJacobian<2> h = MeasurementJacobian<2>::Zero();
  h.block<1, 3>(0, kPosition) = left_n.transpose();
  h.block<1, 3>(1, kPosition) = up_n.transpose();
  return h;
}

MeasurementJacobian<2> railVelocityJacobian(const Eigen::Matrix3d& rail,
                                            const Eigen::Matrix3d& rail_per_m,
                                            const Eigen::Vector3d& chord_n,
                                            const Eigen::Vector3d& v_n) {
  // v' left(s), s the chainage of the position: d/ds left(s) = rail_per_m.col(1).
  MeasurementJacobian<2> h = MeasurementJacobian<2>::Zero();
  for (int row = 0; row < 2; ++row) {
    h.block<1, 3>(row, kVelocity) = rail.col(row + 1).transpose();
    h.block<1, 3>(row, kPosition) = v_n.dot(rail_per_m.col(row + 1)) * chord_n.transpose();
  }
  return h;
}

Eigen::Matrix2d curveOffsetsMeanSquare_m2(const Eigen::Vector2d& curvature_per_m,
                                          double along_variance_m2) {
  // E[(k ds^2 / 2)(k ds^2 / 2)'] = k k' E[ds^4] / 4 = 3 s^4 k k' / 4 for a normal ds.
  return 0.75 * along_variance_m2 * along_variance_m2 * curvature_per_m *
         curvature_per_m.transpose();
}

MeasurementJacobian<3> zeroVelocityJacobian() {
  MeasurementJacobian<3> h = MeasurementJacobian<3>::Zero();
  h.block<3, 3>(0, kVelocity) = Eigen::Matrix3d::Identity();
  return h;
}

}  // namespace monorail::navigation
