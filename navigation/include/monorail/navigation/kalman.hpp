#pragma once
// Kalman filter steps on fixed-size Eigen types: covariance propagation and a Joseph-form
// measurement update that keeps a record of every measurement.
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace monorail::navigation {

template <int kMeasurementSize>
struct MeasurementRecord {
  Eigen::Matrix<double, kMeasurementSize, 1> innovation;                            ///< z - h(x)
  Eigen::Matrix<double, kMeasurementSize, kMeasurementSize> innovation_covariance;  ///< S
  double normalised_innovation_squared = 0.0;  ///< y' S^-1 y, chi-square with m dof
  bool accepted = false;                       ///< false when gated
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive, int kMeasurementSize>
void archive(Archive& a, MeasurementRecord<kMeasurementSize>& r) {
  a(r.innovation, r.innovation_covariance, r.normalised_innovation_squared, r.accepted);
}

/// Makes a square matrix exactly symmetric, each pair (i, j), (j, i) their mean, in place.
template <typename Derived>
void symmetrise(Eigen::MatrixBase<Derived>& matrix) {
  for (Eigen::Index j = 1; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i < j; ++i) {
      matrix(i, j) = matrix(j, i) = 0.5 * (matrix(i, j) + matrix(j, i));
    }
  }
}

/// P = Phi P Phi' + Q for a transition Phi = I + [M; 0] whose change M lies in the first kRows
/// rows, from P M' and M P M' (which a model that knows M's structure forms from its non-zero
/// blocks), a diagonal Q and P exactly symmetric (it stays so). The errors that nothing drives
/// (biases that walk, an odometer's) keep their rows: Phi P Phi' = P + M P + (M P)' + M P M'.
template <int kStateSize, int kRows>
void propagateCovariance(Eigen::Matrix<double, kStateSize, kStateSize>& covariance,
                         const Eigen::Matrix<double, kStateSize, kRows>& p_change_t,
                         const Eigen::Matrix<double, kRows, kRows>& change_p_change,
                         const Eigen::Matrix<double, kStateSize, 1>& process_noise_diagonal) {
  constexpr int kOthers = kStateSize - kRows;
  covariance.template leftCols<kRows>() += p_change_t;
  // Past the driven corner, M P is (P M')': the same sums, so a copy keeps P exactly symmetric.
  covariance.template topRightCorner<kRows, kOthers>() =
      covariance.template bottomLeftCorner<kOthers, kRows>().transpose();
  covariance.template topLeftCorner<kRows, kRows>() +=
      p_change_t.template topRows<kRows>().transpose() + change_p_change;
  covariance.diagonal() += process_noise_diagonal;
  // In the driven corner M P M' rounds unlike its transpose, and each pair took its terms in
  // another order.
  auto driven = covariance.template topLeftCorner<kRows, kRows>();
  symmetrise(driven);
}

/// Updates the error state and covariance with one measurement, unless its normalised
/// innovation squared exceeds `gate` (a chi-square quantile), in which case nothing changes.
/// Joseph form: P = (I-KH) P (I-KH)' + K R K', symmetric and positive by construction.
template <int kStateSize, int kMeasurementSize>
MeasurementRecord<kMeasurementSize> updateJoseph(
    Eigen::Matrix<double, kStateSize, 1>& error_state,
    Eigen::Matrix<double, kStateSize, kStateSize>& covariance,
    const Eigen::Matrix<double, kMeasurementSize, 1>& innovation,
    const Eigen::Matrix<double, kMeasurementSize, kStateSize>& jacobian,
    const Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>& noise, double gate) {
  MeasurementRecord<kMeasurementSize> record;
  record.innovation = innovation - jacobian * error_state;
  // P H' once, for the innovation's covariance and the gain; formed without transposing a
  // one-row matrix (GCC 12 warns falsely, -Warray-bounds, on that inside Eigen's blocked
  // product), coefficient by coefficient, which for one to three rows also costs less.
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> p_ht =
      covariance.lazyProduct(jacobian.transpose());
  record.innovation_covariance = jacobian * p_ht + noise;
  const Eigen::LDLT<Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>> s_ldlt(
      record.innovation_covariance);
  record.normalised_innovation_squared = record.innovation.dot(s_ldlt.solve(record.innovation));
  record.accepted = record.normalised_innovation_squared <= gate;
  if (!record.accepted) {
    return record;
  }
  // K = P H' S^-1.
  const Eigen::Matrix<double, kMeasurementSize, kMeasurementSize> s_inverse =
      s_ldlt.solve(Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>::Identity());
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> gain = p_ht * s_inverse;
  error_state += gain * record.innovation;
  // I - K H is the identity less a rank-m change: applied as that, on either side, the Joseph
  // form costs O(n^2 m) instead of the dense O(n^3). (I - K H) P = P - K (P H')', and
  // (I - K H) P H' = P H' - K (H P H'). Rank-m products this small cost less coefficient by
  // coefficient than through Eigen's blocked kernel.
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> i_kh_p_ht =
      p_ht - gain * (jacobian * p_ht);
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> gain_r = gain * noise;
  covariance -= gain.lazyProduct(p_ht.transpose());
  covariance -= i_kh_p_ht.lazyProduct(gain.transpose());
  covariance += gain_r.lazyProduct(gain.transpose());
  symmetrise(covariance);
  return record;
}

}  // namespace monorail::navigation
