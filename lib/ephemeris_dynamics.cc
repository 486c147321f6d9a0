#include "sailtraj/lib/ephemeris_dynamics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <sstream>

#include "sailtraj/lib/eclipse.h"
#include "sailtraj/lib/hyper_dual.h"
#include "sailtraj/lib/validation.h"

namespace sailtraj {
namespace {

template <typename T>
T Dot(const Vec3<T>& a, const Vec3<T>& b) {  // no conjugation (Eigen's dot() conjugates)
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}
template <typename T>
Vec3<T> Cross(const Vec3<T>& a, const Vec3<T>& b) {
  return Vec3<T>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}

// mu_k [(s - r) / |s - r|^3 - s / |s|^3]: the third-body term of a body at s.
template <typename T>
Vec3<T> ThirdBody(double mu, const Vec3d& s, const Vec3<T>& r) {
  const Vec3<T> d = s.cast<T>() - r;
  const T d2 = Dot<T>(d, d);
  const double s3 = std::pow(s.squaredNorm(), 1.5);
  const Vec3d indirect = (mu / s3) * s;
  return (T(mu) / (d2 * internal::Sqrt(d2))) * d - indirect.cast<T>();
}

}  // namespace

bool EphemerisModel::Validate(std::string* message) const {
  auto invalid = [message](const char* name, double v, const char* rule) {
    std::ostringstream os;
    os.precision(17);
    os << "EphemerisModel." << name << " = " << v << " " << rule;
    return ValidIfEmpty(os.str(), message);
  };
  if (!(std::isfinite(mu_earth) && mu_earth > 0.0))
    return invalid("mu_earth", mu_earth, "must be positive and finite");
  if (!(std::isfinite(mu_moon) && mu_moon >= 0.0))
    return invalid("mu_moon", mu_moon, "must be non-negative and finite");
  if (!(std::isfinite(mu_sun) && mu_sun >= 0.0))
    return invalid("mu_sun", mu_sun, "must be non-negative and finite");
  if (!(std::isfinite(a0_kms2) && a0_kms2 >= 0.0))
    return invalid("a0_kms2", a0_kms2, "must be non-negative and finite");
  if (!std::isfinite(shadow_width))
    return invalid("shadow_width", shadow_width, "must be finite (<= 0: the exact shadow)");
  return optics.Validate(message);
}

template <typename T>
Mat3<T> EphemerisSunSailFrame(const ThirdBodies& bodies, const Vec3<T>& r) {
  const Vec3<T> d = r - bodies.sun_km.cast<T>();
  const Vec3<T> u = d / internal::Sqrt(Dot<T>(d, d));
  const Vec3d zd = bodies.moon_km.cross(bodies.moon_v_kms).normalized();
  const Vec3<T> zxu = Cross<T>(zd.cast<T>(), u);
  const Vec3<T> theta = zxu / internal::Sqrt(Dot<T>(zxu, zxu));
  Mat3<T> R;
  R.col(0) = u;
  R.col(1) = theta;
  R.col(2) = Cross<T>(u, theta);
  return R;
}

template <typename T>
Vec3<T> EphemerisGravity(const EphemerisModel& m, const ThirdBodies& bodies, const Vec3<T>& r) {
  const T r2 = Dot<T>(r, r);
  Vec3<T> a = (T(-m.mu_earth) / (r2 * internal::Sqrt(r2))) * r;
  if (m.moon_gravity) a += ThirdBody<T>(m.mu_moon, bodies.moon_km, r);
  if (m.sun_gravity) a += ThirdBody<T>(m.mu_sun, bodies.sun_km, r);
  return a;
}

template <typename T>
Vec3<T> EphemerisSailAcceleration(const EphemerisModel& m, const ThirdBodies& bodies,
                                  const Vec3<T>& r, const Vec3<T>& n_ssf) {
  if (m.a0_kms2 == 0.0) return Vec3<T>::Zero();
  const Mat3<T> R = EphemerisSunSailFrame<T>(bodies, r);
  const Vec3<T> d = r - bodies.sun_km.cast<T>();
  const T scale = T(m.a0_kms2 * kAuKm * kAuKm) / Dot<T>(d, d);  // a0 (1 AU / |r - s|)^2
  // In the Sun-sail frame u = [1, 0, 0], so the optics formula needs only n_ssf.
  const Vec3<T> a_ssf =
      SailOpticsAcceleration<T>(OpticsCoefficients(m.optics), n_ssf, Vec3<T>::UnitX());
  Vec3<T> a = (R * a_ssf) * scale;
  if (m.eclipses)
    a *= LitFraction<T>(r, bodies.sun_km.cast<T>(), bodies.moon_km.cast<T>(), m.shadow_width);
  return a;
}

template <typename T>
State<T> EphemerisDynamics(const EphemerisModel& m, const ThirdBodies& bodies, const State<T>& x,
                           const Vec3<T>& n_ssf, bool sail_on) {
  const Vec3<T> r = x.template head<3>();
  Vec3<T> a = EphemerisGravity<T>(m, bodies, r);
  if (sail_on) a += EphemerisSailAcceleration<T>(m, bodies, r, n_ssf);
  State<T> f;
  f.template head<3>() = x.template tail<3>();
  f.template tail<3>() = a;
  return f;
}

#define SAILTRAJ_INSTANTIATE_EPHEMERIS_DYNAMICS(T)                                                 \
  template Mat3<T> EphemerisSunSailFrame<T>(const ThirdBodies&, const Vec3<T>&);                   \
  template Vec3<T> EphemerisGravity<T>(const EphemerisModel&, const ThirdBodies&, const Vec3<T>&); \
  template Vec3<T> EphemerisSailAcceleration<T>(const EphemerisModel&, const ThirdBodies&,         \
                                                const Vec3<T>&, const Vec3<T>&);                   \
  template State<T> EphemerisDynamics<T>(const EphemerisModel&, const ThirdBodies&,                \
                                         const State<T>&, const Vec3<T>&, bool);
SAILTRAJ_INSTANTIATE_EPHEMERIS_DYNAMICS(double)
SAILTRAJ_INSTANTIATE_EPHEMERIS_DYNAMICS(std::complex<double>)
SAILTRAJ_INSTANTIATE_EPHEMERIS_DYNAMICS(HyperDual)
#undef SAILTRAJ_INSTANTIATE_EPHEMERIS_DYNAMICS

}  // namespace sailtraj
