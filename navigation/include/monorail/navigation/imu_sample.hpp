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

/// Whether two sensor times lie within `span_ns` of each other, for any two (their difference
/// taken unsigned, where a signed one would overflow).
inline bool timesWithin(std::int64_t a_ns, std::int64_t b_ns, std::uint64_t span_ns) {
  const auto a = static_cast<std::uint64_t>(a_ns);
  const auto b = static_cast<std::uint64_t>(b_ns);
  return (a_ns >= b_ns ? a - b : b - a) <= span_ns;
}
/// An hour: what the times of a state taken up from a checkpoint may span (it holds seconds of
/// samples), and the longest interval between two samples that is not a gap.
inline constexpr std::uint64_t kStateSpan_ns = 3'600'000'000'000;

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, ImuSample& s) {
  a(s.t_ns, s.dtheta_b, s.dv_b);
}

}  // namespace monorail::navigation
