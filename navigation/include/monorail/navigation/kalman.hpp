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

template <int kStateSize>
void propagateCovariance(Eigen::Matrix<double, kStateSize, kStateSize>& covariance,
                         const Eigen::Matrix<double, kStateSize, kStateSize>& transition,
                         const Eigen::Matrix<double, kStateSize, kStateSize>& process_noise) {
  covariance = transition * covariance * transition.transpose() + process_noise;
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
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
  record.innovation_covariance = jacobian * covariance * jacobian.transpose() + noise;
  const Eigen::LDLT<Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>> s_ldlt(
      record.innovation_covariance);
  record.normalised_innovation_squared = record.innovation.dot(s_ldlt.solve(record.innovation));
  record.accepted = record.normalised_innovation_squared <= gate;
  if (!record.accepted) {
    return record;
  }
  // K = P H' S^-1, formed without transposing a one-row matrix (GCC 12 warns falsely,
  // -Warray-bounds, on that inside Eigen).
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> p_ht =
      covariance * jacobian.transpose();
  const Eigen::Matrix<double, kMeasurementSize, kMeasurementSize> s_inverse =
      s_ldlt.solve(Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>::Identity());
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> gain = p_ht * s_inverse;
  error_state += gain * record.innovation;
  const Eigen::Matrix<double, kStateSize, kStateSize> i_kh =
      Eigen::Matrix<double, kStateSize, kStateSize>::Identity() - gain * jacobian;
  covariance = i_kh * covariance * i_kh.transpose() + gain * noise * gain.transpose();
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  return record;
}

}  // namespace monorail::navigation
