#pragma once
// N-sub-sample coning and sculling compensation (reference paper, section 3, Table 3).
//
// With N consecutive sub-samples dtheta_1..dtheta_N and dv_1..dv_N over one update:
//   coning    phi     = sum dtheta_i + (sum_{i<N} k_{N,i} dtheta_i) x dtheta_N        (eq. 24)
//   rotation  dv_rot  = 1/2 (sum dtheta_i) x (sum dv_i)
//   sculling  dv_scul = (sum k_{N,i} dtheta_i) x dv_N + (sum k_{N,i} dv_i) x dtheta_N (eq. 31)
// The paper lists k_1 for the sub-sample next to the last, k_2 for the one before it, and so
// on: for N = 3, 9/20 weighs dtheta_1 and 27/20 weighs dtheta_2.
//
// Templated on the scalar so that tests can evaluate the residuals, which are (WT)^(2N)/C_N
// of the increment, in quadruple precision; the product uses double.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>

namespace monorail::navigation {

inline constexpr int kMaxSubsamples = 6;

struct Fraction {
  long numerator = 0;
  long denominator = 1;
};

/// Table 3 of the paper, row N, in the paper's order: entry j is k_{j+1}, the weight of
/// sub-sample N-1-j. Row 1 is empty: a single sub-sample has no cross product.
inline constexpr std::array<std::array<Fraction, kMaxSubsamples - 1>, kMaxSubsamples + 1>
    kConingTable{{
        {},
        {},
        {{{2, 3}}},
        {{{27, 20}, {9, 20}}},
        {{{214, 105}, {92, 105}, {54, 105}}},
        {{{1375, 504}, {650, 504}, {525, 504}, {250, 504}}},
        {{{15797, 4620}, {7834, 4620}, {7296, 4620}, {4558, 4620}, {2315, 4620}}},
    }};

/// The weight of sub-sample `index` (0-based, index < subsamples - 1) in an N-sample update.
template <typename Scalar>
Scalar coningCoefficient(int subsamples, int index) {
  const Fraction k = kConingTable[static_cast<std::size_t>(subsamples)]
                                 [static_cast<std::size_t>(subsamples - 2 - index)];
  return Scalar(k.numerator) / Scalar(k.denominator);
}

template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

/// The parts of one compensated update, kept apart so that diagnostics can show how large
/// each correction is.
template <typename Scalar>
struct CompensatedIncrement {
  Vector3<Scalar> sum_dtheta_b = Vector3<Scalar>::Zero();  ///< rad
  Vector3<Scalar> sum_dv_b = Vector3<Scalar>::Zero();      ///< m/s
  Vector3<Scalar> coning_b = Vector3<Scalar>::Zero();      ///< rad
  Vector3<Scalar> rotation_b = Vector3<Scalar>::Zero();    ///< m/s
  Vector3<Scalar> sculling_b = Vector3<Scalar>::Zero();    ///< m/s

  /// Rotation vector of b(k) relative to b(k-1).
  Vector3<Scalar> rotationVector() const { return sum_dtheta_b + coning_b; }
  /// Specific-force velocity increment, resolved in b(k-1).
  Vector3<Scalar> velocityIncrement() const { return sum_dv_b + rotation_b + sculling_b; }
};

/// Compensates N = dtheta.size() sub-samples; dtheta and dv have the same size, 1..6.
template <typename Scalar>
CompensatedIncrement<Scalar> compensate(std::span<const Vector3<Scalar>> dtheta,
                                        std::span<const Vector3<Scalar>> dv) {
  CompensatedIncrement<Scalar> out;
  const int n = static_cast<int>(dtheta.size());
  Vector3<Scalar> weighted_dtheta = Vector3<Scalar>::Zero();
  Vector3<Scalar> weighted_dv = Vector3<Scalar>::Zero();
  for (int i = 0; i < n; ++i) {
    out.sum_dtheta_b += dtheta[static_cast<std::size_t>(i)];
    out.sum_dv_b += dv[static_cast<std::size_t>(i)];
    if (i < n - 1) {
      const Scalar k = coningCoefficient<Scalar>(n, i);
      weighted_dtheta += k * dtheta[static_cast<std::size_t>(i)];
      weighted_dv += k * dv[static_cast<std::size_t>(i)];
    }
  }
  const Vector3<Scalar>& last_dtheta = dtheta[static_cast<std::size_t>(n - 1)];
  const Vector3<Scalar>& last_dv = dv[static_cast<std::size_t>(n - 1)];
  out.coning_b = weighted_dtheta.cross(last_dtheta);
  out.rotation_b = Scalar(0.5) * out.sum_dtheta_b.cross(out.sum_dv_b);
  out.sculling_b = weighted_dtheta.cross(last_dv) + weighted_dv.cross(last_dtheta);
  return out;
}

}  // namespace monorail::navigation
