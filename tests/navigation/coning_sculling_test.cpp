// Coning and sculling compensation against the closed forms of classical coning and sculling.
//
// The residual of an N-sample algorithm is (WT)^(2N)/C_N of the increment: for N = 6 and
// WT = 0.5 that is 5e-18, below double precision. So the per-update residuals are evaluated in
// quadruple precision (__float128, 1.9e-34) through the same template the product runs in
// double; full strapdown runs in double check the drift where double can resolve it (N <= 3).
#include "monorail/navigation/coning_sculling.hpp"

#include <gtest/gtest.h>
#include <quadmath.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "monorail/navigation/strapdown.hpp"
#include "monorail/simulation/classical_motion.hpp"

namespace Eigen {
template <>
struct NumTraits<__float128> : GenericNumTraits<__float128> {
  static __float128 epsilon() { return __float128(1) / (__float128(1ULL << 56) * (1ULL << 56)); }
  static __float128 dummy_precision() { return __float128(1e-30); }
  static int digits10() { return 33; }
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 0 };
  enum { ReadCost = 1, AddCost = 1, MulCost = 1 };
};
}  // namespace Eigen

namespace monorail::navigation {
namespace {

using Quad = __float128;
using QuadVector = Vector3<Quad>;

/// C_N of the drift a^2 W (WT)^(2N) / C_N (Savage; Ignagni 1990).
constexpr std::array<double, 7> kDriftDenominator{
    0.0, 12.0, 960.0, 204120.0, 82575360.0, 54140625000.0, 52295018840064.0};

// --- Table 3 ---------------------------------------------------------------------------

TEST(ConingTable, EqualsTable3OfThePaper) {
  // GIVEN Table 3 as printed (k_1 onward)
  const std::vector<std::vector<Fraction>> table3{
      {},
      {},
      {{2, 3}},
      {{27, 20}, {9, 20}},
      {{214, 105}, {92, 105}, {54, 105}},
      {{1375, 504}, {650, 504}, {525, 504}, {250, 504}},
      {{15797, 4620}, {7834, 4620}, {7296, 4620}, {4558, 4620}, {2315, 4620}}};
  for (int n = 2; n <= kMaxSubsamples; ++n) {
    for (int j = 0; j < n - 1; ++j) {
      const Fraction expected = table3[n][j];
      const Fraction actual = kConingTable[n][j];
      EXPECT_EQ(actual.numerator, expected.numerator) << "N=" << n << " k" << j + 1;
      EXPECT_EQ(actual.denominator, expected.denominator) << "N=" << n << " k" << j + 1;
    }
  }
}

TEST(ConingTable, FirstCoefficientWeighsTheSubsampleNextToTheLast) {
  // DESIGN.md: for N = 3, 9/20 weighs dtheta_1 and 27/20 weighs dtheta_2.
  EXPECT_DOUBLE_EQ(coningCoefficient<double>(3, 0), 9.0 / 20.0);
  EXPECT_DOUBLE_EQ(coningCoefficient<double>(3, 1), 27.0 / 20.0);
  EXPECT_DOUBLE_EQ(coningCoefficient<double>(6, 4), 15797.0 / 4620.0);
  EXPECT_DOUBLE_EQ(coningCoefficient<double>(6, 0), 2315.0 / 4620.0);
}

TEST(Compensation, ConstantRateAndForceNeedNoConingOrScullingCorrection) {
  // GIVEN parallel sub-samples (a fixed axis and a fixed force): every cross product vanishes
  const std::array<Eigen::Vector3d, 4> dtheta{
      Eigen::Vector3d(1e-3, 2e-3, -1e-3), Eigen::Vector3d(1e-3, 2e-3, -1e-3),
      Eigen::Vector3d(1e-3, 2e-3, -1e-3), Eigen::Vector3d(1e-3, 2e-3, -1e-3)};
  const std::array<Eigen::Vector3d, 4> dv{
      Eigen::Vector3d(0.1, 0.0, 0.2), Eigen::Vector3d(0.1, 0.0, 0.2),
      Eigen::Vector3d(0.1, 0.0, 0.2), Eigen::Vector3d(0.1, 0.0, 0.2)};
  const auto out = compensate<double>(dtheta, dv);
  EXPECT_NEAR(out.coning_b.norm(), 0.0, 1e-20);
  EXPECT_NEAR(out.sculling_b.norm(), 0.0, 1e-18);
  // The rotation term is 1/2 (sum dtheta) x (sum dv) exactly.
  const Eigen::Vector3d expected = 0.5 * (4.0 * dtheta[0]).cross(4.0 * dv[0]);
  EXPECT_NEAR((out.rotation_b - expected).norm(), 0.0, 1e-18);
}

// --- Closed forms in quadruple precision -----------------------------------------------

Quad quadSin(Quad x) {
  return sinq(x);
}
Quad quadCos(Quad x) {
  return cosq(x);
}

/// Classical coning body-rate increment over [t1, t2] (as ClassicalConing, in quad).
QuadVector coningIncrement(Quad a, Quad w, Quad t1, Quad t2) {
  const Quad sin_half = quadSin(a / 2);
  return {quadSin(a) * (quadCos(w * t2) - quadCos(w * t1)),
          quadSin(a) * (quadSin(w * t2) - quadSin(w * t1)),
          -2 * sin_half * sin_half * w * (t2 - t1)};
}

/// The z component of the exact rotation vector of b(t2) relative to b(t1).
Quad exactConingRotationZ(Quad a, Quad w, Quad t1, Quad t2) {
  const Quad c = quadCos(a / 2);
  const Quad s = quadSin(a / 2);
  // q(t) = [c, s cos wt, s sin wt, 0]; the increment is q(t1)^* q(t2).
  const Quad w0 =
      c * c + s * s * (quadCos(w * t1) * quadCos(w * t2) + quadSin(w * t1) * quadSin(w * t2));
  const Quad x = c * s * (quadCos(w * t2) - quadCos(w * t1));
  const Quad y = c * s * (quadSin(w * t2) - quadSin(w * t1));
  const Quad z = -s * s * (quadCos(w * t1) * quadSin(w * t2) - quadSin(w * t1) * quadCos(w * t2));
  const Quad sin_half_angle = sqrtq(x * x + y * y + z * z);
  return z * 2 * atan2q(sin_half_angle, w0) / sin_half_angle;
}

/// Mean z residual per second of the N-sample coning algorithm over `updates` updates.
double measuredConingDrift(int n, double half_angle, double wt) {
  const Quad a = half_angle;
  const Quad w = 1;
  const Quad t_update = Quad(wt) / w;
  const Quad h = t_update / n;
  constexpr int kUpdates = 8;
  Quad drift = 0;
  for (int k = 0; k < kUpdates; ++k) {
    const Quad t0 = Quad(k) * Quad(0.37);  // arbitrary starts: the z residual is time-invariant
    std::vector<QuadVector> dtheta;
    std::vector<QuadVector> dv(static_cast<std::size_t>(n), QuadVector::Zero());
    for (int i = 0; i < n; ++i)
      dtheta.push_back(coningIncrement(a, w, t0 + i * h, t0 + (i + 1) * h));
    const auto out =
        compensate<Quad>(std::span<const QuadVector>(dtheta), std::span<const QuadVector>(dv));
    drift += (exactConingRotationZ(a, w, t0, t0 + t_update) - out.rotationVector().z()) / t_update;
  }
  return static_cast<double>(drift / kUpdates);
}

class ConingDrift : public ::testing::TestWithParam<int> {};

TEST_P(ConingDrift, EqualsTheClosedFormWithinTwoPercent) {
  const int n = GetParam();
  // A 1e-12 rad half-angle keeps the finite-angle floor, a^2 C_N / (240 (WT)^(2N-4)) of the
  // leading term, below 0.6 % (N = 6, WT = 0.05); every z term scales with a^2, so the relative
  // precision does not suffer, and WT >= 0.05 keeps the residual 1e4 times above quad rounding.
  constexpr double kHalfAngle = 1e-12;
  for (const double wt : {0.05, 0.1, 0.2, 0.3, 0.5}) {
    const double predicted = kHalfAngle * kHalfAngle * std::pow(wt, 2 * n) / kDriftDenominator[n];
    const double measured = measuredConingDrift(n, kHalfAngle, wt);
    // 2 %: the next term of the series is about (WT)^2/30 of the leading one (1.2 % for N = 1
    // at WT = 0.5, measured in 60-digit arithmetic).
    EXPECT_NEAR(measured / predicted, 1.0, 0.02) << "N=" << n << " WT=" << wt;
  }
}

INSTANTIATE_TEST_SUITE_P(OneToSixSubsamples, ConingDrift, ::testing::Range(1, 7));

/// Sculling: rate W theta0 cos Wt about x, force A0 sin Wt along y. To first order in theta0
/// the exact z velocity increment in b(t1) is theta0 A0 int sin(Wt) (sin Wt - sin Wt1) dt.
Quad exactScullingVelocityZ(Quad theta0, Quad a0, Quad w, Quad t1, Quad t2) {
  const Quad integral_sin_squared =
      (t2 - t1) / 2 - (quadSin(2 * w * t2) - quadSin(2 * w * t1)) / (4 * w);
  const Quad integral_sin = (quadCos(w * t1) - quadCos(w * t2)) / w;
  return theta0 * a0 * (integral_sin_squared - quadSin(w * t1) * integral_sin);
}

double measuredScullingDrift(int n, double wt) {
  // Everything is linear in theta0 here: its value only scales the result.
  const Quad theta0 = Quad(1e-9);
  const Quad a0 = 1;
  const Quad w = 1;
  const Quad t_update = Quad(wt) / w;
  const Quad h = t_update / n;
  // The residual varies with the phase as sin and cos of 2 W t0: eight starts spread evenly over
  // half a period cancel that part exactly and leave the mean, the drift.
  constexpr int kPhases = 8;
  const Quad pi = acosq(Quad(-1));
  Quad drift = 0;
  for (int k = 0; k < kPhases; ++k) {
    const Quad t0 = Quad(k) * pi / (kPhases * w);
    std::vector<QuadVector> dtheta;
    std::vector<QuadVector> dv;
    for (int i = 0; i < n; ++i) {
      const Quad t1 = t0 + i * h;
      const Quad t2 = t1 + h;
      dtheta.push_back({theta0 * (quadSin(w * t2) - quadSin(w * t1)), 0, 0});
      dv.push_back({0, a0 * (quadCos(w * t1) - quadCos(w * t2)) / w, 0});
    }
    const auto out =
        compensate<Quad>(std::span<const QuadVector>(dtheta), std::span<const QuadVector>(dv));
    drift +=
        (exactScullingVelocityZ(theta0, a0, w, t0, t0 + t_update) - out.velocityIncrement().z()) /
        t_update;
  }
  return static_cast<double>(drift / kPhases);
}

class ScullingDrift : public ::testing::TestWithParam<int> {};

TEST_P(ScullingDrift, EqualsTheClosedFormWithinTwoPercent) {
  const int n = GetParam();
  for (const double wt : {0.05, 0.1, 0.2, 0.3, 0.5}) {
    const double predicted = 1e-9 * std::pow(wt, 2 * n) / kDriftDenominator[n];
    EXPECT_NEAR(measuredScullingDrift(n, wt) / predicted, 1.0, 0.02) << "N=" << n << " WT=" << wt;
  }
}

INSTANTIATE_TEST_SUITE_P(OneToSixSubsamples, ScullingDrift, ::testing::Range(1, 7));

// --- Full strapdown in double ----------------------------------------------------------

/// 0.48 s updates divide into 1..6 whole-nanosecond sub-samples; W = 2 pi / (13 T) makes
/// WT = 0.483 and a whole period every 13 updates.
constexpr std::int64_t kUpdate_ns = 480'000'000;
constexpr int kUpdatesPerPeriod = 13;
const double kRate_radps = 2.0 * std::numbers::pi / (kUpdatesPerPeriod * 0.48);
const double kWt = 2.0 * std::numbers::pi / kUpdatesPerPeriod;

template <typename Motion>
InertialNavState navigateInertial(const Motion& motion, int n, int updates,
                                  InertialNavState initial) {
  Strapdown<InertialFrame> strapdown(n, initial);
  const std::int64_t h_ns = kUpdate_ns / n;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(updates) * n; ++k) {
    (void)strapdown.push(motion.sample(k * h_ns, (k + 1) * h_ns));
  }
  return strapdown.state();
}

/// Drift of the computed attitude about the body z axis (true minus computed), rad/s.
double strapdownConingDrift(double half_angle, int n, int updates) {
  const simulation::ClassicalConing coning{half_angle, kRate_radps};
  InertialNavState initial;
  initial.q_ib = coning.attitude(0.0);
  const InertialNavState final_state = navigateInertial(coning, n, updates, initial);
  const double t_s = secondsFromNanoseconds(final_state.t_ns);
  const Eigen::Quaterniond error = final_state.q_ib.conjugate() * coning.attitude(t_s);
  return rotationVectorFromQuaternion(error).z() / t_s;
}

TEST(StrapdownConing, AttitudeDriftEqualsTheClosedFormForOneToThreeSubsamples) {
  // Half-angles where the leading term dominates the floor by 250 and more, and the drift over
  // 2600 updates stays 1e4 times above double rounding.
  const std::array<double, 4> half_angle{0.0, 0.01, 0.01, 1e-3};
  for (int n = 1; n <= 3; ++n) {
    const double a = half_angle[n];
    const double predicted = a * a * kRate_radps * std::pow(kWt, 2 * n) / kDriftDenominator[n];
    const double measured = strapdownConingDrift(a, n, 200 * kUpdatesPerPeriod);
    EXPECT_NEAR(measured / predicted, 1.0, 0.02) << "N=" << n;
  }
}

/// a^4 W (WT)^4 / 240: what the neglected terms of the rotation vector equation (Bortz)
/// leave per update once the cross products cancel the (WT)^(2N) term.
double finiteAngleFloor(double half_angle, double rate, double wt) {
  return std::pow(half_angle, 4) * rate * std::pow(wt, 4) / 240.0;
}

TEST(ConingFloor, PerUpdateResidualAtFiniteAngleIsAboutAFourthPowerTerm) {
  // At a = 0.1 rad the floor exceeds the leading term 30-fold and more for N >= 3; 60-digit
  // arithmetic gives 0.967..0.996 of the floor for WT 0.1..0.5, hence 5 %.
  constexpr double kHalfAngle = 0.1;
  for (int n = 3; n <= kMaxSubsamples; ++n) {
    for (const double wt : {0.1, 0.2, 0.5}) {
      EXPECT_NEAR(measuredConingDrift(n, kHalfAngle, wt) / finiteAngleFloor(kHalfAngle, 1.0, wt),
                  1.0, 0.05)
          << "N=" << n << " WT=" << wt;
    }
  }
}

TEST(StrapdownConing, IntegratedAttitudeDriftStaysBelowTheFiniteAngleFloor) {
  // Integrated over whole updates the attitude drifts less than the per-update residual:
  // measured 0.025 (N = 3) to 0.10 (N = 6) of the floor at a = 0.1 rad, WT = 0.483. The bound
  // is what a user may rely on; the ratio is printed for the record.
  constexpr double kHalfAngle = 0.1;
  for (int n = 3; n <= kMaxSubsamples; ++n) {
    const double floor = finiteAngleFloor(kHalfAngle, kRate_radps, kWt);
    const double ratio = strapdownConingDrift(kHalfAngle, n, 20 * kUpdatesPerPeriod) / floor;
    EXPECT_GT(ratio, 0.0) << "N=" << n;
    EXPECT_LT(ratio, 1.0) << "N=" << n;
    RecordProperty("integrated_drift_over_floor_N" + std::to_string(n), std::to_string(ratio));
  }
}

TEST(StrapdownSculling, VelocityDriftEqualsTheClosedFormForOneToThreeSubsamples) {
  // theta0 = 1e-4 rad keeps third-order terms 1e-3 below the leading residual.
  const simulation::ClassicalSculling sculling{1e-4, kRate_radps, 1.0};
  for (int n = 1; n <= 3; ++n) {
    InertialNavState initial;
    const int updates = 200 * kUpdatesPerPeriod;
    const InertialNavState final_state = navigateInertial(sculling, n, updates, initial);
    const double t_s = secondsFromNanoseconds(final_state.t_ns);
    const double exact_z = sculling.velocityAtWholePeriods(t_s).z();
    const double measured = (exact_z - final_state.v_i.z()) / t_s;
    const double predicted = 1e-4 * 1.0 * std::pow(kWt, 2 * n) / kDriftDenominator[n];
    EXPECT_NEAR(measured / predicted, 1.0, 0.02) << "N=" << n;
  }
}

}  // namespace
}  // namespace monorail::navigation
