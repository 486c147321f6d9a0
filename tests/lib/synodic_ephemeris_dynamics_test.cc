// Tests of lib/synodic_ephemeris_dynamics.h: with every homotopy parameter 0 the equations are
// the sail CR3BP's; with every parameter 1 a propagation in the synodic frame of the date agrees
// with a propagation of the GCRS equations of lib/ephemeris_dynamics.h converted by
// lib/ephemeris_frames.h; the complex-step and hyper-dual derivatives (time included) match
// central differences.
#include "sailtraj/lib/synodic_ephemeris_dynamics.h"

#include <gtest/gtest.h>

#include <complex>
#include <random>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/ephemeris_dynamics.h"
#include "sailtraj/lib/ephemeris_frames.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

using C = std::complex<double>;

SailModel Cr3bp() {
  SailModel m;
  m.a0 = 0.1;
  m.theta_s0 = 0.7;
  return m;
}

// A model over the CR3BP times [-12, 4] TU with t = 3 TU on 2027-03-18.
SynodicEphemerisModel Model() {
  return MakeSynodicEphemerisModel(Cr3bp(), ParseIsoEpoch("2027-03-18T00:00:00"), 3.0, -12.0, 4.0);
}

TEST(SynodicEphemerisDynamics, AtLambdaZeroTheEquationsAreTheCr3bps) {
  SynodicEphemerisModel m = Model();
  m.homotopy = EphemerisHomotopy::Uniform(0.0);
  m.optics.model = SailOpticsModel::kParametric;  // switched off by the homotopy
  const SailModel cr = Cr3bp();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), vel(-1, 1), when(-12, 4), ang(-1, 1);
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    State6d x;
    x << pos(rng), pos(rng), pos(rng) / 4, vel(rng), vel(rng), vel(rng);
    if (EarthDistance(cr.mu, Vec3d(x.head<3>())) < 0.02 ||
        MoonDistance(cr.mu, Vec3d(x.head<3>())) < 0.01)
      continue;
    const Vec3d n = ConeClockToSsf(0.6 * (ang(rng) + 1), 3.0 * ang(rng));
    const double t = when(rng);
    const State6d f0 = SailDynamics<double>(cr, t, x, n, true);
    const State6d f1 = SynodicEphemerisDynamics<double>(m, t, x, n, true);
    worst = std::max(worst, (f1 - f0).norm() / f0.norm());
  }
  std::printf("lambda = 0: max |f - f_CR3BP| / |f| = %.3g\n", worst);
  // Rounding: the circular Moon's l, w and l'' = 0 are computed from km-sized vectors.
  EXPECT_LT(worst, 1e-12);
}

// Propagates the GCRS equations from the synodic state rho0 at t0 to t1 [TU] and returns the
// synodic state at t1; the frame conversions are lib/ephemeris_frames.h's, given the table's Moon.
State6d ThroughGcrs(const SynodicEphemerisModel& m, const EphemerisModel& gm, double t0, double t1,
                    const State6d& rho0, const Vec3d& n, bool sail) {
  auto frame = [&](double t) {
    const double ts = m.t_ref_s + (t - m.t_ref_tu) * kTimeUnitS;
    const BodyKinematics<double> k = m.bodies->Moon(ts);
    EarthMoonFrame f;
    f.moon_r_km = k.r;
    f.moon_v_kms = k.v;
    f.moon_a_kms2 = k.a;
    return f;
  };
  const State6d x0 = SynodicToInertial<double>(frame(t0), rho0);
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  opt.record_steps = false;
  const double s0 = m.t_ref_s + (t0 - m.t_ref_tu) * kTimeUnitS;
  const double s1 = m.t_ref_s + (t1 - m.t_ref_tu) * kTimeUnitS;
  Eigen::VectorXd y0(6);
  y0 = x0;
  // Scale to km / 1e5 and s / 1e5 would not change the result; the tolerances are relative.
  const GenericResult res = IntegrateDop853(
      [&](double s, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
        const BodyKinematics<double> moon = m.bodies->Moon(s);
        ThirdBodies b;
        b.moon_km = moon.r;
        b.moon_v_kms = moon.v;
        b.sun_km = m.bodies->Sun(s).r;
        *dy = EphemerisDynamics<double>(gm, b, State6d(y), n, sail);
      },
      s0, y0, s1, {}, opt);
  EXPECT_EQ(res.status, PropagationStatus::kReachedFinalTime);
  return InertialToSynodic<double>(frame(t1), State6d(res.x_final));
}

State6d InSynodic(const SynodicEphemerisModel& m, double t0, double t1, const State6d& rho0,
                  const Vec3d& n, bool sail) {
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  opt.record_steps = false;
  Eigen::VectorXd y0(6);
  y0 = rho0;
  const GenericResult res = IntegrateDop853(
      [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
        *dy = SynodicEphemerisDynamics<double>(m, t, State6d(y), n, sail);
      },
      t0, y0, t1, {}, opt);
  EXPECT_EQ(res.status, PropagationStatus::kReachedFinalTime);
  return State6d(res.x_final);
}

TEST(SynodicEphemerisDynamics, AgreesWithTheGcrsPropagationAtLambdaOne) {
  SynodicEphemerisModel m = Model();
  m.optics.model = SailOpticsModel::kOptical;
  EphemerisModel gm;
  gm.a0_kms2 = m.a0 * kAccelerationUnitKmS2;
  gm.optics = m.optics;
  gm.eclipses = true;
  gm.shadow_width = m.shadow_width;
  const Vec3d n = ConeClockToSsf(0.5, 1.2);
  struct Case {
    const char* name;
    State6d rho0;
    double t0, t1;
    bool sail;
    double tolerance;  // measured 9.7e-14 / 2.7e-11 / 4.8e-13, ten times that
  };
  // Near L2 for 5 days with the sail (the SSO's region), a GEO-radius orbit with the sail for
  // 2 days (it crosses the Earth's shadow twice a day), and a ballistic lunar-distance arc.
  State6d l2, geo, bal;
  l2 << 1.12, 0.01, 0.08, 0.0, 0.15, 0.0;
  const double rg = 42164.0 / kLengthUnitKm,
               vg = std::sqrt(kMuEarthStandardKm3S2 / 42164.0) / kVelocityUnitKmS;
  geo << -kMuEarthMoon + rg, 0.0, 0.0, 0.0, vg - rg, 0.0;  // inertial speed minus the frame's
  bal << 0.5, 0.4, 0.1, 0.2, -0.3, 0.05;
  const Case cases[] = {
      {"L2, sail", l2, 0.0, 5.0 / kTimeUnitDays, true, 1e-12},
      {"GEO radius, sail, eclipses", geo, -10.0, -10.0 + 2.0 / kTimeUnitDays, true, 3e-10},
      {"ballistic", bal, -5.0, -5.0 + 4.0 / kTimeUnitDays, false, 5e-12}};
  for (const Case& c : cases) {
    const State6d a = InSynodic(m, c.t0, c.t1, c.rho0, n, c.sail);
    const State6d b = ThroughGcrs(m, gm, c.t0, c.t1, c.rho0, n, c.sail);
    const double err = (a - b).norm() / a.norm();
    std::printf("%s: |synodic - GCRS| / |x| = %.3g\n", c.name, err);
    // DOP853 at 1e-13 in two sets of coordinates: 1e-13 near L2 and on the ballistic arc; the
    // GEO orbit's 2.4 revolutions and five shadow passages (the smoothed lit fraction changes
    // in ~70 s) give ~1e-11.
    EXPECT_LT(err, c.tolerance) << c.name;
  }
}

TEST(SynodicEphemerisDynamics, FrameMatchesTheEphemerisFramesConversion) {
  const SynodicEphemerisModel m = Model();
  State6d rho;
  rho << 1.1, -0.2, 0.05, 0.01, 0.3, -0.02;
  for (double t : {-11.0, -3.3, 0.0, 3.9}) {
    const double ts = m.t_ref_s + (t - m.t_ref_tu) * kTimeUnitS;
    const BodyKinematics<double> k = m.bodies->Moon(ts);
    EarthMoonFrame f;
    f.moon_r_km = k.r;
    f.moon_v_kms = k.v;
    f.moon_a_kms2 = k.a;
    const State6d a = SynodicToGcrs<double>(m, t, rho), b = SynodicToInertial<double>(f, rho);
    EXPECT_LT((a - b).norm() / b.norm(), 1e-14);
    EXPECT_LT((GcrsToSynodic<double>(m, t, a) - rho).norm(), 1e-13);
  }
}

// f at (t, x, n) as a function of the 10 variables [t, x, n].
template <typename T>
State<T> F(const SynodicEphemerisModel& m, const Eigen::Matrix<T, 10, 1>& v) {
  const State<T> x = v.template segment<6>(1);
  const Vec3<T> n = v.template tail<3>();
  return SynodicEphemerisDynamics<T>(m, v(0), x, n, true);
}

TEST(SynodicEphemerisDynamics, DerivativesIncludingTimeMatchDifferences) {
  SynodicEphemerisModel m = Model();
  m.homotopy = {0.5, 0.7, 0.4, 0.6, 0.3};
  m.optics.model = SailOpticsModel::kParametric;
  Eigen::Matrix<double, 10, 1> v;
  const Vec3d n = ConeClockToSsf(0.4, -0.8);
  v << 1.3, 1.11, 0.02, 0.07, 0.01, 0.14, -0.02, n;
  double worst_cs = 0, worst_hd = 0, worst_2 = 0;
  const double h = 1e-6;
  for (int j = 0; j < 10; ++j) {
    Eigen::Matrix<C, 10, 1> vc = v.cast<C>();
    vc(j) += C(0, 1e-20);
    const State<C> fc = F<C>(m, vc);
    Eigen::Matrix<double, 10, 1> vp = v, vm = v;
    vp(j) += h;
    vm(j) -= h;
    const State6d fd = (F<double>(m, vp) - F<double>(m, vm)) / (2 * h);
    Eigen::Matrix<HyperDual, 10, 1> vh = v.cast<HyperDual>();
    vh(j).b = 1;
    vh(0).c += 1;  // second seed: time
    const State<HyperDual> fh = F<HyperDual>(m, vh);
    // d/dt of the complex-step derivative, by a central difference in t.
    Eigen::Matrix<C, 10, 1> vcp = vc, vcm = vc;
    vcp(0) += h;
    vcm(0) -= h;
    const State<C> fcp = F<C>(m, vcp), fcm = F<C>(m, vcm);
    for (int i = 0; i < 6; ++i) {
      const double cs = fc(i).imag() / 1e-20;
      const double scale = std::max(1.0, std::abs(cs));
      worst_cs = std::max(worst_cs, std::abs(cs - fd(i)) / scale);
      worst_hd = std::max(worst_hd, std::abs(fh(i).b - cs) / scale);
      const double d2 = (fcp(i).imag() - fcm(i).imag()) / 1e-20 / (2 * h);
      worst_2 = std::max(worst_2, std::abs(fh(i).d - d2) / std::max(1.0, std::abs(d2)));
    }
  }
  std::printf("derivatives: |cs - fd| %.3g, |hd - cs| %.3g, |hd2 - d(cs)/dt| %.3g\n", worst_cs,
              worst_hd, worst_2);
  EXPECT_LT(worst_cs, 1e-7);  // central difference, h = 1e-6: h^2 f''' ~ 1e-12, rounding 1e-10
  EXPECT_LT(worst_hd, 1e-12);
  EXPECT_LT(worst_2, 1e-6);
  // Every second derivative d^2 f / dv_j dv_k (the collocation's exact Hessians take them from
  // HyperDual) against a central difference in v_k of the complex-step derivative in v_j.
  double worst_all = 0;
  for (int j = 0; j < 10; ++j) {
    for (int k = j; k < 10; ++k) {
      Eigen::Matrix<HyperDual, 10, 1> vh = v.cast<HyperDual>();
      vh(j).b = 1;
      vh(k).c = 1;
      const State<HyperDual> fh = F<HyperDual>(m, vh);
      Eigen::Matrix<C, 10, 1> vp = v.cast<C>(), vm = v.cast<C>();
      vp(j) += C(0, 1e-20);
      vm(j) += C(0, 1e-20);
      vp(k) += h;
      vm(k) -= h;
      const State<C> fp = F<C>(m, vp), fm = F<C>(m, vm);
      for (int i = 0; i < 6; ++i) {
        const double d2 = (fp(i).imag() - fm(i).imag()) / 1e-20 / (2 * h);
        worst_all = std::max(worst_all, std::abs(fh(i).d - d2) / std::max(1.0, std::abs(d2)));
      }
    }
  }
  std::printf("all second derivatives: |hd2 - d(cs)| %.3g\n", worst_all);
  EXPECT_LT(worst_all, 1e-6);
}

TEST(SynodicEphemerisDynamics, EachFeatureMovesTheRightHandSide) {
  // Every feature switched on alone changes f from the CR3BP's, by an amount of its own order.
  SynodicEphemerisModel m = Model();
  m.optics.model = SailOpticsModel::kOptical;
  State6d x;
  x << 1.12, 0.01, 0.08, 0.0, 0.15, 0.0;
  const Vec3d n = ConeClockToSsf(0.5, 1.2);
  m.homotopy = EphemerisHomotopy::Uniform(0.0);
  const State6d f0 = SynodicEphemerisDynamics<double>(m, 1.0, x, n);
  for (int k = 0; k < 5; ++k) {
    EphemerisHomotopy h = EphemerisHomotopy::Uniform(0.0);
    (k == 0 ? h.moon : k == 1 ? h.gravity : k == 2 ? h.sun : k == 3 ? h.eclipses : h.optics) = 1.0;
    m.homotopy = h;
    const double d = (SynodicEphemerisDynamics<double>(m, 1.0, x, n) - f0).norm();
    std::printf("feature %d alone: |f - f_CR3BP| = %.3g DU/TU^2\n", k, d);
    if (k == 3) {
      EXPECT_EQ(d, 0.0);  // the point is lit: no change
    } else {
      EXPECT_GT(d, 1e-4);
    }
  }
}

TEST(SynodicEphemerisDynamics, TheShadowFollowsTheHomotopysSun) {
  // Eclipses on with the CR3BP's Sun: 20,000 km downstream of the Earth along Eq. 13's light is
  // the umbra (1.38e6 km long), upstream is lit; with the true Sun the same holds along the
  // true light direction.
  SynodicEphemerisModel m = Model();
  m.shadow_width = 0.0;
  const double t = 0.3, ang = m.omega_s * t + m.theta_s0;
  const Vec3d earth(-m.mu, 0, 0), u0(-std::cos(ang), std::sin(ang), 0);
  const double d = 2e4 / kLengthUnitKm;
  auto lit = [&](const Vec3d& r) {
    State6d x = State6d::Zero();
    x.head<3>() = r;
    return SynodicEphemerisLitFraction<double>(m, t, x);
  };
  m.homotopy = EphemerisHomotopy::Uniform(0.0);
  EXPECT_EQ(lit(earth + d * u0), 1.0);  // eclipses off
  m.homotopy.eclipses = 1.0;
  EXPECT_EQ(lit(earth + d * u0), 0.0);
  EXPECT_EQ(lit(earth - d * u0), 1.0);
  m.homotopy = EphemerisHomotopy::Uniform(1.0);
  const double ts = m.t_ref_s + (t - m.t_ref_tu) * kTimeUnitS;
  const State6d e = GcrsToSynodic<double>(m, t, State6d::Zero());
  const Vec3d sun_syn =
      GcrsToSynodic<double>(m, t,
                            (State6d() << m.bodies->SunPosition(ts), Vec3d::Zero()).finished())
          .head<3>();
  const Vec3d u1 = (e.head<3>() - sun_syn).normalized();
  EXPECT_EQ(lit(Vec3d(e.head<3>()) + d * u1), 0.0);
  EXPECT_EQ(lit(Vec3d(e.head<3>()) - d * u1), 1.0);
  EXPECT_GT((u1 - u0).norm(), 0.1);  // the test model's theta_s0 is not the date's
}

TEST(SynodicEphemerisDynamics, BadHomotopyNamesTheField) {
  SynodicEphemerisModel m = Model();
  m.homotopy.sun = 1.5;
  std::string msg;
  EXPECT_FALSE(m.Validate(&msg));
  EXPECT_NE(msg.find("EphemerisHomotopy.sun = 1.5"), std::string::npos) << msg;
  m.homotopy.sun = 1.0;
  EXPECT_TRUE(m.Validate(&msg)) << msg;
  EXPECT_THROW(MakeSynodicEphemerisModel(Cr3bp(), ParseIsoEpoch("2099-12-29T00:00:00"), 3.0, -12.0,
                                         4.0, "arrival_epoch"),
               std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
