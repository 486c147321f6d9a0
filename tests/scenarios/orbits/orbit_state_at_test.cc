// Tests of OrbitStateAt (scenarios/orbit_io.h) on the natural target orbit: states between
// table entries, any number of periods away and at negative times, against a direct
// propagation from the northern tip.
#include <gtest/gtest.h>

#include <random>

#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/natural_orbit_fixture.h"

namespace sailtraj {
namespace {

using testing::kNaturalRevolutionPeriod;
using testing::NaturalTargetOrbit;
using testing::NaturalTipState;

TEST(OrbitStateAt, MatchesDirectPropagationAnywhereOnTheOrbit) {
  const OrbitTable o = NaturalTargetOrbit();
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    const double t = u(rng) * o.period;
    const OrbitStateResult r = OrbitStateAt(o, t, opt);
    ASSERT_TRUE(r.ok()) << ToString(r.status);
    EXPECT_GE(r.t_mod, 0.0);
    EXPECT_LT(r.t_mod, o.period);
    EXPECT_NEAR(std::remainder(r.t_mod - t, o.period), 0.0, 1e-12);
    // Propagated from the tabulated state at or before t_mod, never from a later one.
    EXPECT_LE(o.t[r.propagated_from], r.t_mod);
    EXPECT_GT(o.t[r.propagated_from + 1], r.t_mod);
    // Reference: one propagation from the tip over t mod one revolution. Both sides carry
    // the tip's closure error (4e-13) amplified by at most one revolution (~1e3), plus
    // tolerances of 1e-13: 1e-9 is a safe bound.
    const double tau = std::fmod(r.t_mod, kNaturalRevolutionPeriod);
    const SailTrajectory ref =
        PropagateSail(o.model, SailOffSteering(), 0.0, NaturalTipState(), tau, {}, opt);
    ASSERT_EQ(ref.status, PropagationStatus::kReachedFinalTime);
    EXPECT_LT((r.x - ref.x.back()).cwiseAbs().maxCoeff(), 1e-9) << "t = " << t;
  }
}

TEST(OrbitStateAt, TabulatedTimesReturnTheTableExactly) {
  const OrbitTable o = NaturalTargetOrbit();
  for (size_t i : {size_t(0), size_t(17), size_t(300), o.t.size() - 2}) {
    const OrbitStateResult r = OrbitStateAt(o, o.t[i] + 2 * o.period);
    ASSERT_TRUE(r.ok()) << i << " " << ToString(r.status) << " dt = " << r.t_mod - o.t[i];
    // t[i] + 2 T - 2 T may differ from t[i] in the last bit; then one tiny step is taken.
    EXPECT_LT((r.x - o.x[i]).cwiseAbs().maxCoeff(), 1e-12) << i;
  }
  const OrbitStateResult end = OrbitStateAt(o, o.period);  // the period wraps to t = 0
  ASSERT_TRUE(end.ok());
  EXPECT_EQ(end.t_mod, 0.0);
  EXPECT_EQ(end.x, o.x[0]);
}

TEST(OrbitStateAt, NonFiniteTimeIsAStatusNotAThrow) {
  const OrbitTable o = NaturalTargetOrbit();
  EXPECT_FALSE(OrbitStateAt(o, std::nan("")).ok());
}

}  // namespace
}  // namespace sailtraj
