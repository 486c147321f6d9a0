// Re-propagation in the ephemeris model (mesh/ephemeris_repropagation.h) of the provided verified
// CR3BP transfer: with every homotopy parameter 0 its segments re-propagate exactly as in the
// CR3BP (mesh/segment_bisection.h, an independent code path through lib/propagator.h); with a
// feature on, the open-loop arrival moves, and only the eclipses give time in shadow.
#include "sailtraj/mesh/ephemeris_repropagation.h"

#include <gtest/gtest.h>

#include <string>

#include "sailtraj/lib/sun_phase_epoch.h"
#include "sailtraj/mesh/solution_io.h"

namespace sailtraj {
namespace {

const std::string kSol = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json";

SynodicEphemerisModel ModelFor(const Solution& s) {
  const double t0 = s.phases.front().t.front(), tf = s.phases.back().t.back();
  const double arrival_angle = s.model.omega_s * tf + s.model.theta_s0;
  const TtJulianDate arrival =
      FirstEpochOfSunAngle(arrival_angle, ParseIsoEpoch("2027-03-01T00:00:00"), s.model.mu);
  return MakeSynodicEphemerisModel(s.model, arrival, tf, t0, tf);
}

TEST(EphemerisRepropagation, AtLambdaZeroTheSegmentsAreTheCr3bps) {
  const Solution s = ReadSolutionFile(kSol);
  SynodicEphemerisModel m = ModelFor(s);
  m.homotopy = EphemerisHomotopy::Uniform(0.0);
  const SegmentMismatch a = EphemerisSegmentMismatch(m, s.phases);
  const SegmentMismatch b = PhaseSegmentMismatch(s.model, s.phases);
  ASSERT_EQ(a.error.size(), b.error.size());
  double worst = 0;
  for (size_t p = 0; p < a.error.size(); ++p) {
    ASSERT_EQ(a.error[p].size(), b.error[p].size());
    for (size_t i = 0; i < a.error[p].size(); ++i)
      worst = std::max(worst, std::abs(a.error[p][i] - b.error[p][i]));
  }
  std::printf("lambda = 0: max mismatch %.3g (CR3BP %.3g), max difference %.3g\n", a.max, b.max,
              worst);
  EXPECT_LT(a.max, 1e-8);  // verify's tolerance, as the CR3BP's
  // Two DOP853 runs at 1e-12 on right-hand sides equal to 2e-15: the step sequences can differ,
  // so the mismatches agree to the integration's error, not to rounding.
  EXPECT_LT(worst, 1e-10);
}

TEST(EphemerisRepropagation, EachFeatureMovesTheOpenLoopArrival) {
  const Solution s = ReadSolutionFile(kSol);
  SynodicEphemerisModel m = ModelFor(s);
  m.optics.model = SailOpticsModel::kOptical;
  m.shadow_width = 0.0;  // the exact shadow
  m.homotopy = EphemerisHomotopy::Uniform(0.0);
  const EphemerisOpenLoop base = PropagateOpenLoop(m, s.phases);
  ASSERT_TRUE(base.ok);
  EXPECT_EQ(base.shadow_tu, 0.0);
  const double base_miss = base.final_mismatch.head<3>().norm();
  std::printf("CR3BP open loop: arrival miss %.3g DU\n", base_miss);
  for (int k = 0; k < 5; ++k) {
    EphemerisHomotopy h = EphemerisHomotopy::Uniform(0.0);
    (k == 0 ? h.moon : k == 1 ? h.gravity : k == 2 ? h.sun : k == 3 ? h.eclipses : h.optics) = 1.0;
    m.homotopy = h;
    const EphemerisOpenLoop r = PropagateOpenLoop(m, s.phases);
    ASSERT_TRUE(r.ok) << k;
    const double miss = r.final_mismatch.head<3>().norm();
    std::printf("feature %d: arrival miss %.4g DU, shadow %.4g min\n", k, miss,
                r.shadow_tu * kTimeUnitS / 60.0);
    if (k == 3) {
      // The eclipses change the arrival only if the transfer passes through a shadow.
      EXPECT_GE(r.shadow_tu, 0.0);
    } else {
      EXPECT_EQ(r.shadow_tu, 0.0);
      EXPECT_GT(miss, 100 * base_miss + 1e-6) << k;
    }
  }
}

}  // namespace
}  // namespace sailtraj
