// Tests of the SSO (scenarios/sso.h) checked with the propagator, not with the shooting code:
// every tabulated state propagates onto the next one, the orbit is periodic for both Sun
// phases, displaced south, around L2, reproducible, with a symplectic monodromy.
#include "sailtraj/scenarios/orbits/sso.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "sailtraj/lib/libration_points.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/analysis/losl_map.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

// The two orbits are generated once for all tests (each takes well under a second).
const SsoResult& Sso(double theta_s0) {
  static const SsoResult zero = [] {
    SsoOptions o;
    o.theta_s0 = 0.0;
    return GenerateSso(o);
  }();
  static const SsoResult pi = [] {
    SsoOptions o;
    o.theta_s0 = std::numbers::pi;
    return GenerateSso(o);
  }();
  return theta_s0 == 0.0 ? zero : pi;
}

class SsoPhaseTest : public ::testing::TestWithParam<double> {};

TEST_P(SsoPhaseTest, ConstructionConvergesAsThePaperDescribes) {
  const SsoResult& r = Sso(GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  // a0 from 0 to 0.1 in steps of 0.01 (REFERENCE.md: 0.005-0.01 steps converge in a few
  // Newton iterations).
  EXPECT_EQ(r.continuation.rejected_steps, 0);
  EXPECT_EQ(r.continuation.accepted_steps, 10);
  for (size_t i = 1; i < r.continuation.iterations.size(); ++i)
    EXPECT_LE(r.continuation.iterations[i], 6) << i;
  const OrbitTable& t = r.table;
  EXPECT_DOUBLE_EQ(t.model.a0, 0.1);
  EXPECT_EQ(t.revolutions, 3);
  // Two synodic periods: 4 pi / 0.9252 = 13.5823 TU.
  EXPECT_NEAR(t.period, 4.0 * std::numbers::pi / 0.9252, 1e-12);
  EXPECT_NEAR(t.cone, -35.26 * std::numbers::pi / 180.0, 1e-15);
  ASSERT_GE(t.t.size(), 200u);
  EXPECT_EQ(t.t.front(), 0.0);
  EXPECT_EQ(t.t.back(), t.period);
  EXPECT_NO_THROW(ValidateOrbitTable(t));
  // t = 0 at the northern tip: on the x-z plane moving perpendicular to it, above the plane.
  EXPECT_EQ(t.x.front()(1), 0.0);
  EXPECT_EQ(t.x.front()(3), 0.0);
  EXPECT_EQ(t.x.front()(5), 0.0);
  EXPECT_GT(t.x.front()(2), 0.1);
}

TEST_P(SsoPhaseTest, EveryTabulatedStatePropagatesOntoTheNext) {
  const SsoResult& r = Sso(GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  const OrbitTable& t = r.table;
  const ConeClockSteering steering(t.cone, t.clock);
  PropagatorOptions po;
  po.rtol = 1e-13;
  po.atol = 1e-13;
  double worst = 0.0;
  const size_t n = t.t.size();
  for (size_t k = 0; k + 1 < n; ++k) {
    const SailTrajectory a = PropagateSail(t.model, steering, t.t[k], t.x[k], t.t[k + 1], {}, po);
    ASSERT_EQ(a.status, PropagationStatus::kReachedFinalTime);
    worst = std::max(worst, (a.x.back() - t.x[k + 1]).lpNorm<Eigen::Infinity>());
  }
  // The last interval ends on x(T), which the table stores as x(0): the orbit closes. Over one
  // table interval (T/400) the shooting residual (1e-11) and the integrator error (1e-13 per
  // step) stay far below the 1e-10 the brief requires.
  EXPECT_LT(worst, 1e-10);
  EXPECT_EQ(t.x.back(), t.x.front());
  // One full period propagated from the tip: limited by the instability (eigenvalue ~3e6),
  // REFERENCE.md: "cannot close better than ~1e-9"; 1e-7 leaves room for the integrator.
  EXPECT_LT(r.analysis.periodicity_error, 1e-7);
}

TEST_P(SsoPhaseTest, DisplacedSouthAroundL2AndClearOfTheMoon) {
  const SsoResult& r = Sso(GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  double z_mean = 0.0, x_mean = 0.0, x_min = 1e9, x_max = -1e9;
  for (size_t k = 0; k + 1 < r.table.x.size(); ++k) {
    z_mean += r.table.x[k](2);
    x_mean += r.table.x[k](0);
    x_min = std::min(x_min, r.table.x[k](0));
    x_max = std::max(x_max, r.table.x[k](0));
  }
  z_mean /= static_cast<double>(r.table.x.size() - 1);
  x_mean /= static_cast<double>(r.table.x.size() - 1);
  EXPECT_LT(z_mean, -0.02);  // the pitched sail displaces the orbit south (paper Sec. 3.1);
                             // measured -0.0375 (theta_s0 = 0) and -0.0392 (pi)
  // In the L2 region: like its natural start (x in [0.978, 1.111]) the orbit stays on the
  // far side of the Moon on average and within [x_L2 - 0.25, x_L2 + 0.1] (measured
  // [0.936, 1.129] and [0.935, 1.184]; x_L2 = 1.1557, the Moon at 0.98785).
  const double x_l2 = CollinearPointX(kMuEarthMoon, CollinearPoint::kL2);
  EXPECT_GT(x_mean, 1.0 - kMuEarthMoon);
  EXPECT_GT(x_max, 1.0 - kMuEarthMoon);
  EXPECT_GT(x_min, x_l2 - 0.25);
  EXPECT_LT(x_max, x_l2 + 0.1);
  // Clear of the paper's four-Moon-radii limit (6,952 km).
  EXPECT_GT(r.analysis.min_moon_distance * kLengthUnitKm, kMinMoonAltitudeKm);
}

TEST_P(SsoPhaseTest, MonodromyIsSymplectic) {
  const SsoResult& r = Sso(GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& ev = r.table.monodromy_eigenvalues;
  ASSERT_EQ(ev.size(), 6u);
  // REFERENCE.md: the orbit is very unstable, largest eigenvalue ~3e6.
  EXPECT_GT(std::abs(ev[0]), 1e6);
  EXPECT_LT(std::abs(ev[0]), 1e7);
  // The flow preserves phase volume (divergence-free), so det M = 1, and the eigenvalues of
  // the Hamiltonian monodromy come in reciprocal pairs. The product of the computed
  // eigenvalues checks both the STM chain and the small-eigenvalue recovery; relative 1e-6
  // allows for eps * |M| ~ 1e-9 errors in each STM product.
  std::complex<double> prod = 1.0;
  for (const auto& e : ev) prod *= e;
  EXPECT_NEAR(prod.real(), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(ev[0] * ev[5]), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(ev[1] * ev[4]), 1.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(BothSunPhases, SsoPhaseTest, ::testing::Values(0.0, std::numbers::pi));

TEST(Sso, IdenticalFromRunToRun) {
  SsoOptions o;
  const SsoResult again = GenerateSso(o);
  ASSERT_TRUE(again.ok()) << again.message;
  const SsoResult& first = Sso(std::numbers::pi);  // the default phase
  ASSERT_EQ(again.table.x.size(), first.table.x.size());
  for (size_t k = 0; k < first.table.x.size(); ++k) {
    ASSERT_EQ(again.table.t[k], first.table.t[k]) << k;
    ASSERT_EQ(again.table.x[k], first.table.x[k]) << k;  // bit for bit
  }
  EXPECT_EQ(OrbitToJson(again.table), OrbitToJson(first.table));
}

TEST(Sso, TheTwoSunPhasesGiveDistinctOrbits) {
  ASSERT_TRUE(Sso(0.0).ok());
  ASSERT_TRUE(Sso(std::numbers::pi).ok());
  const double d =
      (Sso(0.0).orbit.tip() - Sso(std::numbers::pi).orbit.tip()).lpNorm<Eigen::Infinity>();
  EXPECT_GT(d, 0.01);  // REFERENCE.md: two distinct solutions at a0 = 0.1
}

TEST(Sso, DefaultSunPhaseReproducesThePapersLoslMapFeatures) {
  // Paper Sec. 8, Fig. 11 (REFERENCE.md: a shape check): backward LOSL transfers from
  // arrival phases 0.456-0.507 P escape, 0.556-0.573 P hit the Moon, and the quickest
  // 250-km transfer arrives at 0.1205 P after 50.7 days. With 200 phases (0.005 P apart),
  // theta_s0 = pi gives escapes over 0.46-0.505, Moon impacts over 0.56-0.57 and 50.74
  // days at 0.12 P; theta_s0 = 0 matches none of these (docs/DECISIONS.md).
  const SsoResult& def = Sso(std::numbers::pi);
  ASSERT_TRUE(def.ok()) << def.message;
  LoslMapOptions lo;
  lo.samples = 200;
  lo.jobs = 1;
  for (int k : {93, 96, 100})  // phases 0.465, 0.48, 0.50
    EXPECT_EQ(ComputeLoslMapSample(def.table, k, lo).stop, LoslStop::kEarthDistance) << k;
  for (int k : {112, 114})  // phases 0.56, 0.57
    EXPECT_EQ(ComputeLoslMapSample(def.table, k, lo).stop, LoslStop::kMoonImpact) << k;
  const LoslMapSample quick = ComputeLoslMapSample(def.table, 24, lo);  // phase 0.12
  EXPECT_EQ(quick.stop, LoslStop::kEarthAltitude);
  EXPECT_NEAR(quick.stop_days, 50.7, 0.5);  // the paper's value; sampling offset 0.0005 P
  // The other phase: phase 0.48 reaches the Earth instead of escaping.
  const SsoResult& other = Sso(0.0);
  ASSERT_TRUE(other.ok()) << other.message;
  EXPECT_NE(ComputeLoslMapSample(other.table, 96, lo).stop, LoslStop::kEarthDistance);
}

TEST(Sso, MinimumMoonDistanceMatchesBruteForceSampling) {
  // The refined closest approach (400 samples + golden section) against the plain minimum of
  // an 8000-sample table: 8000 samples leave at most ~(0.3 DU/TU * T/8000)^2 / (2 r) ~ 1e-7 DU,
  // so the two agree to 1e-6 DU (0.4 km), and the refined one is never larger.
  const SsoResult& r = Sso(std::numbers::pi);
  ASSERT_TRUE(r.ok()) << r.message;
  std::vector<double> t;
  std::vector<State6d> x;
  SsoOptions o;
  const OrbitAnalysis dense = AnalyzeOrbit(r.orbit, o.shooting, 8000, &t, &x);
  ASSERT_TRUE(dense.ok()) << dense.message;
  double brute = 1e9;
  for (const State6d& s : x)
    brute = std::min(brute, MoonDistance<double>(kMuEarthMoon, s.head<3>()));
  EXPECT_LE(r.analysis.min_moon_distance, brute + 1e-12);
  EXPECT_NEAR(r.analysis.min_moon_distance, brute, 1e-6);
}

TEST(Sso, BadOptionsThrowNamingTheField) {
  SsoOptions o;
  o.theta_s0 = 1.0;
  try {
    GenerateSso(o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("theta_s0 = 1"), std::string::npos) << e.what();
  }
}

TEST(Sso, OnePeriodDoesNotExistAndSaysSo) {
  // One synodic period would need two revolutions of 3.396 TU, below the family's minimum
  // 3.518 (REFERENCE.md): a numerical failure with a message, not a throw.
  SsoOptions o;
  o.synodic_periods = 1;
  const SsoResult r = GenerateSso(o);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("no natural L2 vertical Lyapunov orbit"), std::string::npos)
      << r.message;
}

}  // namespace
}  // namespace sailtraj
