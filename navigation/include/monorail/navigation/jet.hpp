#pragma once
// A number with its first and second derivatives in one variable (time): forward-mode
// automatic differentiation. The truth kinematics are written once over Jet, and velocity,
// acceleration and angular rate come out exactly, not from hand-made derivatives of long
// compositions.
#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace monorail::navigation {

struct Jet {
  double value = 0.0;
  double first = 0.0;   ///< d/dt
  double second = 0.0;  ///< d^2/dt^2

  Jet() = default;
  Jet(double v) : value(v) {}  // NOLINT: constants mix with jets implicitly
  Jet(double v, double d1, double d2) : value(v), first(d1), second(d2) {}

  Jet& operator+=(const Jet& b) { return *this = *this + b; }
  Jet& operator-=(const Jet& b) { return *this = *this - b; }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }

  friend Jet operator+(const Jet& a, const Jet& b) {
    return {a.value + b.value, a.first + b.first, a.second + b.second};
  }
  friend Jet operator-(const Jet& a, const Jet& b) {
    return {a.value - b.value, a.first - b.first, a.second - b.second};
  }
  friend Jet operator-(const Jet& a) { return {-a.value, -a.first, -a.second}; }
  friend Jet operator*(const Jet& a, const Jet& b) {
    return {a.value * b.value, a.value * b.first + a.first * b.value,
            a.value * b.second + 2.0 * a.first * b.first + a.second * b.value};
  }
  friend Jet operator/(const Jet& a, const Jet& b) {
    const double inverse = 1.0 / b.value;
    const Jet reciprocal{inverse, -b.first * inverse * inverse,
                         (2.0 * b.first * b.first * inverse - b.second) * inverse * inverse};
    return a * reciprocal;
  }
};

/// f(a) for f with value f0, derivative f1 and second derivative f2 at a.value (chain rule).
inline Jet compose(const Jet& a, double f0, double f1, double f2) {
  return {f0, f1 * a.first, f2 * a.first * a.first + f1 * a.second};
}
inline Jet sin(const Jet& a) {
  return compose(a, std::sin(a.value), std::cos(a.value), -std::sin(a.value));
}
inline Jet cos(const Jet& a) {
  return compose(a, std::cos(a.value), -std::sin(a.value), -std::cos(a.value));
}
inline Jet sqrt(const Jet& a) {
  const double root = std::sqrt(a.value);
  return compose(a, root, 0.5 / root, -0.25 / (root * a.value));
}
inline Jet atan(const Jet& a) {
  const double q = 1.0 / (1.0 + a.value * a.value);
  return compose(a, std::atan(a.value), q, -2.0 * a.value * q * q);
}

using JetVector3 = Eigen::Matrix<Jet, 3, 1>;
using JetMatrix3 = Eigen::Matrix<Jet, 3, 3>;

}  // namespace monorail::navigation

namespace Eigen {
template <>
struct NumTraits<monorail::navigation::Jet> : GenericNumTraits<monorail::navigation::Jet> {
  using Real = monorail::navigation::Jet;
  using NonInteger = monorail::navigation::Jet;
  using Nested = monorail::navigation::Jet;
  static monorail::navigation::Jet epsilon() { return std::numeric_limits<double>::epsilon(); }
  static monorail::navigation::Jet dummy_precision() { return 1e-12; }
  static int digits10() { return 15; }
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 3,
    AddCost = 3,
    MulCost = 6
  };
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<monorail::navigation::Jet, double, BinaryOp> {
  using ReturnType = monorail::navigation::Jet;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, monorail::navigation::Jet, BinaryOp> {
  using ReturnType = monorail::navigation::Jet;
};
}  // namespace Eigen
