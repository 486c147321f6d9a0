#include "sailtraj/lib/synodic_ephemeris_dynamics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>
#include <string>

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
template <typename T>
T Norm(const Vec3<T>& a) {
  return internal::Sqrt(Dot<T>(a, a));
}

// The table time [s] of the CR3BP time t [TU].
template <typename T>
T TableTime(const SynodicEphemerisModel& m, const T& t_tu) {
  return T(m.t_ref_s) + (t_tu - T(m.t_ref_tu)) * T(kTimeUnitS);
}

bool InUnitInterval(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

bool EphemerisHomotopy::Validate(std::string* message) const {
  const double values[5] = {moon, gravity, sun, eclipses, optics};
  const char* names[5] = {"moon", "gravity", "sun", "eclipses", "optics"};
  for (int i = 0; i < 5; ++i) {
    if (!InUnitInterval(values[i])) {
      std::ostringstream os;
      os.precision(17);
      os << "EphemerisHomotopy." << names[i] << " = " << values[i] << " must be in [0, 1]";
      return ValidIfEmpty(os.str(), message);
    }
  }
  return ValidIfEmpty("", message);
}

bool SynodicEphemerisModel::Validate(std::string* message) const {
  auto invalid = [message](const char* name, double v, const char* rule) {
    std::ostringstream os;
    os.precision(17);
    os << "SynodicEphemerisModel." << name << " = " << v << " " << rule;
    return ValidIfEmpty(os.str(), message);
  };
  if (!bodies) return ValidIfEmpty("SynodicEphemerisModel.bodies is not set", message);
  if (!(std::isfinite(mu) && mu > 0.0 && mu < 0.5)) return invalid("mu", mu, "must be in (0, 0.5)");
  if (!(std::isfinite(a0) && a0 >= 0.0)) return invalid("a0", a0, "must be non-negative");
  if (!std::isfinite(t_ref_tu)) return invalid("t_ref_tu", t_ref_tu, "must be finite");
  if (!std::isfinite(t_ref_s)) return invalid("t_ref_s", t_ref_s, "must be finite");
  if (!std::isfinite(shadow_width))
    return invalid("shadow_width", shadow_width, "must be finite (<= 0: the exact shadow)");
  if (!homotopy.Validate(message)) return false;
  return optics.Validate(message);
}

SynodicEphemerisModel MakeSynodicEphemerisModel(const SailModel& cr3bp,
                                                const TtJulianDate& epoch_at_t_ref, double t_ref_tu,
                                                double t_begin_tu, double t_end_tu,
                                                const std::string& field) {
  if (!(std::isfinite(t_begin_tu) && std::isfinite(t_end_tu) && t_end_tu > t_begin_tu))
    throw std::invalid_argument(field + ": the CR3BP time span [" + std::to_string(t_begin_tu) +
                                ", " + std::to_string(t_end_tu) +
                                "] TU must be finite and increasing");
  const double margin_days = 1.0;
  const double begin_days = std::min(t_begin_tu, t_ref_tu) - t_ref_tu;  // <= 0, in TU
  const double end_days = std::max(t_end_tu, t_ref_tu) - t_ref_tu;
  const TtJulianDate start = AddDays(epoch_at_t_ref, begin_days * kTimeUnitDays - margin_days);
  const double span_s = (end_days - begin_days) * kTimeUnitS + 2.0 * margin_days * kSecondsPerDay;
  SynodicEphemerisModel m;
  m.bodies = std::make_shared<const SunMoonChebyshev>(start, span_s, 0.0, 0, field);
  m.t_ref_tu = t_ref_tu;
  m.t_ref_s = -begin_days * kTimeUnitS + margin_days * kSecondsPerDay;
  m.mu = cr3bp.mu;
  m.a0 = cr3bp.a0;
  m.omega_s = cr3bp.omega_s;
  m.theta_s0 = cr3bp.theta_s0;
  const BodyKinematics<double> moon = m.bodies->Moon(m.t_ref_s);
  const Vec3d ex = moon.r.normalized();
  const Vec3d ez = moon.r.cross(moon.v).normalized();
  m.circular_x = ex;
  m.circular_y = ez.cross(ex);
  return m;
}

TtJulianDate EpochOf(const SynodicEphemerisModel& m, double t_tu) {
  return AddDays(m.bodies->epoch(), TableTime<double>(m, t_tu) / kSecondsPerDay);
}

template <typename T>
BodyKinematics<T> HomotopyMoon(const SynodicEphemerisModel& m, const T& t_tu) {
  const double s = m.homotopy.moon;
  BodyKinematics<T> truth;
  if (s > 0.0) truth = m.bodies->Moon<T>(TableTime<T>(m, t_tu));
  if (s == 1.0) return truth;
  // The circular Moon: radius 1 DU, 1 rad/TU.
  const T th = t_tu - T(m.t_ref_tu);
  const T c = internal::Cos(th), sn = internal::Sin(th);
  const Vec3<T> X = m.circular_x.cast<T>(), Y = m.circular_y.cast<T>();
  const double l0 = kLengthUnitKm, n = 1.0 / kTimeUnitS;
  const Vec3<T> radial = c * X + sn * Y, along = c * Y - sn * X;
  BodyKinematics<T> circ;
  circ.r = T(l0) * radial;
  circ.v = T(l0 * n) * along;
  circ.a = T(-l0 * n * n) * radial;
  circ.j = T(-l0 * n * n * n) * along;
  if (s == 0.0) return circ;
  const T a = T(1.0 - s), b = T(s);
  BodyKinematics<T> out;
  out.r = a * circ.r + b * truth.r;
  out.v = a * circ.v + b * truth.v;
  out.a = a * circ.a + b * truth.a;
  out.j = a * circ.j + b * truth.j;
  return out;
}

template <typename T>
SynodicEphemerisFrame<T> SynodicEphemerisFrameAt(const SynodicEphemerisModel& m, const T& t_tu) {
  const BodyKinematics<T> k = HomotopyMoon<T>(m, t_tu);
  SynodicEphemerisFrame<T> f;
  f.moon_r = k.r;
  f.moon_a = k.a;
  f.l = Norm<T>(k.r);
  const Vec3<T> ex = k.r / f.l;
  const Vec3<T> h = Cross<T>(k.r, k.v);
  const T hn = Norm<T>(h);
  const Vec3<T> ez = h / hn;
  const Vec3<T> ey = Cross<T>(ez, ex);
  f.C.col(0) = ex;
  f.C.col(1) = ey;
  f.C.col(2) = ez;
  f.l_dot = Dot<T>(k.v, ex);
  f.l_ddot = (Dot<T>(k.v, k.v) + Dot<T>(k.r, k.a)) / f.l - f.l_dot * f.l_dot / f.l;
  const Vec3<T> h_dot = Cross<T>(k.r, k.a);
  const T hn_dot = Dot<T>(h, h_dot) / hn;
  const T az = Dot<T>(k.a, ez);
  // z' = h' / |h| - h |h|' / |h|^2, so a . z' = (a . h') / |h| - (a . z) |h|' / |h|.
  const T az_dot = Dot<T>(k.j, ez) + Dot<T>(k.a, h_dot) / hn - az * hn_dot / hn;
  const T l2 = f.l * f.l;
  f.w = Vec3<T>(f.l * az / hn, T(0), hn / l2);
  f.w_dot = Vec3<T>(f.l_dot * az / hn + f.l * az_dot / hn - f.l * az * hn_dot / (hn * hn), T(0),
                    hn_dot / l2 - T(2) * hn * f.l_dot / (l2 * f.l));
  f.b = T(m.mu) * k.r;
  f.b_dot = T(m.mu) * k.v;
  return f;
}

template <typename T>
State<T> SynodicToGcrs(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& rho) {
  const SynodicEphemerisFrame<T> f = SynodicEphemerisFrameAt<T>(m, t_tu);
  const Vec3<T> p = rho.template head<3>();
  const Vec3<T> p_dot = rho.template tail<3>() / T(kTimeUnitS);
  State<T> x;
  x.template head<3>() = f.b + f.C * (p * f.l);
  x.template tail<3>() = f.b_dot + f.C * (p * f.l_dot + (Cross<T>(f.w, p) + p_dot) * f.l);
  return x;
}

template <typename T>
State<T> GcrsToSynodic(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& x) {
  const SynodicEphemerisFrame<T> f = SynodicEphemerisFrameAt<T>(m, t_tu);
  const Mat3<T> Ct = f.C.transpose();
  const Vec3<T> p = Ct * (x.template head<3>() - f.b) / f.l;
  const Vec3<T> p_dot =
      (Ct * (x.template tail<3>() - f.b_dot) - p * f.l_dot) / f.l - Cross<T>(f.w, p);
  State<T> rho;
  rho.template head<3>() = p;
  rho.template tail<3>() = p_dot * T(kTimeUnitS);
  return rho;
}

namespace {

// The incoming light's direction in the frame's axes, the Sun's distance from the sail [km] and
// the sail's GCRS position [km], for the homotopy's Sun.
template <typename T>
struct Light {
  Vec3<T> u;
  T distance;
  Vec3<T> r;
};

template <typename T>
Light<T> LightAt(const SynodicEphemerisModel& m, const SynodicEphemerisFrame<T>& f, const T& t_tu,
                 const Vec3<T>& p) {
  Light<T> L;
  L.r = f.b + f.C * (p * f.l);
  const double s = m.homotopy.sun;
  const T ang = T(m.omega_s) * t_tu + T(m.theta_s0);
  const Vec3<T> u0(-internal::Cos(ang), internal::Sin(ang), T(0));  // -r4_hat (Eq. 13)
  if (s == 0.0) {
    L.u = u0;
    L.distance = T(kAuKm);
    return L;
  }
  const Vec3<T> sun = m.bodies->SunPosition<T>(TableTime<T>(m, t_tu));
  const Vec3<T> d = L.r - sun;
  const T dn = Norm<T>(d);
  const Vec3<T> u1 = f.C.transpose() * (d / dn);
  if (s == 1.0) {
    L.u = u1;
    L.distance = dn;
    return L;
  }
  const Vec3<T> u = T(1.0 - s) * u0 + T(s) * u1;
  L.u = u / Norm<T>(u);
  L.distance = T(1.0 - s) * T(kAuKm) + T(s) * dn;
  return L;
}

template <typename T>
T LitFractionOf(const SynodicEphemerisModel& m, const SynodicEphemerisFrame<T>& f,
                const Light<T>& L) {
  const double s = m.homotopy.eclipses;
  if (s == 0.0) return T(1);
  // The Sun along the blended light direction at the blended distance.
  const Vec3<T> sun = L.r - f.C * (L.u * L.distance);
  const T nu = LitFraction<T>(L.r, sun, f.moon_r, m.shadow_width);
  return T(1.0 - s) + T(s) * nu;
}

// mu_k [(s - r) / |s - r|^3 - s / |s|^3].
template <typename T>
Vec3<T> ThirdBody(const T& mu, const Vec3<T>& s, const Vec3<T>& r) {
  const Vec3<T> d = s - r;
  const T d2 = Dot<T>(d, d);
  const T s2 = Dot<T>(s, s);
  return (mu / (d2 * internal::Sqrt(d2))) * d - (mu / (s2 * internal::Sqrt(s2))) * s;
}

}  // namespace

template <typename T>
T SynodicEphemerisLitFraction(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& rho) {
  const SynodicEphemerisFrame<T> f = SynodicEphemerisFrameAt<T>(m, t_tu);
  return LitFractionOf<T>(m, f, LightAt<T>(m, f, t_tu, rho.template head<3>()));
}

template <typename T>
State<T> SynodicEphemerisDynamics(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& x,
                                  const Vec3<T>& n_ssf, bool sail_on) {
  const SynodicEphemerisFrame<T> f = SynodicEphemerisFrameAt<T>(m, t_tu);
  const Vec3<T> p = x.template head<3>();
  const Vec3<T> pv = x.template tail<3>();  // [l/TU]
  const double tu = kTimeUnitS;
  const Light<T> L = LightAt<T>(m, f, t_tu, p);
  // Gravity [km/s^2] at the sail's GCRS position, minus the barycentre's acceleration.
  const double sm = m.homotopy.gravity;
  const double gm_sum0 = kLengthUnitKm * kLengthUnitKm * kLengthUnitKm / (tu * tu);
  const T gm_e = T((1.0 - sm) * (1.0 - m.mu) * gm_sum0 + sm * m.mu_earth);
  const T gm_m = T((1.0 - sm) * m.mu * gm_sum0 + sm * m.mu_moon);
  const T r2 = Dot<T>(L.r, L.r);
  Vec3<T> g = (-gm_e / (r2 * internal::Sqrt(r2))) * L.r + ThirdBody<T>(gm_m, f.moon_r, L.r);
  if (m.homotopy.sun > 0.0) {
    const Vec3<T> sun = m.bodies->SunPosition<T>(TableTime<T>(m, t_tu));
    g += ThirdBody<T>(T(m.homotopy.sun * m.mu_sun), sun, L.r);
  }
  g -= T(m.mu) * f.moon_a;
  // Frame terms in TU.
  const Vec3<T> W = f.w * T(tu), Wd = f.w_dot * T(tu * tu);
  const T L1 = f.l_dot * T(tu) / f.l, L2 = f.l_ddot * T(tu * tu) / f.l;
  const Vec3<T> Wxp = Cross<T>(W, p);
  Vec3<T> acc = (f.C.transpose() * g) * (T(tu * tu) / f.l) - L2 * p - T(2) * L1 * (Wxp + pv) -
                Cross<T>(Wd, p) - Cross<T>(W, Wxp) - T(2) * Cross<T>(W, pv);
  if (sail_on && m.a0 != 0.0) {
    // The Sun-sail frame in the frame's axes: [u, theta, phi], theta = z x u / |z x u|.
    const Vec3<T> zxu(-L.u(1), L.u(0), T(0));
    const Vec3<T> theta = zxu / Norm<T>(zxu);
    Mat3<T> R;
    R.col(0) = L.u;
    R.col(1) = theta;
    R.col(2) = Cross<T>(L.u, theta);
    const double so = m.homotopy.optics;
    SailOpticsCoefficients c;  // ideal
    if (so > 0.0) {
      const SailOpticsCoefficients chosen = OpticsCoefficients(m.optics);
      c.c_nn = (1.0 - so) * 1.0 + so * chosen.c_nn;
      c.c_n = so * chosen.c_n;
      c.c_u = so * chosen.c_u;
    }
    const Vec3<T> a_ssf = SailOpticsAcceleration<T>(c, n_ssf, Vec3<T>::UnitX());
    const T au_over_d = T(kAuKm) / L.distance;
    // a0 [DU/TU^2] with DU = kLengthUnitKm, in units of l / TU^2: times DU / l.
    const T scale =
        T(m.a0) * au_over_d * au_over_d * T(kLengthUnitKm) / f.l * LitFractionOf<T>(m, f, L);
    acc += (R * a_ssf) * scale;
  }
  State<T> out;
  out.template head<3>() = pv;
  out.template tail<3>() = acc;
  return out;
}

double TrueSynodicSunAngle(const SynodicEphemerisModel& m, double t_tu) {
  const double ts = TableTime<double>(m, t_tu);
  const BodyKinematics<double> moon = m.bodies->Moon(ts);
  const Vec3d sun = m.bodies->Sun(ts).r;
  const Vec3d ex = moon.r.normalized();
  const Vec3d ez = moon.r.cross(moon.v).normalized();
  const Vec3d ey = ez.cross(ex);
  const Vec3d d = sun - m.mu * moon.r;
  return std::atan2(-d.dot(ey), d.dot(ex));
}

#define SAILTRAJ_INSTANTIATE_SYNODIC_EPHEMERIS(T)                                              \
  template BodyKinematics<T> HomotopyMoon<T>(const SynodicEphemerisModel&, const T&);          \
  template SynodicEphemerisFrame<T> SynodicEphemerisFrameAt<T>(const SynodicEphemerisModel&,   \
                                                               const T&);                      \
  template State<T> SynodicToGcrs<T>(const SynodicEphemerisModel&, const T&, const State<T>&); \
  template State<T> GcrsToSynodic<T>(const SynodicEphemerisModel&, const T&, const State<T>&); \
  template T SynodicEphemerisLitFraction<T>(const SynodicEphemerisModel&, const T&,            \
                                            const State<T>&);                                  \
  template State<T> SynodicEphemerisDynamics<T>(const SynodicEphemerisModel&, const T&,        \
                                                const State<T>&, const Vec3<T>&, bool);
SAILTRAJ_INSTANTIATE_SYNODIC_EPHEMERIS(double)
SAILTRAJ_INSTANTIATE_SYNODIC_EPHEMERIS(std::complex<double>)
SAILTRAJ_INSTANTIATE_SYNODIC_EPHEMERIS(HyperDual)
#undef SAILTRAJ_INSTANTIATE_SYNODIC_EPHEMERIS

}  // namespace sailtraj
