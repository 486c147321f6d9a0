#include "sailtraj/lib/kepler_elements.h"

#include <Eigen/Geometry>  // Vec3d::cross
#include <cmath>
#include <limits>
#include <numbers>

namespace sailtraj {
namespace {

double WrapTwoPi(double a) {
  double w = std::fmod(a, 2.0 * std::numbers::pi);
  if (w < 0) w += 2.0 * std::numbers::pi;
  return w;
}

}  // namespace

double KeplerElements::ApogeeRadiusKm() const {
  if (e >= 1.0) return std::numeric_limits<double>::infinity();
  return a_km * (1.0 + e);
}

KeplerElements CartesianToElements(const CartesianKm& s, double mu) {
  const Vec3d& r = s.r_km;
  const Vec3d& v = s.v_kms;
  const double rn = r.norm();
  const Vec3d h = r.cross(v);
  const double hn = h.norm();
  const Vec3d e_vec = v.cross(h) / mu - r / rn;
  const double e = e_vec.norm();
  const double energy = 0.5 * v.squaredNorm() - mu / rn;

  KeplerElements k;
  k.e = e;
  k.a_km = std::abs(energy) > 0 ? -mu / (2.0 * energy) : std::numeric_limits<double>::infinity();
  const double hxy = std::hypot(h(0), h(1));
  k.i = std::atan2(hxy, h(2));
  const bool equatorial = hxy <= kDegenerateTol * hn;
  const bool circular = e <= kDegenerateTol;

  // Reference direction in the orbit plane from which argp (or u) is measured.
  Vec3d node;
  if (equatorial) {
    node = Vec3d::UnitX();
    k.raan = 0.0;
  } else {
    node = Vec3d(-h(1), h(0), 0.0) / hxy;
    k.raan = WrapTwoPi(std::atan2(node(1), node(0)));
  }
  const Vec3d hhat = h / hn;
  // Signed angle from a to b about hhat.
  auto angle = [&](const Vec3d& a, const Vec3d& b) {
    return std::atan2(a.cross(b).dot(hhat), a.dot(b));
  };
  if (circular) {
    k.argp = 0.0;
    k.ta = WrapTwoPi(angle(node, r));
  } else {
    k.argp = WrapTwoPi(angle(node, e_vec));
    k.ta = WrapTwoPi(angle(e_vec, r));
  }
  return k;
}

CartesianKm ElementsToCartesian(const KeplerElements& k, double mu) {
  const double p = k.a_km * (1.0 - k.e * k.e);
  const double c = std::cos(k.ta), s = std::sin(k.ta);
  const double rn = p / (1.0 + k.e * c);
  const Vec3d r_pf(rn * c, rn * s, 0.0);
  const double f = std::sqrt(mu / p);
  const Vec3d v_pf(-f * s, f * (k.e + c), 0.0);
  const Mat3d Q = RotationZ<double>(k.raan) * RotationX<double>(k.i) * RotationZ<double>(k.argp);
  return CartesianKm{Q * r_pf, Q * v_pf};
}

}  // namespace sailtraj
