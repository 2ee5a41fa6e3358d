#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace monorail::navigation {

/// One IMU sample: increments over one sample period, in the body frame (x forward, y left,
/// z up). Time is the sensor's, at the end of the interval.
struct ImuSample {
  std::int64_t t_ns = 0;                               ///< end of the interval, ns
  Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero();  ///< angle increment, rad
  Eigen::Vector3d dv_b = Eigen::Vector3d::Zero();      ///< specific-force increment, m/s
};

inline constexpr double kNanosecondsPerSecond = 1e9;
inline double secondsFromNanoseconds(std::int64_t t_ns) {
  return static_cast<double>(t_ns) / kNanosecondsPerSecond;
}

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, ImuSample& s) {
  a(s.t_ns, s.dtheta_b, s.dv_b);
}

}  // namespace monorail::navigation
