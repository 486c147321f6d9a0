// Tests of lib/ephemeris_frames.h: the Earth-Moon rotating-pulsating frame of a date puts the
// Earth and the Moon at the CR3BP's places, round-trips to 1e-12, and its velocity is the time
// derivative of the synodic position of a point moving in inertial space.
#include "sailtraj/lib/ephemeris_frames.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <complex>
#include <random>

#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

TEST(EphemerisFrames, EarthAndMoonSitWhereTheCr3bpPutsThem) {
  const EarthMoonFrame f = EarthMoonFrameAt(ParseIsoEpoch("2027-03-15T00:00:00"));
  State6d moon, earth = State6d::Zero();
  moon << f.moon_r_km, f.moon_v_kms;
  const State6d m = InertialToSynodic<double>(f, moon), e = InertialToSynodic<double>(f, earth);
  State6d m_expected = State6d::Zero(), e_expected = State6d::Zero();
  m_expected(0) = 1 - f.mu;
  e_expected(0) = -f.mu;
  // The Moon rests at [1 - mu, 0, 0]; the Earth (fixed in the inertial frame, which moves) at
  // [-mu, 0, 0] moving as the barycentre's reflection.
  EXPECT_LT((m - m_expected).norm(), 1e-14);
  EXPECT_LT((e.head<3>() - e_expected.head<3>()).norm(), 1e-15);
}

TEST(EphemerisFrames, RoundTripsTo1e12) {
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> pos(-5e5, 5e5), vel(-3, 3), days(0, 3650);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const EarthMoonFrame f =
        EarthMoonFrameAt(AddDays(ParseIsoEpoch("2025-01-01T00:00:00"), days(rng)));
    State6d x;
    x << pos(rng), pos(rng), pos(rng), vel(rng), vel(rng), vel(rng);
    const State6d back = SynodicToInertial<double>(f, InertialToSynodic<double>(f, x));
    worst = std::max({worst, (back.head<3>() - x.head<3>()).norm() / x.head<3>().norm(),
                      (back.tail<3>() - x.tail<3>()).norm() / x.tail<3>().norm()});
    State6d s;
    s << pos(rng) / 4e5, pos(rng) / 4e5, pos(rng) / 4e5, vel(rng), vel(rng), vel(rng);
    const State6d s_back = InertialToSynodic<double>(f, SynodicToInertial<double>(f, s));
    worst = std::max({worst, (s_back.head<3>() - s.head<3>()).norm() / s.head<3>().norm(),
                      (s_back.tail<3>() - s.tail<3>()).norm() / s.tail<3>().norm()});
  }
  EXPECT_LT(worst, 1e-12);
  // The other scalars give the same values.
  const EarthMoonFrame f = EarthMoonFrameAt(ParseIsoEpoch("2027-03-15T00:00:00"));
  State6d x;
  x << 1e5, -2e5, 3e4, 0.5, 0.2, -0.1;
  const State6d ref = InertialToSynodic<double>(f, x);
  const auto c = InertialToSynodic<std::complex<double>>(f, x.cast<std::complex<double>>());
  const auto h = InertialToSynodic<HyperDual>(f, x.cast<HyperDual>());
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c(i).real(), ref(i), 1e-15 * std::abs(ref(i)));
    EXPECT_NEAR(h(i).a, ref(i), 1e-15 * std::abs(ref(i)));
  }
}

// An analytic Moon whose distance pulsates and whose orbital plane turns (at 1e-7 rad/s, 30
// times the real nodal and monthly rates, so that the plane's turning shows): its position,
// velocity and acceleration exactly, by hyper-dual numbers in t.
template <typename T>
Vec3<T> AnalyticMoon(const T& t) {
  using std::cos;
  using std::sin;
  const T n = T(2.66e-6), l = T(384400.0) * (T(1) + T(0.055) * sin(T(2.28e-6) * t));
  const T inc = T(0.09) + T(1e-7) * t;
  const Vec3<T> p(l * cos(n * t), l * sin(n * t), T(0));
  return Vec3<T>(p(0), cos(inc) * p(1) - sin(inc) * p(2), sin(inc) * p(1) + cos(inc) * p(2));
}
EarthMoonFrame AnalyticFrame(double t) {
  const Vec3<HyperDual> m = AnalyticMoon(HyperDual(t, 1, 1, 0));
  EarthMoonFrame f;
  for (int i = 0; i < 3; ++i) {
    f.moon_r_km(i) = m(i).a;
    f.moon_v_kms(i) = m(i).b;
    f.moon_a_kms2(i) = m(i).d;
  }
  return f;
}

TEST(EphemerisFrames, SynodicVelocityIsTheTimeDerivativeOfTheSynodicPosition) {
  // A point moving uniformly in the inertial frame, r(t) = r0 + v0 t: its synodic position at
  // t +- h (each in that time's frame), differenced, against the synodic velocity at t. Both the
  // frame's turning in its plane (w_z) and the plane's (w_x, from the Moon's acceleration) enter.
  // h = 10 s: truncation (w h)^2 / 6 ~ 1e-10 relative, rounding 1e-16 / 2h x TU ~ 2e-12.
  const Vec3d r0(2e5, 1.5e5, 4e4), v0(0.4, -0.3, 0.2);
  const double t = 1e5, h = 10.0;
  auto rho_at = [&](double tt) {
    State6d x;
    x << r0 + v0 * tt, v0;
    return InertialToSynodic<double>(AnalyticFrame(tt), x);
  };
  const State6d now = rho_at(t);
  const Vec3d fd = (rho_at(t + h).head<3>() - rho_at(t - h).head<3>()) / (2 * h) * kTimeUnitS;
  EXPECT_LT((fd - now.tail<3>()).norm(), 1e-8 * now.tail<3>().norm());
  // Without the plane's turning the velocity is off by far more: the test can fail.
  EarthMoonFrame flat = AnalyticFrame(t);
  const Vec3d z = flat.moon_r_km.cross(flat.moon_v_kms).normalized();
  flat.moon_a_kms2 -= z * flat.moon_a_kms2.dot(z);
  State6d x;
  x << r0 + v0 * t, v0;
  EXPECT_GT((InertialToSynodic<double>(flat, x).tail<3>() - now.tail<3>()).norm(),
            1e-3 * now.tail<3>().norm());
}

TEST(EphemerisFrames, WithErfasMoonTheDerivativeHoldsToItsVelocitysAccuracy) {
  // eraMoon98's velocity neglects the precessing ecliptic's spin (< 3 mm/s of ~1 km/s, its
  // note 7), so the frame's rates from it match the differenced positions to ~3e-6 only.
  const TtJulianDate t0 = ParseIsoEpoch("2027-03-15T00:00:00");
  const Vec3d r0(2e5, 1.5e5, 4e4), v0(0.4, -0.3, 0.2);
  const double h = 300.0;
  auto rho_at = [&](double dt) {
    State6d x;
    x << r0 + v0 * dt, v0;
    return InertialToSynodic<double>(EarthMoonFrameAt(AddDays(t0, dt / kSecondsPerDay)), x);
  };
  const State6d now = rho_at(0.0);
  const Vec3d fd = (rho_at(h).head<3>() - rho_at(-h).head<3>()) / (2 * h) * kTimeUnitS;
  EXPECT_LT((fd - now.tail<3>()).norm(), 1e-5 * now.tail<3>().norm());
}

TEST(EphemerisFrames, JacobiansOfBothDirectionsAreInverses) {
  // The maps are affine in the state: their complex-step Jacobians (h = 1e-30, exact) must be
  // inverse matrices, and HyperDual's first derivatives the same numbers.
  using C = std::complex<double>;
  const EarthMoonFrame f = EarthMoonFrameAt(ParseIsoEpoch("2027-03-15T00:00:00"));
  State6d x;
  x << 1e5, -2e5, 3e4, 0.5, 0.2, -0.1;
  const State6d rho = InertialToSynodic<double>(f, x);
  Eigen::Matrix<double, 6, 6> J, K;
  for (int j = 0; j < 6; ++j) {
    State<C> xc = x.cast<C>(), rc = rho.cast<C>();
    xc(j) += C(0, 1e-30);
    rc(j) += C(0, 1e-30);
    J.col(j) = InertialToSynodic<C>(f, xc).imag() / 1e-30;
    K.col(j) = SynodicToInertial<C>(f, rc).imag() / 1e-30;
    State<HyperDual> xh = x.cast<HyperDual>();
    xh(j) = HyperDual(x(j), 1, 1, 0);
    const State<HyperDual> rh = InertialToSynodic<HyperDual>(f, xh);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(rh(i).b, J(i, j), 1e-15 * J.col(j).cwiseAbs().maxCoeff()) << i << " " << j;
      EXPECT_EQ(rh(i).d, 0.0);  // affine: no second derivative
    }
  }
  EXPECT_LT((J * K - Eigen::Matrix<double, 6, 6>::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace sailtraj
