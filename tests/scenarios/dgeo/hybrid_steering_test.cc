// Tests of scenarios/dgeo/hybrid_steering.h: the optimum against a brute-force search over the
// sail's pitch and yaw (Eq. 3.18 with n.r_s >= 0), the stationarity condition of Eq. 3.26 at an
// interior optimum, the warm start against the global scan, and the limits.
#include "sailtraj/scenarios/dgeo/hybrid_steering.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sailtraj/lib/displaced_geo.h"

namespace sailtraj {
namespace {

const double kAz35 = TypeIDisplacedGeoAccelerationKmS2(35.0);

// min |a_SEP| over a (pitch, yaw) grid with n.r_s >= 0: 0.05 deg in pitch over [0, 180],
// 1 deg in yaw over [-180, 180].
double BruteForce(double psi, double g, double a_z) {
  double best = std::abs(a_z);  // edge-on
  for (int i = 0; i <= 3600; ++i) {
    const double alpha = i * 0.05 * kDegToRad;
    for (int j = -180; j <= 180; ++j) {
      const double delta = j * kDegToRad;
      const Vec3d n = SailNormalFromAngles(alpha, delta);
      if (n.dot(SunSailDirection(psi)) < 0) continue;
      best = std::min(best, HybridSepAccelerationNorm(alpha, delta, psi, g, a_z));
    }
  }
  return best;
}

TEST(HybridSteering, NoAttitudeBeatsTheOptimum) {
  // Seasons, both sides, and lightness numbers from below to above the need (beta 0.2 at 1 AU
  // gives 1.19 mm/s^2, six times the 35 km orbit's 0.186 mm/s^2).
  for (double psi_deg : {23.5, 10.0, 0.0, -12.0, -23.5})
    for (double side : {1.0, -1.0})
      for (double beta : {0.01, 0.05, 0.2}) {
        const double psi = psi_deg * kDegToRad, g = beta * kSunGravityAt1AuKmS2;
        const HybridSteering s = OptimalHybridSteering(psi, g, side * kAz35);
        const double brute = BruteForce(psi, g, side * kAz35);
        // The optimum is no worse than any grid attitude, and the grid comes within its
        // resolution: half a 0.05 deg pitch step moves the sail's acceleration (of size g)
        // by at most 2 g x 4.4e-4 rad, so 1.3e-3 g.
        EXPECT_LE(s.a_sep, brute * (1 + 1e-12)) << psi_deg << " " << side << " " << beta;
        EXPECT_GE(s.a_sep, brute - 1.3e-3 * g) << psi_deg << " " << side << " " << beta;
        EXPECT_GE(std::sin(s.alpha_s + psi), -1e-15);  // never facing away from the Sun
        EXPECT_NEAR(s.a_sep_vec.y(), 0.0, 1e-20);      // yaw 0 leaves no y_E component
        EXPECT_NEAR(s.a_sep, s.a_sep_vec.norm(), 1e-20);
      }
}

TEST(HybridSteering, InteriorOptimumSatisfiesEquation26) {
  // Eq. 3.26: sin(a + psi) - (c2/c1) cos a / sin(a + psi) + (c2 / 2c1) sin a / cos(a + psi) = 0.
  const double c2 = kAz35;
  for (double psi_deg : {23.5, 15.0, 5.0})
    for (double beta : {0.01, 0.05, 0.1}) {
      const double psi = psi_deg * kDegToRad, c1 = beta * kSunGravityAt1AuKmS2;
      const double a = OptimalHybridSteering(psi, c1, c2).alpha_s;
      ASSERT_GT(std::sin(a + psi), 0.05) << "not interior";
      const double eq = std::sin(a + psi) - (c2 / c1) * std::cos(a) / std::sin(a + psi) +
                        (c2 / (2 * c1)) * std::sin(a) / std::cos(a + psi);
      EXPECT_NEAR(eq, 0.0, 1e-10) << psi_deg << " " << beta;
    }
}

TEST(HybridSteering, WarmStartAgreesWithTheScan) {
  // Along a season, Newton from the previous instant's pitch lands where the scan does.
  const double obl = kThesisObliquityDeg * kDegToRad, g = 0.05 * kSunGravityAt1AuKmS2;
  double warm = OptimalHybridSteering(obl, g, kAz35).alpha_s;
  int warm_hits = 0;
  for (int day = 1; day < 90; ++day) {
    const double psi = SeasonalSunElevation(2 * M_PI * day / 365.25, obl);
    const HybridSteering cold = OptimalHybridSteering(psi, g, kAz35);
    const HybridSteering hot = OptimalHybridSteering(psi, g, kAz35, &warm);
    warm_hits += hot.warm;
    EXPECT_NEAR(hot.alpha_s, cold.alpha_s, 1e-9) << day;
    EXPECT_NEAR(hot.a_sep, cold.a_sep, 1e-16) << day;
    warm = hot.alpha_s;
  }
  EXPECT_GT(warm_hits, 80);
}

TEST(HybridSteering, Limits) {
  // No sail: the SEP supplies the whole acceleration.
  EXPECT_DOUBLE_EQ(OptimalHybridSteering(0.3, 0.0, kAz35).a_sep, kAz35);
  // Edge-on is always allowed, so |a_SEP| never exceeds |a_z|; in winter (psi > 0) the sail
  // pushes north nearly face-on and takes more than half of the load at beta0 = 0.05.
  for (double psi : {0.41, -0.41})
    EXPECT_LE(OptimalHybridSteering(psi, 0.05 * kSunGravityAt1AuKmS2, kAz35).a_sep, kAz35);
  EXPECT_LT(OptimalHybridSteering(0.41, 0.05 * kSunGravityAt1AuKmS2, kAz35).a_sep, 0.5 * kAz35);
  // Mirror symmetry: the south orbit in summer is the north orbit in winter.
  const HybridSteering n = OptimalHybridSteering(0.3, 0.05 * kSunGravityAt1AuKmS2, kAz35);
  const HybridSteering s = OptimalHybridSteering(-0.3, 0.05 * kSunGravityAt1AuKmS2, -kAz35);
  EXPECT_NEAR(n.a_sep, s.a_sep, 1e-18);
  EXPECT_NEAR(s.alpha_s, M_PI - n.alpha_s, 1e-9);
}

}  // namespace
}  // namespace sailtraj
