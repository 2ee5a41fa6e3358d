#include "monorail/simulation/classical_motion.hpp"

#include <cmath>

namespace monorail::simulation {

namespace {
double intervalSeconds(std::int64_t t_start_ns, std::int64_t t_end_ns) {
  return navigation::secondsFromNanoseconds(t_end_ns - t_start_ns);
}
}  // namespace

navigation::ImuSample StationaryOnEarth::sample(std::int64_t t_start_ns,
                                                std::int64_t t_end_ns) const {
  // Body fixed to the Earth: it turns at Earth rate and feels minus gravity, both constant in
  // b, so the increments are exactly rate times interval.
  const Eigen::Quaterniond q_bn = navigation::quaternionFromEuler(attitude).conjugate();
  const navigation::EarthQuantities earth =
      navigation::earthQuantities(position, Eigen::Vector3d::Zero());
  const double dt_s = intervalSeconds(t_start_ns, t_end_ns);
  return navigation::ImuSample{t_end_ns, q_bn * earth.omega_ie_n * dt_s,
                               q_bn * (-earth.g_n) * dt_s};
}

navigation::EarthNavState StationaryOnEarth::truth(std::int64_t t_ns) const {
  return navigation::EarthNavState{t_ns, navigation::quaternionFromEuler(attitude),
                                   Eigen::Vector3d::Zero(), position};
}

navigation::ImuSample EastwardOnParallel::sample(std::int64_t t_start_ns,
                                                 std::int64_t t_end_ns) const {
  // Body = n frame: it turns at omega_in; steady velocity needs f = (2 omega_ie + omega_en) x v -
  // g.
  const Eigen::Vector3d v_n(speed_mps, 0.0, 0.0);
  const navigation::EarthQuantities earth = navigation::earthQuantities(start, v_n);
  const Eigen::Vector3d f_n = (2.0 * earth.omega_ie_n + earth.omega_en_n).cross(v_n) - earth.g_n;
  const double dt_s = intervalSeconds(t_start_ns, t_end_ns);
  return navigation::ImuSample{t_end_ns, earth.omegaIn_n() * dt_s, f_n * dt_s};
}

navigation::EarthNavState EastwardOnParallel::truth(std::int64_t t_ns) const {
  navigation::EarthNavState state{
      t_ns, Eigen::Quaterniond::Identity(), {speed_mps, 0.0, 0.0}, start};
  const double rn_h = navigation::primeVerticalRadius_m(start.lat_rad) + start.h_m;
  state.position.lon_rad +=
      speed_mps / (rn_h * std::cos(start.lat_rad)) * navigation::secondsFromNanoseconds(t_ns);
  return state;
}

Eigen::Quaterniond ClassicalConing::attitude(double t_s) const {
  const double s = std::sin(0.5 * half_angle_rad);
  const double wt = angular_rate_radps * t_s;
  return Eigen::Quaterniond(std::cos(0.5 * half_angle_rad), s * std::cos(wt), s * std::sin(wt),
                            0.0);
}

navigation::ImuSample ClassicalConing::sample(std::int64_t t_start_ns,
                                              std::int64_t t_end_ns) const {
  const double w = angular_rate_radps;
  const double t1 = navigation::secondsFromNanoseconds(t_start_ns);
  const double t2 = navigation::secondsFromNanoseconds(t_end_ns);
  const double sin_a = std::sin(half_angle_rad);
  const double sin_half = std::sin(0.5 * half_angle_rad);
  // The body rate integrated in closed form over [t1, t2] (paper eq. 28).
  const Eigen::Vector3d dtheta(sin_a * (std::cos(w * t2) - std::cos(w * t1)),
                               sin_a * (std::sin(w * t2) - std::sin(w * t1)),
                               -2.0 * sin_half * sin_half * w * (t2 - t1));
  return navigation::ImuSample{t_end_ns, dtheta, Eigen::Vector3d::Zero()};
}

Eigen::Vector3d ClassicalSculling::velocityAtWholePeriods(double t_s) const {
  // Over a period, the mean of A0 sin(u) sin(theta0 sin u) is A0 J1(theta0), and the mean of
  // A0 sin(u) cos(theta0 sin u) is zero.
  return {0.0, 0.0, accel_amplitude_mps2 * std::cyl_bessel_j(1.0, angle_amplitude_rad) * t_s};
}

navigation::ImuSample ClassicalSculling::sample(std::int64_t t_start_ns,
                                                std::int64_t t_end_ns) const {
  const double w = angular_rate_radps;
  const double t1 = navigation::secondsFromNanoseconds(t_start_ns);
  const double t2 = navigation::secondsFromNanoseconds(t_end_ns);
  const Eigen::Vector3d dtheta(angle_amplitude_rad * (std::sin(w * t2) - std::sin(w * t1)), 0.0,
                               0.0);
  const Eigen::Vector3d dv(0.0, accel_amplitude_mps2 * (std::cos(w * t1) - std::cos(w * t2)) / w,
                           0.0);
  return navigation::ImuSample{t_end_ns, dtheta, dv};
}

}  // namespace monorail::simulation
