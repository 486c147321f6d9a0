#include "sailtraj/lib/ephemeris_frames.h"

#include <Eigen/Geometry>
#include <complex>

#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

// The frame's derived quantities, all double.
struct Derived {
  Mat3d C;           // columns x, y, z
  double l = 0;      // [km]
  double l_dot = 0;  // [km/s]
  Vec3d w;           // angular velocity in the frame's axes [rad/s]
  Vec3d b, b_dot;    // barycentre [km, km/s]
};

Derived Derive(const EarthMoonFrame& f) {
  Derived d;
  const Vec3d h = f.moon_r_km.cross(f.moon_v_kms);
  const Vec3d ex = f.moon_r_km.normalized(), ez = h.normalized(), ey = ez.cross(ex);
  d.C.col(0) = ex;
  d.C.col(1) = ey;
  d.C.col(2) = ez;
  d.l = f.moon_r_km.norm();
  d.l_dot = f.moon_v_kms.dot(ex);
  d.w = Vec3d(d.l * f.moon_a_kms2.dot(ez) / h.norm(), 0.0, f.moon_v_kms.dot(ey) / d.l);
  d.b = f.mu * f.moon_r_km;
  d.b_dot = f.mu * f.moon_v_kms;
  return d;
}

template <typename T>
Vec3<T> Cross(const Vec3d& a, const Vec3<T>& b) {  // a (double) x b, no conjugation
  return Vec3<T>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}

}  // namespace

EarthMoonFrame EarthMoonFrameAt(const TtJulianDate& epoch, const std::string& field) {
  constexpr double kH = 600.0;  // [s]
  const SunMoonState s = SunMoonEphemeris(epoch, field);
  const SunMoonState lo = SunMoonEphemeris(AddDays(epoch, -kH / kSecondsPerDay), field);
  const SunMoonState hi = SunMoonEphemeris(AddDays(epoch, kH / kSecondsPerDay), field);
  EarthMoonFrame f;
  f.moon_r_km = s.moon_r_km;
  f.moon_v_kms = s.moon_v_kms;
  f.moon_a_kms2 = (hi.moon_v_kms - lo.moon_v_kms) / (2.0 * kH);
  return f;
}

template <typename T>
State<T> InertialToSynodic(const EarthMoonFrame& f, const State<T>& x) {
  const Derived d = Derive(f);
  const Mat3<T> Ct = d.C.transpose().cast<T>();
  const Vec3<T> rho = Ct * (x.template head<3>() - d.b.cast<T>()) / T(d.l);
  const Vec3<T> rel_v = x.template tail<3>() - d.b_dot.cast<T>();
  const Vec3<T> rho_dot = (Ct * rel_v - rho * T(d.l_dot)) / T(d.l) - Cross<T>(d.w, rho);
  State<T> out;
  out.template head<3>() = rho;
  out.template tail<3>() = rho_dot * T(f.time_unit_s);
  return out;
}

template <typename T>
State<T> SynodicToInertial(const EarthMoonFrame& f, const State<T>& s) {
  const Derived d = Derive(f);
  const Mat3<T> C = d.C.cast<T>();
  const Vec3<T> rho = s.template head<3>();
  const Vec3<T> rho_dot = s.template tail<3>() / T(f.time_unit_s);
  State<T> out;
  out.template head<3>() = d.b.cast<T>() + C * rho * T(d.l);
  out.template tail<3>() =
      d.b_dot.cast<T>() + C * (rho * T(d.l_dot) + (Cross<T>(d.w, rho) + rho_dot) * T(d.l));
  return out;
}

#define SAILTRAJ_INSTANTIATE_EPHEMERIS_FRAMES(T)                                  \
  template State<T> InertialToSynodic<T>(const EarthMoonFrame&, const State<T>&); \
  template State<T> SynodicToInertial<T>(const EarthMoonFrame&, const State<T>&);
SAILTRAJ_INSTANTIATE_EPHEMERIS_FRAMES(double)
SAILTRAJ_INSTANTIATE_EPHEMERIS_FRAMES(std::complex<double>)
SAILTRAJ_INSTANTIATE_EPHEMERIS_FRAMES(HyperDual)
#undef SAILTRAJ_INSTANTIATE_EPHEMERIS_FRAMES

}  // namespace sailtraj
