#pragma once
// Motions whose IMU increments and truth have closed forms: the references of the algorithm
// tests and of the generated demo scenario.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/rotation.hpp"
#include "monorail/navigation/strapdown.hpp"

namespace monorail::simulation {

/// An IMU standing still on the Earth: constant body rate and specific force.
struct StationaryOnEarth {
  navigation::Geodetic position;
  navigation::EulerAngles attitude;

  navigation::ImuSample sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
  navigation::EarthNavState truth(std::int64_t t_ns) const;
};

/// An IMU moving east at constant speed and height along a parallel, body axes along ENU
/// (x east): the body turns with the navigation frame, so the increments are constant too.
struct EastwardOnParallel {
  navigation::Geodetic start;
  double speed_mps = 0.0;

  navigation::ImuSample sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
  navigation::EarthNavState truth(std::int64_t t_ns) const;
};

/// Classical coning in the inertial frame: q_ib(t) = [cos a/2, sin a/2 cos Wt, sin a/2 sin Wt, 0],
/// body rate [-W sin a sin Wt, W sin a cos Wt, -2 W sin^2(a/2)] (paper eq. 12 to 19).
struct ClassicalConing {
  double half_angle_rad = 0.0;      ///< a
  double angular_rate_radps = 0.0;  ///< W

  Eigen::Quaterniond attitude(double t_s) const;
  navigation::ImuSample sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
};

/// Classical sculling in the inertial frame: rate W theta0 cos Wt about x, specific force
/// A0 sin Wt along y. The rectified velocity grows along z at A0 J1(theta0) on average.
struct ClassicalSculling {
  double angle_amplitude_rad = 0.0;   ///< theta0
  double angular_rate_radps = 0.0;    ///< W
  double accel_amplitude_mps2 = 0.0;  ///< A0

  /// Exact inertial velocity at a whole number of periods after t = 0.
  Eigen::Vector3d velocityAtWholePeriods(double t_s) const;
  navigation::ImuSample sample(std::int64_t t_start_ns, std::int64_t t_end_ns) const;
};

}  // namespace monorail::simulation
