// Tests of scenarios/polesitter/pole_sitter_optimizer.h: the direct method of Ceriotti & McInnes
// (2011), Sec. II.B-C, on the GL7 transcription with IPOPT, from the inverse-method guess, and
// its independent check by DOP853. The tables of the paper (the continuation, the meshes) are
// measured by bench/pole_sitter_tables.py, not here.
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sailtraj {
namespace {

PoleSitterResult Solve(PoleSitterOptions o) {
  const PoleSitterResult r = OptimizePoleSitter(o);
  std::printf("beta0 %.2f d_max %.3f %s: %s\n", o.beta0, o.d_max,
              o.guess == PoleSitterGuessShape::kFlat ? "flat" : "tilted", r.ToString().c_str());
  if (!r.summary.converged) std::printf("%s\n", r.summary.ToString().c_str());
  return r;
}

TEST(PoleSitterOptimizer, RejectsInvalidOptions) {
  PoleSitterOptions o;
  o.segments = 1;
  EXPECT_THROW(OptimizePoleSitter(o), std::invalid_argument);
  o = PoleSitterOptions();
  o.d_max = 0.001;  // below d_min
  EXPECT_THROW(OptimizePoleSitter(o), std::invalid_argument);
}

// Table 2's nearly flat row: beta0 = 0.05, d_max = 0.012 AU, paper m_f = 878.01 kg. The flat
// orbit at 0.012 AU is feasible and the inverse method gives it 878.005 kg (D76); the optimum
// may only be as good or better.
TEST(PoleSitterOptimizer, NearlyFlatTable2RowConvergesAndVerifies) {
  PoleSitterOptions o;
  o.beta0 = 0.05;
  o.d_max = 0.012;
  o.segments = 20;
  const PoleSitterResult r = Solve(o);
  ASSERT_TRUE(r.summary.converged) << r.summary.ToString();
  EXPECT_LE(r.summary.constraint_violation, 1e-9);
  EXPECT_LE(r.max_d, 0.012 + 1e-9);
  EXPECT_GT(r.min_d, 0.0);

  const PoleSitterVerification v = VerifyPoleSitter(r);
  std::printf("%s\n", v.ToString().c_str());
  ASSERT_TRUE(v.propagated);
  // Restarted at every node, DOP853 at 1e-12 reproduces the order-12 segments (measured 5e-16
  // AU, 9e-16 m0), and over the whole year from x(0) to 2e-10 AU.
  EXPECT_LT(v.max_segment_position, 1e-9);
  EXPECT_LT(v.max_segment_mass, 1e-9);
  EXPECT_LT(v.open_loop_position, 1e-7);
  EXPECT_LT(v.max_unit_error, 1e-9);
  EXPECT_GE(v.min_cone_deg, 0.0);
  EXPECT_LE(v.max_cone_deg, 90.0);
  // The axis and d_max hold at the nodes only: between them the propagated path leaves the axis
  // by up to 4.2e-6 AU (630 km, 0.035 % of d) at 20 segments (D83).
  EXPECT_LT(v.max_axis_error, 1e-5);
  EXPECT_LE(v.max_d, 0.012 + 1e-5);

  // The mass. With the thrust as magnitude s and direction (D85) the transcription burns
  // exactly -|T| / v_e between the nodes too, so its m(tf) is the re-propagated one up to the
  // segments' mismatch (1e-15 m0 each). The physical mass beats the inverse method's guess
  // (whose Euler mass is 0.003 kg low, D78) and matches Table 2's 878.01 kg (printed to
  // 0.01 kg).
  const double physical_kg = v.norm_mass_final * o.m0_kg;
  EXPECT_NEAR(r.final_mass_kg, physical_kg, 1e-4);
  EXPECT_GE(physical_kg, r.guess_final_mass_kg - 0.003);
  EXPECT_NEAR(physical_kg, 878.01, 0.01);
  // Table 2's peak thrust, 133 mN (printed to 1 mN).
  EXPECT_NEAR(r.peak_thrust_mN, 133.0, 1.5);
}

}  // namespace
}  // namespace sailtraj
