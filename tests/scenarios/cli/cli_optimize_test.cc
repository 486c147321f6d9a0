// End-to-end tests of `sailtraj optimize`: bad input exits 2 naming the flag or the violated
// constraint, before any work and without leaving a file behind. (A run on the provided
// transfer, about 20 s, is python/tests/test_optimize.py's.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/solution_io.h"
#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

const std::string kData = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/";
const std::string kSol = kData + "verify_heo_0125_w1.json";
const std::string kSso = kData + "verify_sso_theta0.json";

// The provided transfer was designed without the rate limit.
std::string NoRateMission(const std::filesystem::path& dir) {
  const std::string path = (dir / "no-rate.json").string();
  std::ofstream(path) << R"({"format": "sailtraj.mission.v1", "name": "no-rate",
                             "path_constraints": {"rate_limit": false}})";
  return path;
}

TEST(CliOptimize, BadObjectiveExitsTwoNamingTheFlag) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_objective");
  const std::string out = (dir / "out.json").string();
  const CliRun r =
      Sailtraj("optimize " + kSol + " --sso " + kSso + " --objective fastest --out " + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output,
                  "optimize.objective: value \"fastest\" is not one of min-time, "
                  "min-apogee"))
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// With the paper's rate limit the provided transfer is infeasible (276 deg/day): exit 2 with
// the row that is violated.
TEST(CliOptimize, InfeasibleStartExitsTwoNamingTheConstraint) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_infeasible");
  const std::string out = (dir / "out.json").string();
  const CliRun r = Sailtraj("optimize " + kSol + " --sso " + kSso + " --out " + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "not feasible")) << r.output;
  EXPECT_TRUE(Has(r.output, "rotation_rate")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// An output path in a folder that does not exist fails before any work (exit 2).
TEST(CliOptimize, UnwritableOutputExitsTwoBeforeWork) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_out");
  const CliRun r = Sailtraj("optimize " + kSol + " --sso " + kSso + " --mission " +
                            NoRateMission(dir) + " --out " + (dir / "no/such/out.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--out")) << r.output;
  EXPECT_FALSE(Has(r.output, "continuation")) << r.output;  // nothing ran
}

// --pair: the flags come together, min-time only, and the two files must be one launch (the
// same departure epoch); each mistake exits 2 naming it, before any work, writing nothing.
TEST(CliOptimize, PairInputErrorsExitTwoNamingTheFlag) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_pair");
  const std::string out = (dir / "out.json").string(), out2 = (dir / "out2.json").string();
  const std::string base =
      "optimize " + kSol + " --sso " + kSso + " --mission " + NoRateMission(dir) + " --out " + out;
  CliRun r = Sailtraj(base + " --pair " + kSol);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--pair: needs --pair-out")) << r.output;
  r = Sailtraj(base + " --pair-out " + out2);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--pair-out: needs --pair")) << r.output;
  r = Sailtraj(base + " --pair " + kSol + " --pair-out " + out2 + " --objective min-apogee");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--objective: 'min-apogee' has no pair form")) << r.output;
  r = Sailtraj(base + " --pair " + (dir / "missing.json").string() + " --pair-out " + out2);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--pair")) << r.output;
  // The same transfer 0.01 TU (1 hour) later is not the same launch.
  sailtraj::Solution shifted = sailtraj::ReadSolutionFile(kSol);
  for (sailtraj::PhaseValues& p : shifted.phases)
    for (double& t : p.t) t += 0.01;
  const std::string later = (dir / "later.json").string();
  std::ofstream(later) << sailtraj::SolutionToText(shifted);
  r = Sailtraj(base + " --pair " + later + " --pair-out " + out2);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "not one launch")) << r.output;
  EXPECT_FALSE(Has(r.output, "min-time alone")) << r.output;  // nothing ran
  for (const std::string& f : {out, out2}) EXPECT_FALSE(std::filesystem::exists(f)) << f;
}

// The contract of a run with the NLP (issue 34 goal 2, D130): either OUT is written and
// verifies, or the exit is 1, OUT is absent and OUT.partial.json holds the continuation's
// verified point. 30 IPOPT iterations do not reach a certified optimum of this transfer, so
// this run takes the partial branch (and checks its file).
TEST(CliOptimize, WithoutAVerifiedOptimumTheVerifiedStartIsPartial) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_partial");
  const std::string out = (dir / "out.json").string();
  const std::string partial = (dir / "out.partial.json").string();
  const std::string mission = NoRateMission(dir);
  const CliRun r = Sailtraj("optimize " + kSol + " --sso " + kSso + " --mission " + mission +
                            " --max-iterations 30 --out " + out);
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.output;
  const std::string written = r.status == 0 ? out : partial;
  EXPECT_TRUE(std::filesystem::exists(written)) << r.output;
  EXPECT_FALSE(std::filesystem::exists(r.status == 0 ? partial : out)) << r.output;
  if (r.status == 1) {
    EXPECT_TRUE(Has(r.output, "no verified optimum")) << r.output;
    EXPECT_TRUE(Has(r.output, "kept as partial")) << r.output;
  }
  // Shorter than the start (53.69 days), and it re-propagates.
  const sailtraj::Solution s = sailtraj::ReadSolutionFile(written);
  EXPECT_EQ(s.design.value("partial", false), r.status == 1) << s.design.dump();
  const double days =
      (s.phases.back().t.back() - s.phases.front().t.front()) * sailtraj::kTimeUnitDays;
  EXPECT_LT(days, 53.0) << r.output;
  const CliRun v = Sailtraj("verify " + written + " --sso " + kSso + " --mission " + mission);
  EXPECT_EQ(v.status, 0) << v.output;
}

// The default path (D133): IPOPT in a moving trust box from the verified start, two meshes
// compared, gives an optimum that is KKT- and second-order certified and verifies (53.69 ->
// 51.50 days, measured; before D133 IPOPT ended "locally infeasible" on this transfer).
TEST(CliOptimize, TheDefaultGivesACertifiedOptimumThatVerifies) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_certified");
  const std::string out = (dir / "out.json").string();
  const std::string mission = NoRateMission(dir);
  // An earlier run's partial file of the same OUT is removed with the optimum written.
  std::ofstream(dir / "out.partial.json") << "{}";
  const CliRun r =
      Sailtraj("optimize " + kSol + " --sso " + kSso + " --mission " + mission + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "mesh 2:")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.partial.json"));
  EXPECT_TRUE(Has(r.output, "an earlier run's partial point")) << r.output;
  const sailtraj::Solution s = sailtraj::ReadSolutionFile(out);
  const auto& o = s.design.at("optimization");
  EXPECT_TRUE(o.at("kkt_certified").get<bool>()) << o.dump();
  EXPECT_TRUE(o.at("second_order_certified").get<bool>()) << o.dump();
  EXPECT_LE(o.at("kkt_error").get<double>(), 1e-8) << o.dump();
  // At least 2 days quicker than the start's 53.69 days (the optimum: 51.50).
  EXPECT_LT(o.at("days_after").get<double>(), 51.69) << o.dump();
  const CliRun v = Sailtraj("verify " + out + " --sso " + kSso + " --mission " + mission);
  EXPECT_EQ(v.status, 0) << v.output;
}

// A refinement stopped by --max-meshes 1 (nothing flagged, the objective not yet compared
// between two meshes) exits 1 and keeps that mesh's optimum, which re-propagates, as the
// partial file (D134): 11.786799 TU (51.4990 days), not the continuation's verified point
// 11.787667 TU (51.5036 days) which it was before, the previous mesh's optimum (none here).
TEST(CliOptimize, AStopAtTheMeshLimitKeepsThatMeshsOptimum) {
  const auto dir = cli_test::FreshTestDir("cli_optimize_mesh_limit");
  const std::string out = (dir / "out.json").string();
  const std::string partial = (dir / "out.partial.json").string();
  const std::string mission = NoRateMission(dir);
  const CliRun r = Sailtraj("optimize " + kSol + " --sso " + kSso + " --mission " + mission +
                            " --max-meshes 1 --out " + out);
  ASSERT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "not yet compared between two meshes after 1 meshes")) << r.output;
  EXPECT_TRUE(Has(r.output, "the best verified point is the last mesh optimum that re-propagated"))
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  // The mesh's optimum as printed: "mesh 1: N segments, objective X, ...".
  const std::string key = "mesh 1: ";
  const size_t at = r.output.find(key);
  ASSERT_NE(at, std::string::npos) << r.output;
  const size_t obj = r.output.find("objective ", at);
  ASSERT_NE(obj, std::string::npos) << r.output;
  const double mesh_objective = std::stod(r.output.substr(obj + 10));
  const sailtraj::Solution s = sailtraj::ReadSolutionFile(partial);
  EXPECT_TRUE(s.design.value("partial", false)) << s.design.dump();
  const double tu = s.phases.back().t.back() - s.phases.front().t.front();
  // The Gauss-Newton restoration moves the optimum by ~1e-10 TU; the continuation's point is
  // 9e-4 TU longer.
  EXPECT_NEAR(tu, mesh_objective, 1e-6) << r.output;
  const CliRun v = Sailtraj("verify " + partial + " --sso " + kSso + " --mission " + mission);
  EXPECT_EQ(v.status, 0) << v.output;
}

TEST(CliOptimize, HelpNamesBothObjectives) {
  const CliRun r = Sailtraj("optimize --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(Has(r.output, "min-time")) << r.output;
  EXPECT_TRUE(Has(r.output, "min-apogee")) << r.output;
}

}  // namespace
