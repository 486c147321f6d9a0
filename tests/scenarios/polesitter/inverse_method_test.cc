// Tests of scenarios/polesitter/inverse_method.h (Ceriotti & McInnes 2011, Algorithm 1):
// pure SEP against the rocket equation (a constant required acceleration, and the flat orbit
// with the required acceleration derived here in the inertial frame), the minimum-thrust sail
// attitude against a brute-force grid over cone and clock (with the sail force of
// lib/hybrid_dynamics.h, not the paper's Eqs. 5-6-9 that the method uses), and the paper's
// numbers: the best constant distance (Fig. 7, Table 3), the thrust peaks of Figs. 5 and 10,
// the nearly flat optima of Tables 2 and 3, and the tilt comparison of Sec. II.A.2.
#include "sailtraj/scenarios/polesitter/inverse_method.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMu = kMuSunEarth;
const double kObliquity = kPoleSitterObliquityDeg * kDegToRad;
constexpr double kM0Kg = 1000.0;                             // the paper's initial mass
const double kMilliNewton = 1e3 * ThrustUnitNewtons(kM0Kg);  // [mN] per force unit

HybridModel Model(double beta0) {
  HybridModel m;
  m.beta0 = beta0;
  return m;
}
InverseMethodResult Flat(double beta0, double d, int steps = 2000) {
  InverseMethodOptions o;
  o.num_steps = steps;
  return RunInverseMethod(Model(beta0), PoleSitterPath(FlatShape{d}.Law()), o);
}
InverseMethodResult Tilted(double beta0, double d0, double d1) {
  return RunInverseMethod(Model(beta0), PoleSitterPath(TiltedShape{d0, d1}.Law()));
}

TEST(InverseMethod, ConstantRequiredAccelerationGivesTheRocketEquation) {
  // A point fixed in (A) (0.01831 AU above the Earth at the summer solstice, Baig & McInnes's
  // equilibrium) needs the constant a = grad U. Pure SEP: m_i+1 = m_i (1 - a dt / v_e) by Eq. 20,
  // so m_N = (1 - a dt / v_e)^N, which tends to the rocket equation exp(-a t / v_e).
  const PathPoint<double> fixed =
      PoleSitterKinematics<double>(kMu, kObliquity, kPi, DistanceSample<double>{0.01831, 0, 0});
  const PathFunction path = [&](double) {
    return PathPoint<double>{fixed.r, Vec3d::Zero(), Vec3d::Zero()};
  };
  const double a = PotentialAcceleration<double>(kMu, fixed.r).norm();
  const double ve = ExhaustVelocityLuTu(3200.0);
  for (int steps : {100, 1000, 10000}) {
    InverseMethodOptions o;
    o.num_steps = steps;
    const InverseMethodResult r = RunInverseMethod(Model(0.0), path, o);
    ASSERT_EQ(r.status, InverseMethodStatus::kCompleted);
    ASSERT_EQ(static_cast<int>(r.samples.size()), steps + 1);
    const double dt = 2 * kPi / steps;
    // N products of (1 - x): rounding N eps at most.
    EXPECT_NEAR(r.final_mass, std::pow(1 - a * dt / ve, steps), steps * 2.3e-16);
    // The rocket equation, to the first-order error of Eq. 20: ln m_N = -a t/v_e - N x^2/2 - ...
    const double x = a * dt / ve;
    EXPECT_NEAR(std::log(r.final_mass), -a * 2 * kPi / ve - steps * x * x / 2,
                steps * x * x * x / 3 * 1.01 + steps * 2.3e-16);
    // Every sample: T = m a, along a (SEP only), cone/clock of the thrust = those of a.
    for (const InverseMethodSample& s : r.samples) {
      EXPECT_NEAR(s.thrust, s.mass * a, 1e-15);
      EXPECT_NEAR(s.thrust_cone, s.sail.required_cone, 1e-15);
      EXPECT_NEAR(s.thrust_clock, s.sail.required_clock, 1e-15);
      EXPECT_EQ(s.sail.sail_acceleration.norm(), 0.0);
    }
  }
}

// The required acceleration of a flat pole-sitter derived in the inertial barycentric frame
// (no Coriolis or centrifugal terms): the spacecraft keeps a fixed offset d [sin e, 0, cos e]
// from the Earth, so it accelerates as the Earth does, -(1 - mu) [cos t, sin t, 0], and the
// thrust must supply that minus the gravity of the Sun at -mu [cos t, sin t, 0] and the Earth.
double InertialRequiredAcceleration(double d, double t) {
  const Vec3d u(std::cos(t), std::sin(t), 0.0);
  const Vec3d sun = -kMu * u, earth = (1 - kMu) * u;
  const Vec3d r = earth + d * Vec3d(std::sin(kObliquity), 0.0, std::cos(kObliquity));
  const Vec3d gravity = -(1 - kMu) * (r - sun) / std::pow((r - sun).norm(), 3) -
                        kMu * (r - earth) / std::pow((r - earth).norm(), 3);
  return (-(1 - kMu) * u - gravity).norm();
}

TEST(InverseMethod, PureSepOnAFlatOrbitFollowsTheRocketEquation) {
  // |a| varies along a flat orbit (the Sun's tidal pull turns with the year), so the rocket
  // equation takes dv = int |a| dt: m_f = exp(-dv / v_e), and Eq. 20 adds its first-order error
  // -(dt/2) int (a/v_e)^2 dt to ln m_f. The integrals by the trapezoidal rule on 4096 points
  // (the integrand is smooth and periodic, so the rule is exact to rounding).
  const double d = 0.0174, ve = ExhaustVelocityLuTu(3200.0);
  const int quad = 4096;
  double dv = 0, a2 = 0, a_min = 1e9, a_max = 0;
  for (int i = 0; i < quad; ++i) {
    const double a = InertialRequiredAcceleration(d, 2 * kPi * i / quad);
    dv += a * 2 * kPi / quad;
    a2 += a * a / (ve * ve) * 2 * kPi / quad;
    a_min = std::min(a_min, a), a_max = std::max(a_max, a);
  }
  const int steps = 2000;
  const InverseMethodResult r = Flat(0.0, d, steps);
  ASSERT_EQ(r.status, InverseMethodStatus::kCompleted);
  const double dt = 2 * kPi / steps;
  // Third-order term N x^3 / 3 with x = a dt / v_e ~ 1e-4: ~1e-9.
  EXPECT_NEAR(std::log(r.final_mass), -dv / ve - dt / 2 * a2, 2e-9);
  EXPECT_NEAR(r.final_mass, std::exp(-dv / ve), dt / 2 * a2 * 1.01);  // Eq. 20 vs the limit
  for (const InverseMethodSample& s : r.samples) {
    EXPECT_NEAR(s.required_acceleration.norm(), InertialRequiredAcceleration(d, s.t), 1e-14);
    EXPECT_NEAR(s.thrust, s.mass * s.required_acceleration.norm(), 1e-16);
  }
  std::printf(
      "flat %.4f AU, pure SEP: |a| in [%.6f, %.6f] LU/TU^2 (%.4f..%.4f mm/s^2), "
      "dv = %.4f km/s, m_f = %.3f kg (rocket equation %.3f kg)\n",
      d, a_min, a_max, a_min * kSunEarthAccelerationUnitMS2 * 1e3,
      a_max * kSunEarthAccelerationUnitMS2 * 1e3, dv * kSunEarthVelocityUnitMS * 1e-3,
      kM0Kg * r.final_mass, kM0Kg * std::exp(-dv / ve));
}

// |a_T| for a sail normal given by cone and clock in (B), with the Cartesian sail force of
// lib/hybrid_dynamics.h (Eq. 2 without t).
double SepAcceleration(const HybridModel& model, const Vec3d& r, double m, const Vec3d& a,
                       double alpha, double delta) {
  return (a - HybridSailAcceleration<double>(model, r, m, ConeClockToSsf(alpha, delta))).norm();
}

TEST(InverseMethod, SailAttitudeMatchesABruteForceGridSearch) {
  // A brute-force search over cone and clock together, without Eq. 18 or Eqs. 5-6-9: a global
  // grid of cone 0..90 deg by 0.5 deg and clock 0..360 deg by 1 deg finds the basin, then five
  // zooms of 41 x 41 points over +-2 cells at a tenth of the cell each. The last cells are
  // 5e-6 x 1e-5 deg, where the grid's minimum exceeds the true one by the curvature (< 1 per
  // rad^2 here) over half a cell, ~1e-20: the search is exact to rounding. The method's minimum
  // must equal it to 1e-12 |a| (Brent stops at ~1.5e-8 |alpha| in the cone; the error in |a_T| is
  // quadratic in that) and its angles must agree to 1e-6 rad.
  int points = 0;
  double worst = 0, worst_angle = 0;
  for (double beta0 : {0.05, 0.1}) {
    const HybridModel model = Model(beta0);
    for (const DistanceLaw& law :
         {FlatShape{0.01}.Law(), TiltedShape{0.01, 0.018}.Law(), FlatShape{0.025}.Law()}) {
      const PathFunction path = PoleSitterPath(law);
      for (double t : {0.0, 1.0, 2.2, kPi, 4.0, 5.5}) {
        for (double m : {1.0, 0.85}) {
          const PathPoint<double> p = path(t);
          const Vec3d a = RequiredAcceleration<double>(kMu, p.r, p.v, p.a);
          const MinimumThrustAttitude att = FindMinimumThrustAttitude(model, p.r, m, a);
          const double found = att.sep_acceleration.norm();
          // The method's Eqs. 5-6-9 force equals the Cartesian one for its normal.
          EXPECT_NEAR(found, SepAcceleration(model, p.r, m, a, att.cone, att.clock), 1e-15);
          EXPECT_GE(att.cone, 0.0);
          EXPECT_LE(att.cone, kPi / 2);
          double dc = 0.5 * kDegToRad, dk = 1.0 * kDegToRad;
          double grid = 1e9, g_cone = 0, g_clock = 0;
          for (int i = 0; i <= 180; ++i)
            for (int j = 0; j < 360; ++j) {
              const double v = SepAcceleration(model, p.r, m, a, i * dc, j * dk);
              if (v < grid) grid = v, g_cone = i * dc, g_clock = j * dk;
            }
          for (int zoom = 0; zoom < 5; ++zoom) {
            const double c0 = g_cone, k0 = g_clock;
            dc /= 10, dk /= 10;
            for (int i = -20; i <= 20; ++i)
              for (int j = -20; j <= 20; ++j) {
                const double cone = std::clamp(c0 + i * dc, 0.0, kPi / 2);
                const double v = SepAcceleration(model, p.r, m, a, cone, k0 + j * dk);
                if (v < grid) grid = v, g_cone = cone, g_clock = k0 + j * dk;
              }
          }
          const std::string where = "beta0 " + std::to_string(beta0) + " t " + std::to_string(t) +
                                    " m " + std::to_string(m);
          EXPECT_NEAR(found, grid, 1e-12 * a.norm()) << where;
          EXPECT_NEAR(att.cone, g_cone, 1e-6) << where;
          if (att.cone > 1e-3) {  // the clock matters only for a tilted sail
            EXPECT_NEAR(std::remainder(att.clock - g_clock, 2 * kPi), 0.0, 1e-6) << where;
          }
          worst = std::max(worst, std::abs(found - grid) / a.norm());
          worst_angle = std::max(worst_angle, std::abs(att.cone - g_cone));
          // Eq. 18: the clock of a is optimal for the cone found.
          for (double dd : {-1e-3, 1e-3})
            EXPECT_GT(SepAcceleration(model, p.r, m, a, att.cone, att.clock + dd), found);
          ++points;
        }
      }
    }
  }
  EXPECT_EQ(points, 72);
  std::printf("72 points: |a_T(method) - a_T(grid)| <= %.1e |a|, cone differs <= %.1e rad\n", worst,
              worst_angle);
}

TEST(InverseMethod, ResultDoesNotDependOnTheConeGridOnceResolved) {
  // The paper's 4 starts against 16 and 64 grid points: the same final mass to rounding.
  InverseMethodOptions o;
  o.num_steps = 500;
  double masses[3];
  int i = 0;
  for (int grid : {4, 16, 64}) {
    o.cone_search.grid_points = grid;
    masses[i++] =
        RunInverseMethod(Model(0.05), PoleSitterPath(TiltedShape{0.01, 0.018}.Law()), o).final_mass;
  }
  EXPECT_NEAR(masses[0], masses[2], 1e-12);
  EXPECT_NEAR(masses[1], masses[2], 1e-12);
}

TEST(InverseMethod, BestFlatDistanceIsThePapers) {
  // Fig. 7 (text): the propellant "has a minimum for distances of about 0.0170 AU, 0.0175 AU and
  // 0.0180 AU" for beta0 = 0, 0.05, 0.1: values at 0.0005-AU steps, so +-0.00025 AU is what
  // they state. Table 3's text calls the beta0 = 0.05 limit "about 0.0174 AU" (the smallest
  // distance of its last row, 0.017410); the same bound applies.
  InverseMethodOptions o;
  o.num_steps = 4000;  // Eq. 20's error in m_f: ~0.002 kg (InverseMethod.MassConverges...)
  const double paper[3] = {0.0170, 0.0175, 0.0180};
  FlatDistanceOptimum best[3];
  for (int i = 0; i < 3; ++i) {
    const double beta0 = 0.05 * i;
    best[i] = FindBestFlatDistance(Model(beta0), o, 0.012, 0.025, 1e-6);
    std::printf("beta0 = %.2f: best flat distance %.6f AU (Fig. 7: %.4f), m_f = %.3f kg, %d runs\n",
                beta0, best[i].distance, paper[i], kM0Kg * best[i].final_mass, best[i].runs);
    EXPECT_NEAR(best[i].distance, paper[i], 0.00025) << "beta0 = " << beta0;
  }
  EXPECT_NEAR(best[1].distance, 0.0174, 0.00025);
  // The optimum moves outwards with the sail (the paper's ordering).
  EXPECT_LT(best[0].distance, best[1].distance);
  EXPECT_LT(best[1].distance, best[2].distance);
  // Table 3 (beta0 = 0.05) approaches the flat orbit as w grows: rows (max d - min d, midpoint,
  // m_f) = (0.000912, 0.017464, 901.00), (0.000476, 0.017508, 900.42), (0.000244, 0.017532,
  // 900.10). Extrapolated to zero spread through the last two rows (through all three by a
  // parabola): the flat optimum at 0.017557 (0.017558) AU with 899.763 (899.755) kg. The mass
  // bound 0.03 kg: the two extrapolations differ by 0.008 kg, the printed 0.01 kg is amplified 3.1
  // times (0.016 kg), the printed spreads move it by 0.004 kg. The distance bound 1e-4 AU: four
  // times the midpoints' last step (2.4e-5 AU), a smoothness assumption rather than arithmetic.
  EXPECT_NEAR(kM0Kg * best[1].final_mass, 899.763, 0.03);
  EXPECT_NEAR(best[1].distance, 0.017557, 1e-4);
}

TEST(InverseMethod, FlatOrbitMassesAndThrustAgainstThePaper) {
  std::printf("flat orbits, m0 = 1000 kg, one year (N = 2000):\n  d [AU]   ");
  for (double beta0 : {0.0, 0.05, 0.1}) std::printf("| beta0 %.2f: m_f [kg], max T [mN] ", beta0);
  std::printf("\n");
  for (double d : {0.010, 0.012, 0.014, 0.015, 0.017, 0.0175, 0.020, 0.025}) {
    std::printf("  %.4f   ", d);
    for (double beta0 : {0.0, 0.05, 0.1}) {
      const InverseMethodResult r = Flat(beta0, d);
      ASSERT_EQ(r.status, InverseMethodStatus::kCompleted);
      std::printf("|        %8.2f, %6.1f          ", kM0Kg * r.final_mass,
                  kMilliNewton * r.max_thrust);
    }
    std::printf("\n");
  }
  // Fig. 5 (text): on the flat orbit at 0.01 AU the largest thrust is 227 mN (pure SEP),
  // 169 mN (beta0 = 0.05) and 146 mN (0.1). Printed to 1 mN (+-0.5); another 0.5 mN for what the
  // paper leaves open (its time grid, where the peak is sampled, and its constants).
  const double fig5[3] = {227.0, 169.0, 146.0};
  for (int i = 0; i < 3; ++i) {
    const InverseMethodResult r = Flat(0.05 * i, 0.01);
    const auto peak =
        std::max_element(r.samples.begin(), r.samples.end(),
                         [](const auto& a, const auto& b) { return a.thrust < b.thrust; });
    std::printf("flat 0.01 AU, beta0 = %.2f: max T = %.2f mN at t = %.3f yr (Fig. 5: %.0f mN)\n",
                0.05 * i, kMilliNewton * r.max_thrust, peak->t / (2 * kPi), fig5[i]);
    EXPECT_NEAR(kMilliNewton * r.max_thrust, fig5[i], 1.0) << "beta0 = " << 0.05 * i;
  }
  // Table 2, d_max = 0.012 AU (beta0 = 0.05): the optimum is "substantially flat" (0.011991 to
  // 0.012 AU) with m_f = 878.01 kg. The flat orbit at 0.012 AU is feasible for that problem, so
  // it can be worse only by what 9e-6 AU of freedom buys (Table 3's slope, 1380 kg/AU: 0.012 kg);
  // with the printed 0.005 kg and Eq. 20's error at N = 2000 (0.005 kg), 0.03 kg.
  const double m_012 = kM0Kg * Flat(0.05, 0.012).final_mass;
  std::printf("beta0 = 0.05: flat 0.012 AU %.3f kg (Table 2: 878.01)\n", m_012);
  EXPECT_NEAR(m_012, 878.01, 0.03);
}

TEST(InverseMethod, TiltedOrbitAgainstThePaper) {
  // Fig. 10 (text): d0 = 0.01, d1 = 0.018 AU; the largest thrust is at t = 0 and "ranges from
  // 243 mN to 130 mN for increasing values of beta0". Tilting the other way (d0 = 0.018,
  // d1 = 0.01) "produces a much worse result", and the tilted orbit saves mass over the flat
  // one at 0.01 AU (Fig. 11 against Fig. 6).
  const double fig10[3] = {243.0, 0.0, 130.0};
  for (int i = 0; i < 3; ++i) {
    const double beta0 = 0.05 * i;
    const InverseMethodResult tilted = Tilted(beta0, 0.01, 0.018);
    const InverseMethodResult reversed = Tilted(beta0, 0.018, 0.01);
    const InverseMethodResult flat = Flat(beta0, 0.01);
    ASSERT_EQ(tilted.status, InverseMethodStatus::kCompleted);
    const double t_max = kMilliNewton * tilted.max_thrust;
    std::printf(
        "tilted 0.01 -> 0.018 AU, beta0 = %.2f: m_f = %.2f kg, max T = %.1f mN at t = %.3f "
        "(T(0) = %.1f mN); reversed %.2f kg; flat 0.01 AU %.2f kg\n",
        beta0, kM0Kg * tilted.final_mass, t_max,
        std::max_element(tilted.samples.begin(), tilted.samples.end(),
                         [](const auto& a, const auto& b) { return a.thrust < b.thrust; })
            ->t,
        kMilliNewton * tilted.samples.front().thrust, kM0Kg * reversed.final_mass,
        kM0Kg * flat.final_mass);
    EXPECT_NEAR(kMilliNewton * tilted.samples.front().thrust, t_max, 1e-9);  // the peak at t = 0
    if (fig10[i] > 0) {  // the bound of Fig. 5's values (the peak at t = 0 needs no time grid)
      EXPECT_NEAR(t_max, fig10[i], 1.0) << "beta0 = " << beta0;
    }
    // The tilt direction matters through the sail ("much worse": by more than 10 kg here).
    // Pure SEP is indifferent to it in Hill's approximation, which is symmetric under the point
    // reflection about the Earth that maps one orbit onto the other half a year later (and m_f
    // depends only on int |a| dt then); the full CR3BP breaks that at order d of the Sun's share
    // of |a| (about a third): 169 kg x 0.018 / 3 ~ 1 kg at most.
    if (beta0 > 0) {
      EXPECT_GT(tilted.final_mass, reversed.final_mass + 0.010) << "beta0 = " << beta0;
    } else {
      EXPECT_NEAR(tilted.final_mass, reversed.final_mass, 0.001);
    }
    EXPECT_GT(tilted.final_mass, flat.final_mass);
  }
}

TEST(InverseMethod, MassConvergesAtFirstOrderInTheStep) {
  // Eq. 20 is explicit Euler: halving dt halves the error of m_f.
  const double m1 = Flat(0.05, 0.015, 250).final_mass, m2 = Flat(0.05, 0.015, 500).final_mass,
               m4 = Flat(0.05, 0.015, 1000).final_mass;
  EXPECT_NEAR((m1 - m2) / (m2 - m4), 2.0, 0.05);
}

TEST(InverseMethod, RunningOutOfPropellantIsAStatusNotAThrow) {
  // Pure SEP at 0.01 AU uses 207 kg of 1000 in a year; with 100 kg of propellant the run stops
  // where Eq. 20 would cross the dry mass, before mid-year.
  InverseMethodOptions o;
  o.dry_mass = 0.9;
  const InverseMethodResult r =
      RunInverseMethod(Model(0.0), PoleSitterPath(FlatShape{0.01}.Law()), o);
  EXPECT_EQ(r.status, InverseMethodStatus::kMassDepleted);
  EXPECT_EQ(ToString(r.status), "mass depleted");
  EXPECT_NE(r.message.find("runs out"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.final_mass));
  const InverseMethodSample& last = r.samples.back();
  EXPECT_GT(last.mass, 0.9);
  EXPECT_LE(last.mass - last.thrust * (2 * kPi / o.num_steps) / ExhaustVelocityLuTu(3200.0), 0.9);
  EXPECT_LT(last.t, kPi);
}

TEST(InverseMethod, BadInputThrowsNamingTheField) {
  InverseMethodOptions o;
  o.num_steps = 0;
  try {
    RunInverseMethod(Model(0.05), PoleSitterPath(FlatShape{0.01}.Law()), o);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_steps = 0"), std::string::npos) << e.what();
  }
  o = InverseMethodOptions{};
  o.cone_search.grid_points = 2;
  EXPECT_NE(o.Validate().find("grid_points = 2"), std::string::npos);
  EXPECT_THROW(RunInverseMethod(Model(-1.0), PoleSitterPath(FlatShape{0.01}.Law())),
               std::invalid_argument);
  EXPECT_THROW(PoleSitterPath(DistanceLaw{}), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
