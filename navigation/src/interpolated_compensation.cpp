#include "monorail/navigation/interpolated_compensation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

namespace monorail::navigation {

namespace {

/// Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, kCompensationNodes> kGaussNodes{
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, kCompensationNodes> kGaussWeights{
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

/// Lagrange basis polynomial i through the knots and its derivative, at x.
void lagrangeBasis(const std::vector<double>& knots, std::size_t i, double x, double& value,
                   double& derivative) {
  value = 1.0;
  derivative = 0.0;
  for (std::size_t j = 0; j < knots.size(); ++j) {
    if (j == i) continue;
    double term = 1.0 / (knots[i] - knots[j]);
    for (std::size_t k = 0; k < knots.size(); ++k) {
      if (k != i && k != j) term *= (x - knots[k]) / (knots[i] - knots[k]);
    }
    derivative += term;
    value *= (x - knots[j]) / (knots[i] - knots[j]);
  }
}

}  // namespace

InterpolatingCompensator::InterpolatingCompensator(int lookahead) : lookahead_(lookahead) {
  // Time in sample periods; knot k is the start of window entry k, knot 2m+1 the end of the
  // last. The weights do not depend on the period: alpha x omega dt is dimensionless in it.
  const int samples = 2 * lookahead_ + 1;
  std::vector<double> knots;
  for (int k = 0; k <= samples; ++k) knots.push_back(k);
  for (int position = 0; position < samples; ++position) {
    KnotWeights weights = KnotWeights::Zero();
    for (int q = 0; q < kNodes; ++q) {
      const double x = position + 0.5 * (kGaussNodes[q] + 1.0);
      for (int i = 0; i <= samples; ++i) {
        lagrangeBasis(knots, static_cast<std::size_t>(i), x, weights(i, q), weights(i, kNodes + q));
      }
    }
    weights_.push_back(weights);
  }
}

void InterpolatingCompensator::addHistory(const ImuSample& sample) {
  window_.push_back({sample, true});
  if (static_cast<int>(window_.size()) > 2 * lookahead_ + 1) window_.pop_front();
}

CompensatedIncrement<double> InterpolatingCompensator::compensateAt(int position) const {
  const int samples = 2 * lookahead_ + 1;
  // Cumulative increments at the knots, angle over velocity, from the start of the sample
  // integrated; zero past the last knot, where the weights are zero too: of the longest
  // window's size, the product's sizes are fixed, which costs less than the exact ones.
  Eigen::Matrix<double, 6, kMaxKnots> cumulative = Eigen::Matrix<double, 6, kMaxKnots>::Zero();
  for (int k = 0; k < samples; ++k) {
    const ImuSample& sample = window_[static_cast<std::size_t>(k)].sample;
    cumulative.col(k + 1).head<3>() = cumulative.col(k).head<3>() + sample.dtheta_b;
    cumulative.col(k + 1).tail<3>() = cumulative.col(k).tail<3>() + sample.dv_b;
  }
  const Eigen::Matrix<double, 6, 1> start = cumulative.col(position);
  cumulative.leftCols(samples + 1).colwise() -= start;
  // At the nodes: value and derivative of both polynomials, in one product.
  const Eigen::Matrix<double, 6, 2 * kNodes> at_nodes =
      cumulative.lazyProduct(weights_[static_cast<std::size_t>(position)]);
  const auto alpha = at_nodes.topLeftCorner<3, kNodes>();
  const auto omega = at_nodes.topRightCorner<3, kNodes>();
  const auto nu = at_nodes.bottomLeftCorner<3, kNodes>();
  const auto force = at_nodes.bottomRightCorner<3, kNodes>();
  CompensatedIncrement<double> out;
  out.sum_dtheta_b = cumulative.col(position + 1).head<3>();
  out.sum_dv_b = cumulative.col(position + 1).tail<3>();
  for (int q = 0; q < kNodes; ++q) {
    // Half the Gauss weight maps [-1, 1] onto the one sample period.
    const double w = 0.5 * kGaussWeights[q];
    out.coning_b += w * 0.5 * alpha.col(q).cross(omega.col(q));
    out.sculling_b += w * 0.5 * (alpha.col(q).cross(force.col(q)) + nu.col(q).cross(omega.col(q)));
  }
  out.rotation_b = 0.5 * out.sum_dtheta_b.cross(out.sum_dv_b);
  return out;
}

std::vector<InterpolatingCompensator::Compensated> InterpolatingCompensator::push(
    const ImuSample& sample) {
  std::vector<Compensated> out;
  const int samples = 2 * lookahead_ + 1;
  window_.push_back({sample, false});
  if (static_cast<int>(window_.size()) > samples) window_.pop_front();
  if (static_cast<int>(window_.size()) < samples) return out;
  // The first full window of a stream without history also integrates the entries before its
  // middle, from the same polynomial.
  for (int position = 0; position <= lookahead_; ++position) {
    const Entry& entry = window_[static_cast<std::size_t>(position)];
    const bool first_window = position < lookahead_ && !entry.history && !started_;
    if (position == lookahead_ ? !entry.history : first_window) {
      out.push_back({entry.sample.t_ns, compensateAt(position)});
    }
  }
  started_ = true;
  return out;
}

bool InterpolatingCompensator::timesWithin(std::int64_t t_ns, std::uint64_t span_ns) const {
  return std::all_of(window_.begin(), window_.end(), [&](const Entry& entry) {
    return navigation::timesWithin(entry.sample.t_ns, t_ns, span_ns);
  });
}

}  // namespace monorail::navigation
