#include "monorail/navigation/interpolated_compensation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

namespace monorail::navigation {

namespace {

constexpr int kNodes = 8;
/// Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, kNodes> kGaussNodes{
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, kNodes> kGaussWeights{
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
    Eigen::MatrixXd value(kNodes, samples + 1);
    Eigen::MatrixXd rate(kNodes, samples + 1);
    for (int q = 0; q < kNodes; ++q) {
      const double x = position + 0.5 * (kGaussNodes[q] + 1.0);
      for (int i = 0; i <= samples; ++i) {
        lagrangeBasis(knots, static_cast<std::size_t>(i), x, value(q, i), rate(q, i));
      }
    }
    value_weights_.push_back(value);
    rate_weights_.push_back(rate);
  }
}

void InterpolatingCompensator::addHistory(const ImuSample& sample) {
  window_.push_back({sample, true});
  if (static_cast<int>(window_.size()) > 2 * lookahead_ + 1) window_.pop_front();
}

CompensatedIncrement<double> InterpolatingCompensator::compensateAt(int position) const {
  const int samples = 2 * lookahead_ + 1;
  // Cumulative increments at the knots, from the start of the sample integrated.
  Eigen::Matrix<double, 3, Eigen::Dynamic> theta(3, samples + 1);
  Eigen::Matrix<double, 3, Eigen::Dynamic> velocity(3, samples + 1);
  theta.col(0).setZero();
  velocity.col(0).setZero();
  for (int k = 0; k < samples; ++k) {
    theta.col(k + 1) = theta.col(k) + window_[static_cast<std::size_t>(k)].sample.dtheta_b;
    velocity.col(k + 1) = velocity.col(k) + window_[static_cast<std::size_t>(k)].sample.dv_b;
  }
  const Eigen::Vector3d theta_start = theta.col(position);
  const Eigen::Vector3d velocity_start = velocity.col(position);
  theta.colwise() -= theta_start;
  velocity.colwise() -= velocity_start;
  const Eigen::MatrixXd& value = value_weights_[static_cast<std::size_t>(position)];
  const Eigen::MatrixXd& rate = rate_weights_[static_cast<std::size_t>(position)];
  const Eigen::Matrix<double, 3, kNodes> alpha = theta * value.transpose();
  const Eigen::Matrix<double, 3, kNodes> omega = theta * rate.transpose();
  const Eigen::Matrix<double, 3, kNodes> nu = velocity * value.transpose();
  const Eigen::Matrix<double, 3, kNodes> force = velocity * rate.transpose();
  CompensatedIncrement<double> out;
  out.sum_dtheta_b = theta.col(position + 1);
  out.sum_dv_b = velocity.col(position + 1);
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
