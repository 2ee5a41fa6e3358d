#include "monorail/navigation/strapdown.hpp"

#include <cmath>

#include "monorail/navigation/rotation.hpp"

namespace monorail::navigation {

namespace {

/// Transport rate for a velocity, with the radii of the midpoint (ENU).
Eigen::Vector3d transportRate(const EarthQuantities& earth, double h_m,
                              const Eigen::Vector3d& v_n) {
  const double rm_h = earth.meridian_radius_m + h_m;
  const double rn_h = earth.prime_vertical_radius_m + h_m;
  return {-v_n.y() / rm_h, v_n.x() / rn_h, v_n.x() * earth.tan_lat / rn_h};
}

/// Velocity change over the interval: specific force rotated into n(k-1) with the half
/// navigation-frame rotation, plus gravity and Coriolis at the midpoint.
Eigen::Vector3d velocityChange(const Eigen::Matrix3d& c_nb_previous, const Eigen::Vector3d& dv_b,
                               const EarthQuantities& earth, const Eigen::Vector3d& omega_en_n,
                               const Eigen::Vector3d& v_mid_n, double dt_s) {
  const Eigen::Vector3d zeta_n = (earth.omega_ie_n + omega_en_n) * dt_s;
  const Eigen::Vector3d c_nb_dv = c_nb_previous * dv_b;
  const Eigen::Vector3d dv_sf_n = c_nb_dv - 0.5 * zeta_n.cross(c_nb_dv);
  const Eigen::Vector3d coriolis_n = (2.0 * earth.omega_ie_n + omega_en_n).cross(v_mid_n);
  return dv_sf_n + (earth.g_n - coriolis_n) * dt_s;
}

}  // namespace

EarthNavState propagateEarth(const EarthNavState& previous,
                             const CompensatedIncrement<double>& increment, std::int64_t t_end_ns) {
  const double dt_s = secondsFromNanoseconds(t_end_ns - previous.t_ns);
  const Eigen::Matrix3d c_nb_previous = previous.q_nb.toRotationMatrix();
  const Eigen::Vector3d dv_b = increment.velocityIncrement();

  // Midpoint position, extrapolated with the previous velocity; its latitude terms follow from
  // the previous ones by angle addition (one sine and cosine per update, not two).
  const LatitudeTerms previous_terms(previous.position.lat_rad);
  const Eigen::Vector3d position_rate =
      geodeticRate(previous_terms, previous.position.h_m, previous.v_n);
  const double half_lat_step = 0.5 * dt_s * position_rate.x();
  const Geodetic mid{previous.position.lat_rad + half_lat_step,
                     previous.position.lon_rad + 0.5 * dt_s * position_rate.y(),
                     previous.position.h_m + 0.5 * dt_s * position_rate.z()};
  const EarthQuantities earth =
      earthQuantities(previous_terms.shiftedBy(half_lat_step), mid.h_m, previous.v_n);

  // Two passes on the velocity-dependent terms: the first estimates the midpoint velocity,
  // the second uses it for the transport rate and Coriolis (second order in dt).
  const Eigen::Vector3d first_change =
      velocityChange(c_nb_previous, dv_b, earth, earth.omega_en_n, previous.v_n, dt_s);
  const Eigen::Vector3d v_mid_n = previous.v_n + 0.5 * first_change;
  const Eigen::Vector3d omega_en_mid_n = transportRate(earth, mid.h_m, v_mid_n);

  EarthNavState next;
  next.t_ns = t_end_ns;
  next.v_n =
      previous.v_n + velocityChange(c_nb_previous, dv_b, earth, omega_en_mid_n, v_mid_n, dt_s);

  // Position by the trapezoid rule; height first so that latitude uses the mean height. The
  // longitude uses the midpoint's cos(lat): the mean latitude differs from it by the second
  // order of the step, 1e-18 rad at crane speeds.
  const Eigen::Vector3d v_mean_n = 0.5 * (previous.v_n + next.v_n);
  next.position.h_m = previous.position.h_m + v_mean_n.z() * dt_s;
  const double h_mean_m = 0.5 * (previous.position.h_m + next.position.h_m);
  next.position.lat_rad =
      previous.position.lat_rad + v_mean_n.y() / (earth.meridian_radius_m + h_mean_m) * dt_s;
  next.position.lon_rad =
      previous.position.lon_rad +
      v_mean_n.x() / ((earth.prime_vertical_radius_m + h_mean_m) * earth.cos_lat) * dt_s;

  // Attitude: the body turns by phi, the navigation frame by zeta over the interval.
  const Eigen::Vector3d zeta_n = (earth.omega_ie_n + omega_en_mid_n) * dt_s;
  next.q_nb = (quaternionFromRotationVector(-zeta_n) * previous.q_nb *
               quaternionFromRotationVector(increment.rotationVector()))
                  .normalized();
  return next;
}

InertialNavState propagateInertial(const InertialNavState& previous,
                                   const CompensatedIncrement<double>& increment,
                                   std::int64_t t_end_ns) {
  const double dt_s = secondsFromNanoseconds(t_end_ns - previous.t_ns);
  InertialNavState next;
  next.t_ns = t_end_ns;
  next.v_i = previous.v_i + previous.q_ib * increment.velocityIncrement();
  next.p_i = previous.p_i + 0.5 * (previous.v_i + next.v_i) * dt_s;
  next.q_ib =
      (previous.q_ib * quaternionFromRotationVector(increment.rotationVector())).normalized();
  return next;
}

}  // namespace monorail::navigation
