// Tests of lib/ephemeris_dynamics.h: with the sail off and the third bodies removed the model is
// the two-body problem (energy and angular momentum conserved along a DOP853 propagation); the
// third-body terms against their defining difference; the sail's acceleration (1/r^2 scaling,
// the Sun-sail frame, the optics and the shadow); derivatives of the templated right-hand side
// by complex step, hyper-dual numbers and central differences.
#include "sailtraj/lib/ephemeris_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/eclipse.h"
#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

ThirdBodies BodiesAt(const char* utc) {
  const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch(utc));
  return {s.sun_r_km, s.moon_r_km, s.moon_v_kms};
}

EphemerisModel FullModel() {
  EphemerisModel m;
  m.a0_kms2 = kDefaultA0 * kAccelerationUnitKmS2;
  m.optics.model = SailOpticsModel::kParametric;
  m.eclipses = true;
  m.shadow_width = kDefaultShadowWidth;
  return m;
}

TEST(EphemerisDynamics, TwoBodyWhenTheSailAndTheThirdBodiesAreOff) {
  EphemerisModel m;
  m.moon_gravity = m.sun_gravity = false;
  const ThirdBodies bodies = BodiesAt("2027-03-15T00:00:00");
  State6d x0;  // an eccentric, inclined HEO: perigee 6628 km, e ~ 0.9
  x0 << 6628.137, 0, 0, 0, 10.5, 2.0;
  auto energy = [&](const State6d& x) {
    return 0.5 * x.tail<3>().squaredNorm() - m.mu_earth / x.head<3>().norm();
  };
  auto momentum = [](const State6d& x) { return x.head<3>().cross(x.tail<3>()); };
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  opt.record_steps = false;
  const double e0 = energy(x0);
  const Vec3d h0 = momentum(x0);
  ASSERT_LT(e0, 0.0);
  const double a = -m.mu_earth / (2 * e0);
  const double period = 2 * std::acos(-1.0) * std::sqrt(a * a * a / m.mu_earth);
  const GenericResult res = IntegrateDop853(
      [&](double, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
        *dx = EphemerisDynamics<double>(m, bodies, State6d(x), Vec3d(1, 0, 0), false);
      },
      0.0, x0, 3 * period, {}, opt);
  ASSERT_EQ(res.status, PropagationStatus::kReachedFinalTime);
  const State6d xf = res.x_final;
  // Three revolutions through perigee at rtol 1e-13: drift ~ 1e-11 relative.
  EXPECT_NEAR(energy(xf), e0, 1e-10 * std::abs(e0));
  EXPECT_LT((momentum(xf) - h0).norm(), 1e-10 * h0.norm());
  // And back at the start after whole revolutions.
  EXPECT_LT((xf.head<3>() - x0.head<3>()).norm(), 1e-4 * x0.head<3>().norm());
}

TEST(EphemerisDynamics, ThirdBodyTermsAreTheDifferenceOfTwoPulls) {
  EphemerisModel m;
  const ThirdBodies b = BodiesAt("2027-03-15T00:00:00");
  const Vec3d r(3e5, 1e5, -2e4);
  auto pull = [](double mu, const Vec3d& d) { return mu * d / std::pow(d.squaredNorm(), 1.5); };
  const Vec3d expected = -pull(m.mu_earth, r) + pull(m.mu_moon, b.moon_km - r) -
                         pull(m.mu_moon, b.moon_km) + pull(m.mu_sun, b.sun_km - r) -
                         pull(m.mu_sun, b.sun_km);
  const Vec3d got = EphemerisGravity<double>(m, b, r);
  // The Sun's term is a difference of two 5.9e-6 km/s^2 pulls of size ~1e-11: rounding
  // leaves ~1e-16 x 5.9e-6 absolute.
  EXPECT_LT((got - expected).norm(), 1e-18 + 1e-14 * expected.norm());
  // The tidal (indirect) form: the Sun's term is ~ mu_S |r| / d^3 ~ 1e-11 km/s^2 here, not the
  // 5.9e-6 of its direct pull.
  EphemerisModel only_sun = m;
  only_sun.moon_gravity = false;
  EphemerisModel none = only_sun;
  none.sun_gravity = false;
  const double sun_term =
      (EphemerisGravity<double>(only_sun, b, r) - EphemerisGravity<double>(none, b, r)).norm();
  const double tidal = m.mu_sun * r.norm() / std::pow(b.sun_km.norm(), 3);
  EXPECT_GT(sun_term, tidal);
  EXPECT_LT(sun_term, 3 * tidal);
}

TEST(EphemerisDynamics, SailAccelerationScalesWithTheSunDistanceAndPointsAlongTheNormal) {
  EphemerisModel m;
  m.a0_kms2 = 1e-6;
  ThirdBodies b = BodiesAt("2027-03-15T00:00:00");
  const Vec3d r(1e5, 0, 0);
  // n = [1, 0, 0] in the Sun-sail frame: the ideal sail faces the Sun, the force is a0 (AU/d)^2
  // away from the Sun.
  const Vec3d a = EphemerisSailAcceleration<double>(m, b, r, Vec3d(1, 0, 0));
  const Vec3d d = r - b.sun_km;
  EXPECT_NEAR(a.norm(), 1e-6 * std::pow(kAuKm / d.norm(), 2), 1e-20);
  EXPECT_LT((a.normalized() - d.normalized()).norm(), 1e-14);
  // The Sun-sail frame: orthonormal, right-handed, phi_hat within 5.3 deg of the Moon's pole.
  const Mat3d R = EphemerisSunSailFrame<double>(b, r);
  EXPECT_LT((R.transpose() * R - Mat3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  const Vec3d z = b.moon_km.cross(b.moon_v_kms).normalized();
  EXPECT_GT(R.col(2).dot(z), std::cos(5.3 * kDegToRad));
  // A cone of 35.26 deg, clock 90 deg (the SSO's pitch, n = [cos a, 0, sin a] in the CR3BP's
  // components): |a| = a0' cos^2(alpha) along n.
  const double al = 35.26 * kDegToRad;
  const Vec3d n(std::cos(al), 0, std::sin(al));
  const Vec3d an = EphemerisSailAcceleration<double>(m, b, r, n);
  EXPECT_NEAR(an.norm(), 1e-6 * std::pow(kAuKm / d.norm(), 2) * std::pow(std::cos(al), 2), 1e-20);
  EXPECT_LT((an.normalized() - R * n).norm(), 1e-14);
  // Twice as far from the Sun: a quarter of the acceleration.
  b.sun_km *= 2.0;
  const Vec3d a2 = EphemerisSailAcceleration<double>(m, b, r, Vec3d(1, 0, 0));
  EXPECT_NEAR(a2.norm() / a.norm(), std::pow(d.norm() / (r - b.sun_km).norm(), 2), 1e-14);
}

TEST(EphemerisDynamics, NoSailForceInTheEarthsUmbra) {
  EphemerisModel m = FullModel();
  const ThirdBodies b = BodiesAt("2027-03-15T00:00:00");
  const Vec3d behind = -b.sun_km.normalized() * 2e4;  // 20,000 km behind the Earth
  EXPECT_LT(EphemerisSailAcceleration<double>(m, b, behind, Vec3d(1, 0, 0)).norm(), 1e-40);
  m.shadow_width = 0.0;  // exact shadow
  EXPECT_EQ(EphemerisSailAcceleration<double>(m, b, behind, Vec3d(1, 0, 0)).norm(), 0.0);
  m.eclipses = false;
  EXPECT_GT(EphemerisSailAcceleration<double>(m, b, behind, Vec3d(1, 0, 0)).norm(), 0.0);
}

TEST(EphemerisDynamics, DerivativesComplexStepHyperDualAndCentralDifferences) {
  // d f / d (x, n) of the full model (third bodies, parametric sail, smoothed shadow) at a
  // point in the Earth's penumbra, where every term contributes.
  const EphemerisModel m = FullModel();
  const ThirdBodies b = BodiesAt("2027-03-15T00:00:00");
  const Vec3d ax = -b.sun_km.normalized();
  Vec3d side = ax.cross(Vec3d::UnitZ()).normalized();
  // At 42164 km the umbra radius is ~6180 km and the penumbra's ~6580 km.
  const Vec3d r = ax * 42164.0 + side * 6380.0;
  State6d x;
  x << r, Vec3d(0.3, -2.9, 0.4);
  const Vec3d n = Vec3d(0.8, 0.3, 0.52).normalized();
  Eigen::Matrix<double, 9, 1> z;
  z << x, n;
  auto f_of = [&](const auto& zz) {
    using T = typename std::decay_t<decltype(zz)>::Scalar;
    const State<T> xs = zz.template head<6>();
    const Vec3<T> ns = zz.template tail<3>();
    return EphemerisDynamics<T>(m, b, xs, ns);
  };
  const double lit = LitFraction<double>(r, b.sun_km, b.moon_km, m.shadow_width);
  ASSERT_GT(lit, 0.05);
  ASSERT_LT(lit, 0.95);
  const State6d f0 = f_of(z);
  for (int j = 0; j < 9; ++j) {
    using C = std::complex<double>;
    Eigen::Matrix<C, 9, 1> zc = z.cast<C>();
    zc(j) += C(0, 1e-30);
    const State6d d_cs = f_of(zc).imag() / 1e-30;
    Eigen::Matrix<HyperDual, 9, 1> zh = z.cast<HyperDual>();
    zh(j) = HyperDual(z(j), 1, 1, 0);
    const State<HyperDual> fh = f_of(zh);
    const double h = j < 3 ? 1e-1 : 1e-5;  // km for positions; km/s and the unit normal
    Eigen::Matrix<double, 9, 1> zp = z, zm = z;
    zp(j) += h;
    zm(j) -= h;
    const State6d d_fd = (f_of(zp) - f_of(zm)) / (2 * h);
    const double scale = d_cs.cwiseAbs().maxCoeff();
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(fh(i).a, f0(i), 1e-15 * std::abs(f0(i)) + 1e-30);
      EXPECT_NEAR(fh(i).b, d_cs(i), 1e-12 * scale + 1e-30) << i << " " << j;
      EXPECT_NEAR(d_fd(i), d_cs(i), 1e-6 * scale + 1e-20) << i << " " << j;
    }
  }
  // Second derivatives: hyper-dual d^2 f / dz_j^2 against central differences of the complex-
  // step first derivative.
  for (int j : {0, 1, 6}) {
    Eigen::Matrix<HyperDual, 9, 1> zh = z.cast<HyperDual>();
    zh(j) = HyperDual(z(j), 1, 1, 0);
    const State<HyperDual> fh = f_of(zh);
    const double h = j < 3 ? 1e-1 : 1e-5;
    auto d_cs_at = [&](double dz) {
      using C = std::complex<double>;
      Eigen::Matrix<C, 9, 1> zc = z.cast<C>();
      zc(j) += C(dz, 1e-30);
      return State6d(f_of(zc).imag() / 1e-30);
    };
    const State6d d2 = (d_cs_at(h) - d_cs_at(-h)) / (2 * h);
    const double scale = d2.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(fh(i).d, d2(i), 1e-5 * scale) << i << " " << j;
  }
}

TEST(EphemerisDynamics, ValidateNamesTheField) {
  EphemerisModel m;
  std::string why;
  EXPECT_TRUE(m.Validate(&why));
  m.a0_kms2 = -1;
  EXPECT_FALSE(m.Validate(&why));
  EXPECT_EQ(why, "EphemerisModel.a0_kms2 = -1 must be non-negative and finite");
  m.a0_kms2 = 0;
  m.optics.model = SailOpticsModel::kParametric;
  m.optics.parametric.reflectivity = 1.5;
  EXPECT_FALSE(m.Validate(&why));
  EXPECT_EQ(why, "ParametricSailOptics.reflectivity = 1.5 must be in [0, 1]");
}

}  // namespace
}  // namespace sailtraj
