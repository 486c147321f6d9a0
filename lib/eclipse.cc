#include "sailtraj/lib/eclipse.h"

#include <cmath>
#include <complex>
#include <type_traits>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

using std::acos;
using std::asin;
using std::exp;

template <typename T>
T Dot(const Vec3<T>& a, const Vec3<T>& b) {  // no conjugation (Eigen's dot() conjugates)
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

// acos with its argument clamped to [-1, 1] for the real scalars (rounding on the axis).
template <typename T>
T SafeAcos(T x) {
  if constexpr (!std::is_same_v<T, std::complex<double>>) {
    if (x > T(1)) x = T(1);
    if (x < T(-1)) x = T(-1);
  }
  return acos(x);
}

// Value comparisons: the real part for the complex step, the value for HyperDual.
template <typename T>
double Value(const T& v) {
  if constexpr (std::is_same_v<T, std::complex<double>>) {
    return v.real();
  } else if constexpr (std::is_same_v<T, HyperDual>) {
    return v.a;
  } else {
    return v;
  }
}

// atan2(y, x) for y > 0, in (0, pi): for the complex step atan(y / x) shifted by pi when x < 0.
template <typename T>
T Atan2Positive(const T& y, const T& x) {
  if constexpr (std::is_same_v<T, std::complex<double>>) {
    using std::atan;
    const T t = atan(y / x);
    return x.real() < 0 ? t + std::numbers::pi : t;
  } else {
    using std::atan2;
    return atan2(y, x);
  }
}

// S(phi) = phi - sin(phi) cos(phi), twice the area of a unit circle's segment of half-angle phi
// over 2; its series 2 phi^3 / 3 - 2 phi^5 / 15 + 4 phi^7 / 315 - 2 phi^9 / 2835 +
// 4 phi^11 / 155925 below 0.1 (next term < 1e-16 of the sum), where the difference cancels.
template <typename T>
T Segment(const T& phi) {
  if (Value(phi) < 0.1) {
    const T p2 = phi * phi;
    return phi * p2 *
           (T(2.0 / 3.0) +
            p2 * (T(-2.0 / 15.0) +
                  p2 * (T(4.0 / 315.0) + p2 * (T(-2.0 / 2835.0) + p2 * T(4.0 / 155925.0)))));
  }
  using std::cos;
  using std::sin;
  return phi - sin(phi) * cos(phi);
}

// The lit fraction inside the body's disc centre (c = 0): 0, or 1 - b^2/a^2 when annular.
template <typename T>
T LitAtCentre(const ShadowGeometry<T>& g) {
  if (Value(g.body_radius) >= Value(g.sun_radius)) return T(0);
  return T(1) - (g.body_radius * g.body_radius) / (g.sun_radius * g.sun_radius);
}

}  // namespace

template <typename T>
ShadowGeometry<T> ShadowGeometryOf(const Vec3<T>& point, const Vec3<T>& sun, const Vec3<T>& body,
                                   double body_radius, double sun_radius) {
  const Vec3<T> s = sun - point, o = body - point;
  const T ds = internal::Sqrt(Dot<T>(s, s)), dob = internal::Sqrt(Dot<T>(o, o));
  ShadowGeometry<T> g;
  g.sun_radius = asin(T(sun_radius) / ds);
  g.body_radius = asin(T(body_radius) / dob);  // the point is outside the body
  g.separation = SafeAcos<T>(Dot<T>(s, o) / (ds * dob));
  return g;
}

template <typename T>
T LitFractionBehind(const ShadowGeometry<T>& g) {
  const T a = g.sun_radius, b = g.body_radius, c = g.separation;
  const double av = Value(a), bv = Value(b), cv = Value(c);
  if (cv >= av + bv) return T(1);
  if (cv <= bv - av) return T(0);
  if (cv <= av - bv) return LitAtCentre(g);
  const T x = ((c - b) * (c + b) + a * a) / (T(2) * c);
  const T y = internal::Sqrt((a + b - c) * (b + c - a) * (c + a - b) * (a + b + c)) / (T(2) * c);
  const T area = a * a * Segment(Atan2Positive(y, x)) + b * b * Segment(Atan2Positive(y, c - x));
  return T(1) - area / (T(std::numbers::pi) * a * a);
}

template <typename T>
T SmoothLitFractionBehind(const ShadowGeometry<T>& g, double width) {
  const T lo = LitAtCentre(g);
  const T z = (g.separation - g.body_radius) / (T(width) * g.sun_radius);
  return lo + (T(1) - lo) / (T(1) + exp(-z));
}

template <typename T>
T LitFraction(const Vec3<T>& point, const Vec3<T>& sun, const Vec3<T>& moon, double width) {
  const ShadowGeometry<T> ge = ShadowGeometryOf<T>(point, sun, Vec3<T>::Zero(), kEarthRadiusKm);
  const ShadowGeometry<T> gm = ShadowGeometryOf<T>(point, sun, moon, kMoonRadiusKm);
  if (width <= 0.0) return LitFractionBehind<T>(ge) * LitFractionBehind<T>(gm);
  return SmoothLitFractionBehind<T>(ge, width) * SmoothLitFractionBehind<T>(gm, width);
}

double UmbraLength(double sun_distance, double body_radius, double sun_radius) {
  return sun_distance * body_radius / (sun_radius - body_radius);
}

#define SAILTRAJ_INSTANTIATE_ECLIPSE(T)                                                          \
  template ShadowGeometry<T> ShadowGeometryOf<T>(const Vec3<T>&, const Vec3<T>&, const Vec3<T>&, \
                                                 double, double);                                \
  template T LitFractionBehind<T>(const ShadowGeometry<T>&);                                     \
  template T SmoothLitFractionBehind<T>(const ShadowGeometry<T>&, double);                       \
  template T LitFraction<T>(const Vec3<T>&, const Vec3<T>&, const Vec3<T>&, double);
SAILTRAJ_INSTANTIATE_ECLIPSE(double)
SAILTRAJ_INSTANTIATE_ECLIPSE(std::complex<double>)
SAILTRAJ_INSTANTIATE_ECLIPSE(HyperDual)
#undef SAILTRAJ_INSTANTIATE_ECLIPSE

}  // namespace sailtraj
