// Eclipses: the fraction of the Sun's disc seen from a point that the Earth and the Moon leave
// uncovered (the lit fraction: 1 in full sun, 0 in the umbra), by the conical shadow model of
// Montenbruck & Gill (2000, Sec. 3.4.2): the Sun and the occulting body are discs of apparent
// radii a = asin(R_sun / |s - p|) and b = asin(R_body / |o - p|) at an apparent separation c,
// and the covered part is the exact overlap area of the two discs (flat, in angle units):
//   c >= a + b       : lit 1 (outside the penumbra cone)
//   c <= b - a       : lit 0 (inside the umbra cone)
//   c <= a - b       : lit 1 - b^2 / a^2 (annular: inside the antumbra)
//   otherwise        : lit 1 - A / (pi a^2), A the lens of two circular segments,
//                      A = a^2 S(phi_a) + b^2 S(phi_b), S(phi) = phi - sin(phi) cos(phi),
//                      with the chord's half-length y and its distance x from the Sun's centre
//                      x = (c^2 + a^2 - b^2) / (2 c), y = sqrt((a+b-c)(b+c-a)(c+a-b)(a+b+c)) / (2
//                      c), phi_a = atan2(y, x), phi_b = atan2(y, c - x)
// (the textbook a^2 acos(x / a) + b^2 acos((c - x) / b) - c y is the same area, but for b >> a it
// loses up to 1e-5 of the Sun's disc to rounding near the cones, where acos nears 0; S is summed
// as its series for phi < 0.1).
// The umbra cone of a body of radius R at a distance d from the Sun ends L = d R / (R_sun - R)
// behind it (1.38e6 km for the Earth, 3.7e5 km for the Moon).
//
// Both shadows: lit = lit_Earth * lit_Moon, exact whenever at most one body covers part of the
// Sun (the two can cover it together only where the Moon's shadow falls on the Earth's penumbra,
// a few hours a year near a solar eclipse); then the product counts the doubly covered part twice.
//
// The smoothed form for the collocation, whose exact form has kinks at c = |a - b| and c = a + b:
//   lit_s = lit_min + (1 - lit_min) / (1 + exp(-(c - b) / (w a)))
// with lit_min the lit fraction at c = 0 (0 when b >= a, else 1 - b^2 / a^2), centred where the
// Sun's centre is on the body's limb (the exact fraction is 1/2 there for b >> a), and the width
// w in units of the Sun's apparent radius. For b >> a (the Earth and the Moon seen from near them)
// the exact form is the straight-edge profile 1 - (acos(d) - d sqrt(1 - d^2)) / pi of
// d = (c - b) / a, and w = 0.31 is its minimax logistic: max difference 0.039 (w = pi/8, which
// matches the slope at c = b, gives 0.075; w = 0.2, 0.134). The integral of the difference
// across the shadow is independent of w (both are symmetric about c = b up to the limb's
// curvature), so the time in shadow is kept: docs/ephemeris.md, tests/lib/eclipse_test.cc.
//
// Templated on the scalar (double, std::complex<double>, HyperDual; explicit instantiations in
// eclipse.cc). Units: any one length unit for every position and radius.
#pragma once

#include <numbers>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// The Sun's radius: the IAU 2015 nominal solar radius [km].
inline constexpr double kSunRadiusKm = 695700.0;
// The default width w of the smoothed shadow [Sun radii], the minimax one (header comment).
inline constexpr double kDefaultShadowWidth = 0.31;

// The geometry seen from the point: apparent radii a (Sun), b (body) and separation c [rad].
template <typename T>
struct ShadowGeometry {
  T sun_radius;
  T body_radius;
  T separation;
};
template <typename T>
ShadowGeometry<T> ShadowGeometryOf(const Vec3<T>& point, const Vec3<T>& sun, const Vec3<T>& body,
                                   double body_radius, double sun_radius = kSunRadiusKm);

// The exact conical lit fraction of the Sun behind one body (the table above) [-].
template <typename T>
T LitFractionBehind(const ShadowGeometry<T>& g);
// The smoothed lit fraction of width w [Sun radii] behind one body [-].
template <typename T>
T SmoothLitFractionBehind(const ShadowGeometry<T>& g, double width = kDefaultShadowWidth);

// The lit fraction at `point` with the Earth at the origin and the Sun and the Moon at `sun`
// and `moon` (Earth-centred, same unit: km; the radii kEarthRadiusKm, kMoonRadiusKm,
// kSunRadiusKm). width <= 0: the exact form, else the smoothed one of that width.
template <typename T>
T LitFraction(const Vec3<T>& point, const Vec3<T>& sun, const Vec3<T>& moon, double width = 0.0);

// The length of a body's umbra cone behind it, for a body of radius R at distance d from the
// Sun: d R / (R_sun - R) [unit of d].
double UmbraLength(double sun_distance, double body_radius, double sun_radius = kSunRadiusKm);

}  // namespace sailtraj
