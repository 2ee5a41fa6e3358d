#pragma once
// Coning and sculling from the increments of neighbouring samples, for vibration near the
// sample rate. The paper's N-sub-sample algorithms fit low-order polynomials within one update;
// at 100 Hz the crane's 16 Hz wheel modes turn a radian per sample and those fits fail (the
// strapdown then drifts 0.4 m in 200 s with a perfect IMU). Here the cumulative angle and
// velocity increments at the sample boundaries of 2m+1 samples (m before and m after the one
// being integrated) are interpolated by one polynomial each, which resolves any motion the
// samples themselves resolve; rate and specific force within the sample are its derivative,
// and the coning and sculling integrals
//   coning   beta = 1/2 int alpha x omega dt
//   sculling dv   = 1/2 int (alpha x f + nu x omega) dt
// (alpha, nu: angle and velocity increments since the sample's start) are evaluated by
// 8-point Gauss-Legendre quadrature. Each sample is one update, m samples late.
#include <Eigen/Core>
#include <deque>
#include <vector>

#include "monorail/navigation/coning_sculling.hpp"
#include "monorail/navigation/imu_sample.hpp"

namespace monorail::navigation {

inline constexpr int kMaxLookahead = 5;
/// Nodes of the Gauss-Legendre quadrature of the coning and sculling integrals.
inline constexpr int kCompensationNodes = 8;

class InterpolatingCompensator {
 public:
  /// `lookahead` m in 1..kMaxLookahead: samples on either side of the one integrated.
  explicit InterpolatingCompensator(int lookahead);

  int lookahead() const { return lookahead_; }
  /// Whether every sample in the window lies within `span_ns` of `t_ns`.
  bool timesWithin(std::int64_t t_ns, std::uint64_t span_ns) const;
  /// Adds a sample that is only context, already integrated elsewhere (the end of an
  /// alignment window): it is never returned.
  void addHistory(const ImuSample& sample);
  /// Adds a sample; returns the samples that can now be integrated, oldest first, each with its
  /// compensated increment. At the start of a stream without history the first ones are
  /// compensated from a window that lies ahead of them.
  struct Compensated {
    std::int64_t t_end_ns;
    CompensatedIncrement<double> increment;
  };
  std::vector<Compensated> push(const ImuSample& sample);

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(window_, started_);
    a.require(window_.size() <= static_cast<std::size_t>(2 * lookahead_ + 1),
              "the interpolation's window");
  }

 private:
  struct Entry {
    ImuSample sample;
    bool history;
    template <typename Archive>
    void archive(Archive& a) {
      a(sample, history);
    }
  };
  /// The increment of window entry `position` (0 .. 2m) from the whole window.
  CompensatedIncrement<double> compensateAt(int position) const;

  int lookahead_;
  std::deque<Entry> window_;
  bool started_ = false;  ///< a full window has been seen
  static constexpr int kNodes = kCompensationNodes;
  static constexpr int kMaxKnots = 2 * kMaxLookahead + 2;
  /// Per position: Lagrange weights of the boundary values (rows, zero past the window's last
  /// knot) for the quadrature nodes, value (alpha) in the first kNodes columns and derivative
  /// (omega, per sample period) of the interpolating polynomial in the last.
  using KnotWeights = Eigen::Matrix<double, kMaxKnots, 2 * kNodes>;
  std::vector<KnotWeights> weights_;
};

}  // namespace monorail::navigation
