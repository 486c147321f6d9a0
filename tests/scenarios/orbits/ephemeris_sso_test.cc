// Tests of the SSO's counterpart in the ephemeris model (scenarios/orbits/ephemeris_sso.h):
//  - in a model that is the CR3BP (a circular Moon, the Earth's and the Moon's masses of the
//    CR3BP, the Sun without gravity and so far away that its direction is the CR3BP's), the
//    CR3BP orbit's patch points are already continuous and the solution stays on the CR3BP orbit;
//  - in the ERFA model, the converged orbit re-propagated by the test itself, with ERFA called
//    at every step (no table) in the unscaled GCRS equations, closes its defects; the epoch's true
//    Sun angle is the orbit's theta_s0;
//  - bad options name the field and the value.
#include "sailtraj/scenarios/orbits/ephemeris_sso.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/dop853.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj {
namespace {

const OrbitTable& SsoTable() {
  static const OrbitTable table = [] {
    const SsoResult r = GenerateSso(SsoOptions());
    EXPECT_TRUE(r.ok()) << r.message;
    return r.table;
  }();
  return table;
}

const EphemerisSsoResult& ErfaOrbit() {
  static const EphemerisSsoResult r = BuildEphemerisSso(SsoTable(), EphemerisSsoOptions());
  return r;
}

// The CR3BP as an ephemeris: the Moon on a circle of 1 DU at 1 rad/TU, the Sun at 1e6 AU in the
// Moon's plane with the synodic angle omega_s t + theta, beyond t = 0 by 5 days.
constexpr double kFarSunAu = 1e6;
SunMoonSource CircularSource(double theta_at_zero) {
  SunMoonSource s;
  auto moon = [](double t_s, Vec3d* r, Vec3d* v, Vec3d* a) {
    const double w = 1.0 / kTimeUnitS, c = std::cos(w * t_s), sn = std::sin(w * t_s);
    *r = kLengthUnitKm * Vec3d(c, sn, 0.0);
    *v = kLengthUnitKm * w * Vec3d(-sn, c, 0.0);
    *a = -kLengthUnitKm * w * w * Vec3d(c, sn, 0.0);
  };
  s.state = [moon, theta_at_zero](double t_s) {
    SunMoonState b;
    Vec3d a;
    moon(t_s, &b.moon_r_km, &b.moon_v_kms, &a);
    // Synodic [cos th, -sin th] with th = omega_s t / TU + theta: inertial angle t / TU - th.
    const double psi = t_s / kTimeUnitS - (kOmegaSun * t_s / kTimeUnitS + theta_at_zero);
    b.sun_r_km = kFarSunAu * kAuKm * Vec3d(std::cos(psi), std::sin(psi), 0.0);
    b.sun_v_kms = Vec3d::Zero();
    return b;
  };
  s.frame = [moon](double t_s) {
    EarthMoonFrame f;
    moon(t_s, &f.moon_r_km, &f.moon_v_kms, &f.moon_a_kms2);
    return f;
  };
  return s;
}

EphemerisModel Cr3bpAsEphemeris(const OrbitTable& o) {
  EphemerisModel m;
  const double gm = kLengthUnitKm * kLengthUnitKm * kLengthUnitKm / (kTimeUnitS * kTimeUnitS);
  m.mu_earth = (1.0 - o.model.mu) * gm;
  m.mu_moon = o.model.mu * gm;
  m.sun_gravity = false;
  m.a0_kms2 = o.model.a0 * kAccelerationUnitKmS2 * kFarSunAu * kFarSunAu;  // (1 AU / r)^2
  return m;
}

TEST(EphemerisSso, ReducesToTheCr3bpOrbitInTheCr3bp) {
  const OrbitTable& o = SsoTable();
  // The Sun 5 days (5 x 12.2 deg) before the orbit's phase at t = 0.
  const double theta0 = o.model.theta_s0 - kOmegaSun * 5.0 / kTimeUnitDays;
  const SunMoonSource src = CircularSource(theta0);
  const EphemerisModel model = Cr3bpAsEphemeris(o);
  const EphemerisSsoResult r = BuildEphemerisSso(o, EphemerisSsoOptions(), &src, &model);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.search_days, 5.0, 1e-6);
  // The patch epochs are uniform: the CR3BP's Sun angle advances uniformly.
  for (size_t j = 0; j < r.patch_t_s.size(); ++j)
    EXPECT_NEAR(r.patch_t_s[j], j * kSynodicPeriodTu / 8.0 * kTimeUnitS, 1e-3);
  // The CR3BP orbit's patch points are continuous in this model: the CR3BP orbit's own
  // closure (its file's states and DOP853 at 1e-12) and the Sun's parallax (3e-9 rad).
  EXPECT_LT(r.initial_max_defect, 1e-8);
  EXPECT_LT(r.max_patch_correction_km, 1e-2);
  double worst = 0.0;
  for (const EphemerisSsoSample& q : r.samples) worst = std::max(worst, q.deviation_km);
  EXPECT_LT(worst, 1e-2);
  EXPECT_LT(r.max_position_defect_km, 1e-4);
  std::printf(
      "CR3BP limit: initial max defect %.3g, %d iterations, correction %.3g km, "
      "deviation %.3g km\n",
      r.initial_max_defect, r.solve.num_iterations, r.max_patch_correction_km, worst);
}

TEST(EphemerisSso, ConvergesInTheErfaModelAndClosesUnderAnIndependentPropagation) {
  const OrbitTable& o = SsoTable();
  const EphemerisSsoResult& r = ErfaOrbit();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.max_position_defect_km, 1e-3);
  EXPECT_LT(r.max_velocity_defect_kms, 1e-8);
  // The epoch: on or after 2027-03-01 by less than a synodic month, its true Sun angle theta_s0.
  const TtJulianDate start = ParseIsoEpoch("2027-03-01T00:00:00");
  EXPECT_GE(r.search_days, 0.0);
  EXPECT_LT(r.search_days, 29.9);
  EXPECT_NEAR(r.epoch.Days() - start.Days(), r.search_days, 1e-9);
  const SunMoonState b0 = SunMoonEphemeris(r.epoch);
  EXPECT_NEAR(
      std::remainder(TrueSunAngle(EarthMoonFrameAt(r.epoch), b0.sun_r_km) - o.model.theta_s0,
                     2.0 * std::numbers::pi),
      0.0, 1e-9);
  // The steering: at the same true Sun angle the in-plane Sun directions from the barycentre
  // agree, so the normal (clock 0: in the plane of u and phi) is the CR3BP's turned about theta
  // by the Sun's latitude above the Moon's plane, up to the Sun's parallax between the
  // barycentre and the sail (|r - b| / |s| with |s| > 1.47e8 km, the perihelion: < 3.2e-3 rad).
  for (const EphemerisSsoSample& q : r.samples) {
    const double parallax = (q.x.head<3>().norm() + 5000.0) / 1.47e8;
    ASSERT_NEAR(q.normal_offset, std::abs(q.sun_latitude), parallax) << q.t_s;
    ASSERT_NEAR(q.normal_syn.norm(), 1.0, 1e-12);
  }
  EXPECT_LT(r.max_sun_latitude, 5.4 * kDegToRad);
  EXPECT_GT(r.max_sun_latitude, 0.1 * kDegToRad);
  // Every arc again: GCRS km, km/s, seconds; ERFA at every evaluation.
  const EphemerisModel model = EphemerisSsoModel(o);
  const Vec3d n = ConeClockToSsf(o.cone, o.clock);
  const Rhs rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
    const SunMoonState b = SunMoonEphemeris(AddDays(r.epoch, t / kSecondsPerDay));
    *dx = EphemerisDynamics<double>(model, ThirdBodies{b.sun_r_km, b.moon_r_km, b.moon_v_kms},
                                    State6d(x), n);
  };
  PropagatorOptions po;
  po.rtol = 1e-12;
  po.atol = 1e-9;
  po.record_steps = false;
  double worst_km = 0.0;
  for (size_t j = 0; j + 1 < r.patches.size(); ++j) {
    const GenericResult g =
        IntegrateDop853(rhs, r.patch_t_s[j], r.patches[j], r.patch_t_s[j + 1], {}, po);
    ASSERT_EQ(g.status, PropagationStatus::kReachedFinalTime);
    worst_km = std::max(worst_km, (g.x_final.head<3>() - r.patches[j + 1].head<3>()).norm());
  }
  // The table's Hermite interpolation (1e-3 km for the Moon) against ERFA itself, grown over
  // an arc of 3.7 days of the unstable orbit.
  EXPECT_LT(worst_km, 0.1);
  std::printf(
      "ERFA model: epoch %s, %d iterations, defects %.3g km %.3g km/s, re-propagated "
      "with ERFA %.3g km, correction %.1f km\n",
      r.epoch_utc.c_str(), r.solve.num_iterations, r.max_position_defect_km,
      r.max_velocity_defect_kms, worst_km, r.max_patch_correction_km);
  for (size_t p = 0; p < r.per_period.size(); ++p)
    std::printf("  period %zu: deviation max %.1f km rms %.1f km\n", p,
                r.per_period[p].max_deviation_km, r.per_period[p].rms_deviation_km);
  std::printf("  normal offset max %.3f deg, Sun latitude max %.3f deg\n",
              r.max_normal_offset / kDegToRad, r.max_sun_latitude / kDegToRad);
  std::printf("  Moon distance %.0f..%.0f km, shadow Earth %.1f h Moon %.1f h\n",
              r.min_moon_distance_km, r.max_moon_distance_km, r.earth_shadow_hours,
              r.moon_shadow_hours);
}

// The nearest member: a solution again (its arcs close), no farther from the CR3BP patch points
// than the minimum-norm one, and in the CR3BP limit still the CR3BP orbit.
TEST(EphemerisSso, TheNearestMemberIsASolutionNoFartherFromTheCr3bpPoints) {
  const OrbitTable& o = SsoTable();
  EphemerisSsoOptions opt;
  opt.nearest_member = true;
  const EphemerisSsoResult r = BuildEphemerisSso(o, opt);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.projection_iterations, 0);
  EXPECT_LT(r.max_position_defect_km, 1e-3);
  EXPECT_LT(r.max_velocity_defect_kms, 1e-8);
  EXPECT_NEAR(r.distance_solved, ErfaOrbit().distance, 1e-12);  // the same solve first
  EXPECT_LE(r.distance, r.distance_solved);
  std::printf("nearest member: %d iterations, distance %.6f -> %.6f, correction %.1f km\n",
              r.projection_iterations, r.distance_solved, r.distance, r.max_patch_correction_km);
  const double theta0 = o.model.theta_s0 - kOmegaSun * 5.0 / kTimeUnitDays;
  const SunMoonSource src = CircularSource(theta0);
  const EphemerisModel model = Cr3bpAsEphemeris(o);
  const EphemerisSsoResult c = BuildEphemerisSso(o, opt, &src, &model);
  ASSERT_TRUE(c.ok()) << c.message;
  for (const EphemerisSsoSample& q : c.samples) ASSERT_LT(q.deviation_km, 1e-2) << q.t_s;
}

// theta_s = pi (the Sun on the frame's -x axis) is the full Moon: the published full Moons of
// 2011-03-19 18:10 UT and 2021-03-28 18:48 UT (NASA). Full Moon is defined by the apparent
// ecliptic longitudes; the angle here is geometric and in the Moon's orbital plane. Reducing a
// longitude from one plane to the other moves it by up to i^2 / 4 = 0.12 deg (i = 5.14 deg),
// for the Moon and for the Sun: 0.23 deg, and the Sun's aberration 20 arcsec, 0.24 deg, 32 min
// at the slowest relative motion (11 deg/day): 0.6 h.
TEST(EphemerisSso, TheTrueSunAngleIsPiAtThePublishedFullMoons) {
  for (const char* utc : {"2011-03-19T18:10:00", "2021-03-28T18:48:00"}) {
    const TtJulianDate t = ParseIsoEpoch(utc);
    auto g = [&](double hours) {
      const TtJulianDate d = AddDays(t, hours / 24.0);
      const double a = TrueSunAngle(EarthMoonFrameAt(d), SunMoonEphemeris(d).sun_r_km);
      return std::remainder(a - std::numbers::pi, 2.0 * std::numbers::pi);
    };
    double lo = -24.0, hi = 24.0;
    ASSERT_LT(g(lo), 0.0) << utc;
    ASSERT_GT(g(hi), 0.0) << utc;
    for (int i = 0; i < 40; ++i) (g(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(lo, 0.0, 0.6) << utc;
    std::printf("%s: theta_s = pi %+.2f h from the published full Moon\n", utc, lo);
  }
}

TEST(EphemerisSso, BadOptionsNameTheField) {
  const OrbitTable& o = SsoTable();
  auto message = [&](EphemerisSsoOptions opt) {
    try {
      BuildEphemerisSso(o, opt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EphemerisSsoOptions opt;
  opt.periods = 3;
  EXPECT_EQ(message(opt), "ephemeris_orbit.periods: value 3 is outside [4, 36]");
  opt = EphemerisSsoOptions();
  opt.epoch = "2027-02-30T00:00:00";
  EXPECT_EQ(message(opt).rfind("ephemeris_orbit.epoch: value \"2027-02-30T00:00:00\"", 0), 0u)
      << message(opt);
  opt.epoch = "2099-11-01T00:00:00";  // the span runs past 2100
  EXPECT_EQ(message(opt).rfind("ephemeris_orbit.epoch: ", 0), 0u) << message(opt);
  OrbitTable half = o;  // not Sun-locked
  half.period *= 0.75;
  for (double& t : half.t) t *= 0.75;
  EXPECT_THROW(BuildEphemerisSso(half, EphemerisSsoOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
