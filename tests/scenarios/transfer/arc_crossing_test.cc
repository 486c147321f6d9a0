// OutboundCrossing, the trim's search for the outbound GEO crossing (D97), on ballistic arcs
// near a Keplerian perigee, against a brute-force scan of the arc's dense output: a crossing
// between recorded points, a whole dip below the radius inside one integrator step (the case
// the search missed before D97), a backward arc, and an arc that never gets inside.
#include "sailtraj/scenarios/transfer/arc_crossing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {
namespace {

constexpr double kMu = kMuEarthMoon;
const double kR = KmToDu(kGeoRadiusKm);

// The synodic state on an Earth conic of perigee radius rp and apogee 10 R at the point of
// radius r before (inbound) or after (outbound) perigee (two-body GM 1 - mu; the frames
// coincide at t = 0, so the synodic velocity is the inertial one less omega x r).
State6d NearPerigee(double rp, double r, bool outbound) {
  const double gm = 1.0 - kMu, ra = 10.0 * kR;
  const double e = (ra - rp) / (ra + rp), p = rp * (1.0 + e);
  const double nu = (outbound ? 1.0 : -1.0) * std::acos((p / r - 1.0) / e);
  const double vr = std::sqrt(gm / p) * e * std::sin(nu);
  const double vt = std::sqrt(gm / p) * (1.0 + e * std::cos(nu));
  State6d x;
  x << -kMu + r, 0, 0, vr, vt - r, 0;
  return x;
}

SailTrajectory Ballistic(const State6d& x0, double tf) {
  SailModel m;  // a0 = 0
  PropagatorOptions po;
  po.rtol = po.atol = 1e-12;  // as the trim propagates
  return PropagateSail(m, SailOffSteering(), 0.0, x0, tf, {}, po);
}

double Radius(const State6d& x) { return EarthDistance<double>(kMu, x.head<3>()); }
double RadialRate(const State6d& x) { return (x(0) + kMu) * x(3) + x(1) * x(4) + x(2) * x(5); }

// The outbound crossings of kR found by sampling every step's dense output at n points.
std::vector<double> BruteForceOutbound(const SailTrajectory& tr, int n = 20000) {
  std::vector<double> out;
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    double t_prev = tr.t[k], f_prev = Radius(tr.x[k]) - kR;
    for (int i = 1; i <= n; ++i) {
      const double t = tr.t[k] + (tr.t[k + 1] - tr.t[k]) * i / n;
      const double f = Radius(tr.dense[k].Evaluate(t).head<6>()) - kR;
      const bool forward_up =
          tr.t[k + 1] > tr.t[k] ? (f_prev <= 0 && f > 0) : (f_prev > 0 && f <= 0);
      if (forward_up) out.push_back(0.5 * (t + t_prev));
      t_prev = t, f_prev = f;
    }
  }
  return out;
}

void ExpectOutboundAt(const SailTrajectory& tr, double tc) {
  ASSERT_TRUE(std::isfinite(tc));
  int k = 0;
  while (k + 1 < static_cast<int>(tr.t.size()) && !((tr.t[k] - tc) * (tr.t[k + 1] - tc) <= 0)) ++k;
  const State6d x = tr.dense[k].Evaluate(tc).head<6>();
  EXPECT_NEAR(Radius(x), kR, 1e-12);
  EXPECT_GT(RadialRate(x), 0.0);
}

TEST(ArcCrossing, AShallowDipInsideOneStepIsFound) {
  // 0.1 km above GEO, inbound, to a perigee 5 km below it: the dip lasts about 8 minutes.
  const SailTrajectory tr = Ballistic(NearPerigee(kR - KmToDu(5.0), kR + KmToDu(0.1), false), 0.2);
  // The case of D97: every recorded point lies outside the radius.
  for (const State6d& x : tr.x) ASSERT_GT(Radius(x), kR);
  const std::vector<double> brute = BruteForceOutbound(tr);
  ASSERT_EQ(brute.size(), 1u);
  const double tc = OutboundCrossing(tr, kMu, kR);
  ExpectOutboundAt(tr, tc);
  EXPECT_NEAR(tc, brute[0], 1e-6);  // a sampling interval of the brute force
}

TEST(ArcCrossing, ACrossingBetweenRecordedPointsAndABackwardArc) {
  // 500 km inside GEO on the way out: the crossing comes within minutes.
  const State6d up = NearPerigee(kR - KmToDu(3000.0), kR - KmToDu(500.0), true);
  const SailTrajectory fwd = Ballistic(up, 0.2);
  const std::vector<double> brute = BruteForceOutbound(fwd);
  ASSERT_EQ(brute.size(), 1u);
  const double tc = OutboundCrossing(fwd, kMu, kR);
  ExpectOutboundAt(fwd, tc);
  EXPECT_NEAR(tc, brute[0], 1e-6);
  // 500 km outside, outbound, searched backward: the crossing it came through.
  const State6d above = NearPerigee(kR - KmToDu(3000.0), kR + KmToDu(500.0), true);
  const SailTrajectory back = Ballistic(above, -0.2);
  const std::vector<double> brute_back = BruteForceOutbound(back);
  ASSERT_EQ(brute_back.size(), 1u);
  const double tb = OutboundCrossing(back, kMu, kR);
  ExpectOutboundAt(back, tb);
  EXPECT_LT(tb, 0.0);
  EXPECT_NEAR(tb, brute_back[0], 1e-6);
}

TEST(ArcCrossing, AnArcThatStaysOutsideHasNone) {
  // Perigee 5 km above GEO.
  const SailTrajectory tr = Ballistic(NearPerigee(kR + KmToDu(5.0), kR + KmToDu(5.1), false), 0.2);
  EXPECT_TRUE(BruteForceOutbound(tr).empty());
  EXPECT_TRUE(std::isnan(OutboundCrossing(tr, kMu, kR)));
}

}  // namespace
}  // namespace sailtraj
