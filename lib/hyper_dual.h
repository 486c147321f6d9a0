// Hyper-dual numbers a + b e1 + c e2 + d e1 e2 (e1^2 = e2^2 = 0, e1 e2 != 0): one evaluation of a
// function templated on the scalar gives f(x), two first derivatives and one exact second
// derivative, with no step size and no cancellation (Fike & Alonso 2011). Seeding x_i with b = 1
// and x_j with c = 1 gives d = d^2 f / dx_i dx_j. Exact Hessians of the transcriptions use it
// (mesh/ode_collocation.h, docs/DECISIONS.md D122); the templated physics of lib/ accepts it as
// it accepts double and std::complex<double> (the internal::Sqrt etc. helpers find the overloads
// below by argument-dependent lookup).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace sailtraj {

struct HyperDual {
  double a = 0, b = 0, c = 0, d = 0;  // value, d/de1, d/de2, d^2/de1de2
  constexpr HyperDual() = default;
  constexpr HyperDual(double value) : a(value) {}  // NOLINT: implicit, as a scalar type must be
  constexpr HyperDual(double value, double e1, double e2, double e12)
      : a(value), b(e1), c(e2), d(e12) {}

  HyperDual& operator+=(const HyperDual& y) {
    a += y.a, b += y.b, c += y.c, d += y.d;
    return *this;
  }
  HyperDual& operator-=(const HyperDual& y) {
    a -= y.a, b -= y.b, c -= y.c, d -= y.d;
    return *this;
  }
  HyperDual& operator*=(const HyperDual& y) {
    *this = HyperDual(a * y.a, a * y.b + b * y.a, a * y.c + c * y.a,
                      a * y.d + b * y.c + c * y.b + d * y.a);
    return *this;
  }
  HyperDual& operator/=(const HyperDual& y);
};

// f(x) from f(a), f'(a) and f''(a): the chain rule to second order.
inline HyperDual ApplyScalar(const HyperDual& x, double f, double df, double d2f) {
  return HyperDual(f, df * x.b, df * x.c, df * x.d + d2f * x.b * x.c);
}

inline HyperDual operator-(const HyperDual& x) { return HyperDual(-x.a, -x.b, -x.c, -x.d); }
inline HyperDual operator+(const HyperDual& x) { return x; }
inline HyperDual operator+(HyperDual x, const HyperDual& y) { return x += y; }
inline HyperDual operator-(HyperDual x, const HyperDual& y) { return x -= y; }
inline HyperDual operator*(HyperDual x, const HyperDual& y) { return x *= y; }
inline HyperDual operator+(HyperDual x, double y) { return x += HyperDual(y); }
inline HyperDual operator+(double x, const HyperDual& y) { return HyperDual(x) += y; }
inline HyperDual operator-(HyperDual x, double y) { return x -= HyperDual(y); }
inline HyperDual operator-(double x, const HyperDual& y) { return HyperDual(x) -= y; }
inline HyperDual operator*(const HyperDual& x, double y) {
  return HyperDual(x.a * y, x.b * y, x.c * y, x.d * y);
}
inline HyperDual operator*(double x, const HyperDual& y) { return y * x; }
inline HyperDual Inverse(const HyperDual& x) {
  const double r = 1.0 / x.a;
  return ApplyScalar(x, r, -r * r, 2.0 * r * r * r);
}
inline HyperDual& HyperDual::operator/=(const HyperDual& y) { return *this *= Inverse(y); }
inline HyperDual operator/(HyperDual x, const HyperDual& y) { return x /= y; }
inline HyperDual operator/(const HyperDual& x, double y) { return x * (1.0 / y); }
inline HyperDual operator/(double x, const HyperDual& y) { return x * Inverse(y); }

// Comparisons look at the value only (the branch a function takes).
inline bool operator<(const HyperDual& x, const HyperDual& y) { return x.a < y.a; }
inline bool operator>(const HyperDual& x, const HyperDual& y) { return x.a > y.a; }
inline bool operator<=(const HyperDual& x, const HyperDual& y) { return x.a <= y.a; }
inline bool operator>=(const HyperDual& x, const HyperDual& y) { return x.a >= y.a; }
inline bool operator==(const HyperDual& x, const HyperDual& y) { return x.a == y.a; }
inline bool operator!=(const HyperDual& x, const HyperDual& y) { return x.a != y.a; }

inline HyperDual sqrt(const HyperDual& x) {
  const double s = std::sqrt(x.a);
  return ApplyScalar(x, s, 0.5 / s, -0.25 / (s * x.a));
}
inline HyperDual sin(const HyperDual& x) {
  const double s = std::sin(x.a), c = std::cos(x.a);
  return ApplyScalar(x, s, c, -s);
}
inline HyperDual cos(const HyperDual& x) {
  const double s = std::sin(x.a), c = std::cos(x.a);
  return ApplyScalar(x, c, -s, -c);
}
inline HyperDual tan(const HyperDual& x) {
  const double t = std::tan(x.a), sec2 = 1.0 + t * t;
  return ApplyScalar(x, t, sec2, 2.0 * t * sec2);
}
inline HyperDual exp(const HyperDual& x) {
  const double e = std::exp(x.a);
  return ApplyScalar(x, e, e, e);
}
inline HyperDual log(const HyperDual& x) {
  return ApplyScalar(x, std::log(x.a), 1.0 / x.a, -1.0 / (x.a * x.a));
}
inline HyperDual pow(const HyperDual& x, double p) {
  const double v = std::pow(x.a, p);
  return ApplyScalar(x, v, p * std::pow(x.a, p - 1.0), p * (p - 1.0) * std::pow(x.a, p - 2.0));
}
inline HyperDual atan(const HyperDual& x) {
  const double q = 1.0 / (1.0 + x.a * x.a);
  return ApplyScalar(x, std::atan(x.a), q, -2.0 * x.a * q * q);
}
inline HyperDual asin(const HyperDual& x) {
  const double q = 1.0 / (1.0 - x.a * x.a), s = std::sqrt(q);
  return ApplyScalar(x, std::asin(x.a), s, x.a * q * s);
}
inline HyperDual acos(const HyperDual& x) {
  const double q = 1.0 / (1.0 - x.a * x.a), s = std::sqrt(q);
  return ApplyScalar(x, std::acos(x.a), -s, -x.a * q * s);
}
// atan2 through atan of the better-conditioned ratio; the branch's constant (+-pi/2, +-pi) has
// no derivatives, so only the value is taken from std::atan2.
inline HyperDual atan2(const HyperDual& y, const HyperDual& x) {
  HyperDual t = std::abs(x.a) >= std::abs(y.a) ? atan(y / x) : -atan(x / y);
  t.a = std::atan2(y.a, x.a);
  return t;
}
inline HyperDual abs(const HyperDual& x) { return x.a < 0 ? -x : x; }
inline bool isfinite(const HyperDual& x) {
  return std::isfinite(x.a) && std::isfinite(x.b) && std::isfinite(x.c) && std::isfinite(x.d);
}

}  // namespace sailtraj

namespace Eigen {

template <>
struct NumTraits<sailtraj::HyperDual> : NumTraits<double> {
  using Real = sailtraj::HyperDual;
  using NonInteger = sailtraj::HyperDual;
  using Nested = sailtraj::HyperDual;
  using Literal = sailtraj::HyperDual;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 4,
    AddCost = 4,
    MulCost = 12,
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};

// double and HyperDual mix in expressions (a double matrix times a HyperDual vector etc.).
template <typename BinaryOp>
struct ScalarBinaryOpTraits<sailtraj::HyperDual, double, BinaryOp> {
  using ReturnType = sailtraj::HyperDual;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, sailtraj::HyperDual, BinaryOp> {
  using ReturnType = sailtraj::HyperDual;
};

}  // namespace Eigen
