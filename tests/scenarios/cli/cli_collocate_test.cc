// Tests of the collocate scenario (scenarios/ivp_collocation.h) and of `sailtraj collocate`:
// the must-show vertical Lyapunov period against an independent DOP853 propagation, the
// solution file, exit codes and messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/analysis/ivp_collocation.h"
#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

using cli_test::CliRun;
using cli_test::Sailtraj;

std::string TempPath(const std::string& name) {
  return cli_test::TempPath("sailtraj_cli_collocate", name);
}

// REFERENCE.md: L2 vertical Lyapunov orbit with vz0 = 0.10.
const char kStateFlag[] = "1.153069440014226,0,0,0,-0.005976575784901,0.10";
const State6d kX0 = (State6d() << 1.153069440014226, 0, 0, 0, -0.005976575784901, 0.10).finished();
constexpr double kPeriod = 3.532526939851;

State6d Reference(const SailModel& m, const SteeringLaw& law, double tf) {
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  return PropagateSail(m, law, 0.0, kX0, tf, {}, o).x.back();
}

TEST(IvpCollocation, LyapunovPeriodLibrary) {
  IvpCollocationOptions o;
  o.x0 = kX0;
  o.tf = kPeriod;
  o.segments = 40;
  const IvpCollocationResult r = CollocateIvp(o);
  static_assert(ResultShape<IvpCollocationResult>);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.wall_s, 0.0);
  SailOffSteering off;
  // Must-show: 1e-8 after one period. With the library's default tolerance 1e-10 the
  // measured error is 5.8e-9: the defect residual 4e-11 amplified ~1e3 by the orbit's
  // instability, not the discretisation error (~1e-13 here).
  EXPECT_LT((r.FinalState() - Reference(o.model, off, kPeriod)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LE(r.solution.summary.iterations, 3);
  EXPECT_TRUE(r.solution.summary.ok());
}

TEST(IvpCollocation, SailArcWithRefinement) {
  IvpCollocationOptions o;
  o.x0 = kX0;
  o.tf = 2.0;
  o.model.a0 = 0.1;
  o.model.theta_s0 = 0.5;
  o.steering = "cone-clock:35.26,90";
  o.segments = 30;
  o.refine = 1;
  o.solver.constraint_tolerance = 1e-12;
  const IvpCollocationResult r = CollocateIvp(o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.solves.size(), 2u);
  ConeClockSteering law(35.26 * kDegToRad, 90 * kDegToRad);
  // Tolerance 1e-12 on the defects, 2 TU of a milder arc: ~1e-10 in the final state.
  EXPECT_LT((r.FinalState() - Reference(o.model, law, o.tf)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(CliCollocate, LyapunovPeriodWritesSolution) {
  const std::string path = TempPath("lyapunov.json");
  std::filesystem::remove(path);
  const CliRun r = Sailtraj(std::string("collocate --state ") + kStateFlag +
                            " --t0 0 --tf 3.532526939851 --segments 40 --out " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("converged"), std::string::npos) << r.output;
  const Solution s = ReadSolutionFile(path);
  ASSERT_EQ(s.phases.size(), 1u);
  EXPECT_EQ(s.phases[0].t.size(), 41u);
  EXPECT_FALSE(s.phases[0].sail_on());
  EXPECT_TRUE(s.summary.ok());
  EXPECT_LE(s.summary.max_constraint, 1e-12);  // the CLI's default tolerance
  SailOffSteering off;
  // Must-show 1e-8; measured 1e-12 with the CLI's tolerance 1e-12 (2 iterations).
  EXPECT_LT((s.phases[0].x.back() - Reference(SailModel(), off, kPeriod)).cwiseAbs().maxCoeff(),
            1e-10);
  std::filesystem::remove(path);
}

TEST(CliCollocate, VerboseRefineAndSail) {
  const std::string path = TempPath("sail.json");
  const CliRun r = Sailtraj(std::string("collocate --state ") + kStateFlag +
                            " --t0 0 --tf 2 --a0 0.1 --theta-s0 0.5 --steering cone-clock:35.26,90"
                            " --segments 30 --refine 1 --verbose --out " +
                            path);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("solve after refinement 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("iter"), std::string::npos) << r.output;  // the per-iteration table
  const Solution s = ReadSolutionFile(path);
  EXPECT_TRUE(s.phases[0].sail_on());
  EXPECT_EQ(s.model.a0, 0.1);
  std::filesystem::remove(path);
}

TEST(CliCollocate, BadInputExitsTwoNamingTheFlag) {
  const std::string path = TempPath("bad.json");
  std::filesystem::remove(path);
  const std::string base = std::string("--state ") + kStateFlag + " --t0 0 --tf 1 --out " + path;
  struct Case {
    std::string args, needle;
  } cases[] = {
      {base + " --segments 0", "collocate.segments: value 0 is outside [1, 100000]"},
      {base + " --segments 2.5", "collocate.segments: expected an integer, got 2.5"},
      {base + " --segments 10 --refine -1", "collocate.refine: value -1 is outside [0, 100]"},
      {base + " --segments 10 --tolerance 0", "collocate.tolerance: value 0 is outside (0, 1)"},
      {std::string("--state ") + kStateFlag + " --t0 x --tf 1 --segments 4 --out " + path,
       "t0: expected a number, got \"x\""},
      {base + " --segments 10 --steering losl", "--steering"},
      {base + " --segments 10 --steering cone-clock:35", "--steering"},
      {base + " --segments 10 --a0 -0.1", "a0: value -0.1 is outside [0, 10] DU/TU^2"},
      {base + " --segments 10 --tf -1", "--tf"},
      {"--state 1,2,3 --t0 0 --tf 1 --segments 4 --out " + path, "--state"},
      {base + " --segments 10 --linear-solver lapack",
       "collocate.linear_solver: value \"lapack\" is not one of umfpack, cholmod, spqr, "
       "envelope, dense"},
  };
  for (const Case& c : cases) {
    const CliRun r = Sailtraj("collocate " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(path)) << c.args;
  }
}

TEST(CliCollocate, NoConvergenceExitsOneWithoutFile) {
  const std::string path = TempPath("fail.json");
  std::filesystem::remove(path);
  // A tolerance below rounding (defects are O(1e-16) at best) cannot be met.
  const CliRun r = Sailtraj(std::string("collocate --state ") + kStateFlag +
                            " --t0 0 --tf 3 --segments 10 --tolerance 1e-25 --out " + path);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("no solution written"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace sailtraj
