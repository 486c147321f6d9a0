// Tests of scenarios/polesitter/pole_sitter_design.h: the continuation in d_max reaches Table 2's
// d_max = 0.014 AU row of Ceriotti & McInnes (2011) from the flat orbit at 0.012 AU, its optimum
// passes CheckPoleSitter through a file round trip, and a tampered copy fails the checks that
// should catch it.
#include "sailtraj/scenarios/polesitter/pole_sitter_design.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "sailtraj/scenarios/polesitter/pole_sitter_checks.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

namespace sailtraj {
namespace {

TEST(PoleSitterDesign, RejectsInvalidOptions) {
  PoleSitterDesignOptions o;
  o.d_step = 0.0;
  EXPECT_THROW(DesignPoleSitter(o), std::invalid_argument);
  o = PoleSitterDesignOptions();
  o.refine_segments = {20};  // not finer than the first mesh
  EXPECT_THROW(DesignPoleSitter(o), std::invalid_argument);
  o = PoleSitterDesignOptions();
  o.problem.segments = 1;
  EXPECT_THROW(DesignPoleSitter(o), std::invalid_argument);
}

bool Passed(const PoleSitterVerifyReport& r, const std::string& name) {
  for (const PoleSitterCheck& c : r.checks)
    if (c.name == name) return c.pass;
  ADD_FAILURE() << "no check " << name;
  return false;
}

TEST(PoleSitterDesign, ReachesTable2RowByContinuationAndVerifies) {
  PoleSitterDesignOptions o;
  o.problem.beta0 = 0.05;
  o.problem.d_max = 0.014;
  int seen = 0;
  const PoleSitterDesign design = DesignPoleSitter(o, [&](const PoleSitterDesignStep& s) {
    ++seen;
    std::printf("%s\n", s.ToString().c_str());
  });
  ASSERT_TRUE(design.ok()) << design.message;
  // 0.012 (the flat start) and 0.014.
  ASSERT_EQ(design.steps.size(), 2u);
  EXPECT_EQ(seen, 2);
  EXPECT_DOUBLE_EQ(design.steps[0].d_max, 0.012);
  EXPECT_DOUBLE_EQ(design.steps[1].d_max, 0.014);
  // Each step's optimum is at least as heavy as the tighter bound's (a looser problem).
  EXPECT_GT(design.steps[1].final_mass_kg, design.steps[0].final_mass_kg);
  const PoleSitterResult& r = design.result;
  // Table 2, d_max = 0.014: min d 0.013107 AU, m_f 892.81 kg, peak 130 mN, printed to 0.01 kg
  // and 1 mN; the bound is active (the interior point ends within 1e-7 AU of it).
  EXPECT_NEAR(r.max_d, 0.014, 1e-7);
  EXPECT_NEAR(r.min_d, 0.013107, 2e-5);
  EXPECT_NEAR(r.peak_thrust_mN, 130.0, 1.5);

  PoleSitterSolution sol;
  sol.problem = o.problem;
  sol.result = r;
  sol.steps = design.steps;
  const PoleSitterSolution back =
      PoleSitterFromJson(nlohmann::json::parse(PoleSitterToText(sol)), "mem");
  const PoleSitterVerifyReport rep = CheckPoleSitter(back);
  for (const PoleSitterCheck& c : rep.checks)
    std::printf("  %-20s %.6g %s %.6g %s\n", c.name.c_str(), c.value, c.relation.c_str(), c.bound,
                c.pass ? "ok" : "FAIL");
  EXPECT_TRUE(rep.ok()) << rep.message;
  EXPECT_EQ(rep.status, Status::kOk);
  EXPECT_NEAR(rep.figures.norm_mass_final * o.problem.m0_kg, 892.81, 0.02);

  // Tampered: 1 kg more at the last node breaks the dynamics of the last segment and the mass
  // check; a node 0.001 AU off the axis breaks the segment mismatch.
  PoleSitterSolution heavier = back;
  heavier.result.decision[heavier.result.collocation->StateIndex(20) + 6] += 1e-3;
  DescribePoleSitter(heavier.problem, &heavier.result);
  const PoleSitterVerifyReport bad_mass = CheckPoleSitter(heavier);
  EXPECT_FALSE(bad_mass.ok());
  EXPECT_EQ(bad_mass.status, Status::kFailed);
  EXPECT_EQ(bad_mass.message, "failed: " + FailedCheckNames(bad_mass.checks));
  EXPECT_NE(bad_mass.message.find("segment_mass"), std::string::npos) << bad_mass.message;
  EXPECT_FALSE(Passed(bad_mass, "segment_mass"));
  EXPECT_FALSE(Passed(bad_mass, "mass_with_norm"));
  PoleSitterSolution moved = back;
  moved.result.decision[moved.result.collocation->StateIndex(10) + 1] += 1e-3;
  DescribePoleSitter(moved.problem, &moved.result);
  const PoleSitterVerifyReport bad_orbit = CheckPoleSitter(moved);
  EXPECT_FALSE(Passed(bad_orbit, "segment_position"));
  EXPECT_FALSE(bad_orbit.ok());
}

// D161: the flat orbit solved at Table 2's loosest bound directly (d_start = d_max, one solve)
// converges to the row's optimum (904.45 kg, printed to 0.01 kg) at the direct start's
// theta_max_fact 1e-2; at IPOPT's 1e4 it did not (500 iterations, 722 kg).
TEST(PoleSitterDesign, SolvesTheLoosestTable2RowFromTheFlatOrbitDirectly) {
  PoleSitterDesignOptions o;
  o.problem.beta0 = 0.05;
  o.problem.d_max = 0.018;
  o.d_start = 0.018;
  const PoleSitterDesign design = DesignPoleSitter(o);
  ASSERT_TRUE(design.ok()) << design.message;
  ASSERT_EQ(design.steps.size(), 1u);
  EXPECT_NEAR(design.result.final_mass_kg, 904.45, 0.01);
  EXPECT_NEAR(design.result.max_d, 0.018, 1e-7);
  EXPECT_NEAR(design.result.min_d, 0.013184, 2e-5);
}

// D161: from the flat orbit at 0.016 AU the first optimum's last step is regularised; solved
// once more from itself at the same bound it is certified (Table 2: 900.39 kg). Without the
// re-solve, one step, not certified.
TEST(PoleSitterDesign, ReSolvesAnUncertifiedDirectStartUntilCertified) {
  for (bool recertify : {false, true}) {
    PoleSitterDesignOptions o;
    o.problem.beta0 = 0.05;
    o.problem.d_max = 0.016;
    o.d_start = 0.016;
    o.recertify_direct = recertify;
    const PoleSitterDesign design = DesignPoleSitter(o);
    ASSERT_TRUE(design.ok()) << design.message;
    ASSERT_EQ(design.steps.size(), recertify ? 2u : 1u);
    EXPECT_FALSE(design.steps.front().certified);
    EXPECT_EQ(design.steps.back().certified, recertify);
    EXPECT_EQ(design.result.summary.second_order_certified, recertify);
    EXPECT_NEAR(design.result.final_mass_kg, 900.39, 0.01);
  }
}

// D160: a refinement from the previous optimum and its moved multipliers takes fewer IPOPT
// iterations than from the primal point alone (same barrier), to the same optimum: two KKT
// points of one NLP to IPOPT's 1e-8, so the masses agree to ~1e-8 m0 (1e-5 kg at 1000 kg).
TEST(PoleSitterDesign, RefinesFromTheMovedMultipliersInFewerIterations) {
  PoleSitterDesign d[2];
  for (int duals = 0; duals < 2; ++duals) {
    PoleSitterDesignOptions o;
    o.problem.beta0 = 0.05;
    o.problem.d_max = 0.014;
    o.refine_segments = {40};
    o.refine_multipliers = duals;
    d[duals] = DesignPoleSitter(o);
    ASSERT_TRUE(d[duals].ok()) << d[duals].message;
    std::printf("%s: %s\n", duals ? "with multipliers" : "primal only",
                d[duals].steps.back().ToString().c_str());
  }
  EXPECT_EQ(d[1].steps.back().segments, 40);
  EXPECT_LT(d[1].steps.back().iterations, d[0].steps.back().iterations);
  EXPECT_NEAR(d[1].result.final_mass_kg, d[0].result.final_mass_kg, 1e-5);
  EXPECT_EQ(d[1].result.multipliers.constraints.size(), d[1].result.collocation->NumConstraints());
}

TEST(PoleSitterDesign, ResultAndOptionsFollowTheSharedConventions) {
  static_assert(ResultShape<PoleSitterDesign>);
  static_assert(ResultShape<PoleSitterVerifyReport>);
  PoleSitterDesignOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why)) << why;
  o.max_halvings = -1;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "max_halvings -1 must be >= 0");
  EXPECT_EQ(o.Validate(), why);
  const PoleSitterDesign d;
  EXPECT_FALSE(d.ok());
}

}  // namespace
}  // namespace sailtraj
