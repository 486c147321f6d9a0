// Tests of scenarios/dgeo/dgeo_transfer.h, the GEO to displaced-GEO transfer of the thesis's
// Sec. 4.2, through the optimiser of issue 34 (exact Hessians, mesh refinement). Checked
// against things the optimiser does not know: the impulsive plane change V_GEO phi_f (a lower
// bound of any low-thrust transfer), a re-propagation of the whole transfer with DOP853, the
// thrust limit, the bang-off-bang structure of a minimum-propellant optimum, and the thesis's
// Table 4.1 (75 km: 186.8 g with m0 = 1020 kg).
#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

// A coarser refinement than the default (objective settled to 1e-4, switches resolved to 1e-2
// of tf) keeps the test at ~10 s; the default's figures are in docs/dgeo.md.
DgeoTransferOptions Quick(double h_km) {
  DgeoTransferOptions o;
  o.h_km = h_km;
  o.refine.objective_tolerance = 1e-4;
  o.refine.min_switch_fraction = 1e-2;
  return o;
}

TEST(DgeoTransfer, SeventyFiveKilometresOfTable41) {
  DgeoTransferOptions o = Quick(75);
  o.m0_kg = 1020;  // the thesis's m0 for 75 km
  const DgeoTransferResult r = DesignDgeoTransfer(o);
  ASSERT_TRUE(r.ok()) << r.message;
  std::printf(
      "75 km: %.3f g (impulsive %.3f g), tf %.4f d, %d segments, %zu meshes, %d it, "
      "%.1f s\n",
      r.propellant_g, r.impulsive_bound_g, r.tf_days, r.segments, r.meshes.size(), r.iterations,
      r.wall_s);
  // Above the impulsive bound (V_GEO phi_f = 5.47 m/s: 177.7 g), and within 1 % of the
  // thesis's 186.8 g (PSOPT's optimum on its own mesh; this one settles to 1e-4 here).
  EXPECT_GT(r.propellant_g, r.impulsive_bound_g);
  EXPECT_NEAR(r.impulsive_bound_g,
              1020 * (1 - std::exp(-3074.66 * std::asin(75 / 42164.1696) / (3200 * 9.80665))) * 1e3,
              0.05);
  EXPECT_NEAR(r.propellant_g, 186.8, 0.01 * 186.8);
  // Verified: every segment re-propagates to 1e-9 (the refiner's criterion) and the whole
  // transfer, propagated from GEO with the optimal control, ends on the displaced GEO within
  // 1 m and 1 mm/s (a 0.9-day propagation of the 1e-9 per-segment errors).
  EXPECT_LE(r.max_segment_error, 1e-9);
  EXPECT_LT(r.end_position_error_km, 1e-3);
  EXPECT_LT(r.end_velocity_error_m_s, 1e-3);
  // The thrust limit holds at every node, and is reached: bang-off-bang, two burns (four
  // switches) each side of a node of the orbit, in segments of at most 1e-2 of tf.
  EXPECT_LE(r.max_thrust_n, 0.2 * (1 + 1e-8));
  EXPECT_GT(r.max_thrust_n, 0.2 * (1 - 1e-6));
  ASSERT_EQ(r.switch_days.size(), 4u);
  for (double len : r.switch_segment_days) EXPECT_LE(len, 1e-2 * r.tf_days * (1 + 1e-12));
  int on = 0, off = 0;
  for (double t : r.thrust_n) {
    if (t > 0.198) ++on;
    if (t < 0.002) ++off;
  }
  EXPECT_GT(on + off, static_cast<int>(0.9 * r.thrust_n.size()));  // few nodes in between
  // A certified minimum: converged to IPOPT's tolerance, no inertia correction at the end.
  EXPECT_TRUE(r.second_order_certified);
  EXPECT_LE(r.kkt_error, 1e-8);
  // The mass: m0 less the propellant.
  EXPECT_NEAR(r.mass_kg.front() - r.mass_kg.back(), r.propellant_g * 1e-3, 1e-12);
}

TEST(DgeoTransfer, SeasonalNorthToSouthIsNearlyFree) {
  // Table 4.2's first row (Delta d = 0, 150 km, m0 436 kg): 0.66 g. The displaced GEO's state is
  // nearly that of a Keplerian orbit inclined by phi_f at its apex (Eq. 4.22), which coasts to
  // the south displaced GEO in half a sidereal day: a few tenths of a gram correct the rest.
  DgeoTransferOptions o = Quick(150);
  o.kind = DgeoTransferKind::kNorthToSouth;
  o.m0_kg = 436;
  const DgeoTransferResult r = DesignDgeoTransfer(o);
  ASSERT_TRUE(r.ok()) << r.message;
  std::printf("north-to-south 150 km: %.3f g, tf %.4f d, %d segments, %.1f s\n", r.propellant_g,
              r.tf_days, r.segments, r.wall_s);
  EXPECT_GT(r.propellant_g, 0.0);
  EXPECT_LT(r.propellant_g, 0.66);  // no worse than the thesis's PSOPT optimum
  // The longitude is kept (Eq. 4.20): theta_f = omega tf, here half a sidereal day.
  EXPECT_NEAR(r.thetaf_deg, 180.0, 1.0);
  EXPECT_NEAR(r.thetaf_deg * kDegToRad, r.tf_days * kSecondsPerDay * 7.292115e-5, 1e-6);
  EXPECT_LE(r.max_segment_error, 1e-9);
  EXPECT_LT(r.end_position_error_km, 1e-3);
  EXPECT_TRUE(r.second_order_certified);
  EXPECT_TRUE(std::isnan(r.impulsive_bound_g));  // defined for GEO to displaced GEO only
  EXPECT_NEAR(r.phi_deg.front(), std::asin(150 / 42164.1696) * kRadToDeg, 1e-12);
  EXPECT_NEAR(r.phi_deg.back(), -std::asin(150 / 42164.1696) * kRadToDeg, 1e-9);
}

TEST(DgeoTransfer, BadOptionsNameTheField) {
  DgeoTransferOptions o;
  o.h_km = -10;
  EXPECT_NE(DesignDgeoTransfer(o).message.find("h_km: value -10"), std::string::npos);
  o = DgeoTransferOptions();
  o.keep_out_km = 200;  // more than h: neither end satisfies it
  EXPECT_NE(DesignDgeoTransfer(o).message.find("keep_out_km: value 200"), std::string::npos);
  o = DgeoTransferOptions();
  o.guess_days = 20;
  const DgeoTransferResult r = DesignDgeoTransfer(o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("guess_days"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace sailtraj
