// Tests of scenarios/polesitter/pole_sitter_optimizer.h: the direct method of Ceriotti & McInnes
// (2011), Sec. II.B-C, on the GL7 transcription with IPOPT, from the inverse-method guess, and
// its independent check by DOP853. The measurement runs for docs/DECISIONS.md D79-D84 (Tables 1
// and 2 by continuation, the mesh study, L-BFGS) are DISABLED_ (run them with
// --gtest_also_run_disabled_tests; POLESITTER_PRINT, _EPS, _WALL, _DUMP, _SEGMENTS adjust them).
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sailtraj {
namespace {

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

PoleSitterResult Solve(PoleSitterOptions o) {
  o.print_level = EnvInt("POLESITTER_PRINT", 0);
  if (const char* mu = std::getenv("POLESITTER_MU")) o.initial_barrier = std::atof(mu);
  if (const char* ad = std::getenv("POLESITTER_ADAPTIVE")) o.adaptive_barrier = std::atoi(ad);
  if (o.max_wall_s == 0) o.max_wall_s = EnvInt("POLESITTER_WALL", 0);
  if (const char* e = std::getenv("POLESITTER_EPS")) o.slack_epsilon = std::atof(e);
  const PoleSitterResult r = OptimizePoleSitter(o);
  if (EnvInt("POLESITTER_DUMP", 0))
    for (size_t i = 0; i < r.t.size(); ++i)
      std::printf("  t %.4f m %.6f s %.3e |T| %.3e n %.4f %.4f %.4f r %.9f %.9f %.9f\n", r.t[i],
                  r.x[i](6), r.s[i], r.u[i].tail<3>().norm(), r.u[i](0), r.u[i](1), r.u[i](2),
                  r.x[i](0), r.x[i](1), r.x[i](2));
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

  // The mass. The transcription's m(tf) burns s, linear between the nodes, which exceeds |T| of
  // the linear T in between (convexity; s - |T| <= 3.4e-5 of ~0.02): 0.06 kg of propellant
  // over the year at 20 segments, so it sits below the physical mass (-|T| / v_e re-propagated)
  // by at most 0.1 kg. The physical mass beats the inverse method's guess (whose Euler mass is
  // 0.003 kg low, D78) and matches Table 2's 878.01 kg (printed to 0.01 kg).
  const double physical_kg = v.norm_mass_final * o.m0_kg;
  EXPECT_LE(r.final_mass_kg, physical_kg + 1e-6);
  EXPECT_GT(r.final_mass_kg, physical_kg - 0.1);
  EXPECT_GE(physical_kg, r.guess_final_mass_kg - 0.003);
  EXPECT_NEAR(physical_kg, 878.01, 0.02);
  EXPECT_NEAR(r.final_mass_kg, 878.01, 0.1);
  // Table 2's peak thrust, 133 mN (printed to 1 mN).
  EXPECT_NEAR(r.peak_thrust_mN, 133.0, 1.5);
}

// --- Measurements (docs/DECISIONS.md) -------------------------------------------------------

void Measure(double beta0, double d_max, PoleSitterGuessShape shape, NlpHessian hessian,
             int segments) {
  PoleSitterOptions o;
  o.beta0 = beta0;
  o.d_max = d_max;
  o.guess = shape;
  o.hessian = hessian;
  o.segments = 20;
  o.max_wall_s = 400;
  PoleSitterResult coarse = Solve(o);
  if (segments == 20) {
    if (coarse.summary.converged) std::printf("%s\n", VerifyPoleSitter(coarse).ToString().c_str());
    return;
  }
  if (!coarse.summary.converged) return;
  o.segments = segments;
  o.warm_start = &coarse;
  const PoleSitterResult fine = Solve(o);
  if (fine.summary.converged) std::printf("%s\n", VerifyPoleSitter(fine).ToString().c_str());
}

TEST(PoleSitterOptimizerMeasure, DISABLED_LimitedMemoryNearlyFlat) {
  Measure(0.05, 0.012, PoleSitterGuessShape::kFlat, NlpHessian::kLimitedMemory, 20);
}
// Continuation in d_max from the nearly flat row (whose flat guess is feasible and converges),
// upwards so that every start is feasible, then unconstrained, then in beta0 (D84).
const PoleSitterResult* Step(std::vector<std::unique_ptr<PoleSitterResult>>* chain, double beta0,
                             double d_max, int segments, NlpHessian hessian = NlpHessian::kExact) {
  PoleSitterOptions o;
  o.beta0 = beta0;
  o.d_max = d_max;
  o.segments = segments;
  o.hessian = hessian;
  o.max_wall_s = 400;
  o.warm_start = chain->empty() ? nullptr : chain->back().get();
  auto r = std::make_unique<PoleSitterResult>(Solve(o));
  if (!r->summary.converged) return nullptr;
  const PoleSitterVerification v = VerifyPoleSitter(*r);
  std::printf("%s\n  physical m_f %.3f kg\n", v.ToString().c_str(), v.norm_mass_final * o.m0_kg);
  chain->push_back(std::move(r));
  return chain->back().get();
}

TEST(PoleSitterOptimizerMeasure, DISABLED_Continuation) {
  const int n = EnvInt("POLESITTER_SEGMENTS", 20);
  std::vector<std::unique_ptr<PoleSitterResult>> chain;
  // The paper's "unconstrained" d_max is 0.1 AU.
  for (double d_max : {0.012, 0.014, 0.016, 0.018, 0.1})
    if (!Step(&chain, 0.05, d_max, n)) return;
  const size_t unconstrained = chain.size() - 1;
  Step(&chain, 0.1, 0.1, n);
  chain.resize(unconstrained + 1);
  Step(&chain, 0.0, 0.1, n);
}

TEST(PoleSitterOptimizerMeasure, DISABLED_MeshContinuation) {
  std::vector<std::unique_ptr<PoleSitterResult>> chain;
  for (double d_max : {0.012, 0.014, 0.016})
    if (!Step(&chain, 0.05, d_max, 20)) return;
  for (int n : {60, 120})
    if (!Step(&chain, 0.05, 0.016, n)) return;
}

}  // namespace
}  // namespace sailtraj
