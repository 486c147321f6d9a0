// The solver comparison harness (bench/solver_comparison.cc) in its quick mode: one problem
// (transfer-50), one run per solver. Checks the JSON schema, the paper's problem size and that
// sailtraj's Gauss-Newton (SPQR) solves it; never a time. Bad options exit 2 naming them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kHarness = std::string(SAILTRAJ_BINARY_DIR) + "/bench/solver_comparison";

struct RunResult {
  int status = -1;
  std::string err;
};

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunResult RunHarness(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      kHarness + " " + args + " > " + (dir / "stdout.txt").string() + " 2> " + err.string();
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = ReadAll(err);
  return r;
}

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sailtraj_harness_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(SolverComparison, QuickModeWritesTheSchemaAndGaussNewtonSolvesTransfer50) {
  const fs::path dir = TempDir("quick");
  const fs::path json_path = dir / "quick.json", md_path = dir / "quick.md";
  const RunResult r =
      RunHarness("--quick --machine test-machine --commit abc --cache-dir " + dir.string() +
                     " --out-json " + json_path.string() + " --out-md " + md_path.string(),
                 dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(ReadAll(json_path));
  for (const char* key :
       {"machine", "date", "commit", "environment", "problems", "runs", "floor", "scaling"})
    EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_EQ(doc["machine"], "test-machine");
  EXPECT_EQ(doc["commit"], "abc");

  // The paper's transfer NLP at 50 nodes: 1381 variables and 1286 constraints (Sec. 5.5).
  ASSERT_EQ(doc["problems"].size(), 1u);
  EXPECT_EQ(doc["problems"][0]["name"], "transfer-50");
  EXPECT_EQ(doc["problems"][0]["variables"], 1381);
  EXPECT_EQ(doc["problems"][0]["constraints"], 1286);
  EXPECT_EQ(doc["problems"][0]["error"], "");

  std::set<std::string> solvers;
  for (const auto& run : doc["runs"]) {
    for (const char* key : {"problem", "nodes", "solver", "success", "iterations", "median_s",
                            "max_constraint", "distance_from_guess", "time_per_iteration_s",
                            "repeats", "variables", "constraints", "jacobian_nonzeros"})
      EXPECT_TRUE(run.contains(key)) << run["solver"] << ": " << key;
    EXPECT_EQ(run["problem"], "transfer-50");
    EXPECT_EQ(run["nodes"], 50);
    EXPECT_EQ(run["repeats"], 1);  // quick mode: one run
    // success is defined as sailtraj's own max|F| <= 1e-10 at the returned point.
    EXPECT_EQ(run["success"].get<bool>(), run["max_constraint"].get<double>() >= 0 &&
                                              run["max_constraint"].get<double>() <= 1e-10)
        << run["solver"];
    solvers.insert(run["solver"].get<std::string>());
  }
  for (const char* s : {"gn-umfpack", "gn-cholmod", "gn-spqr", "gn-envelope",
                        "ceres-sparse-normal-cholesky", "ipopt"})
    EXPECT_TRUE(solvers.count(s)) << s;

  for (const auto& run : doc["runs"]) {
    if (run["solver"] != "gn-spqr" && run["solver"] != "gn-envelope") continue;
    EXPECT_TRUE(run["success"].get<bool>()) << run["message"];
    // The continuation step converges to the solver's tolerance (paper: O(1e-10)).
    EXPECT_LE(run["max_constraint"].get<double>(), 1e-10);
    EXPECT_GT(run["iterations"].get<int>(), 0);
    // It moved: the departure radius changed by 1/10 of the GEO stage.
    EXPECT_GT(run["distance_from_guess"].get<double>(), 0.0);
  }
  // One floor entry per Gauss-Newton backend (backend -> problem -> entry), its parts adding
  // up to the floor.
  ASSERT_EQ(doc["floor"].size(), 4u);
  for (const char* backend : {"gn-umfpack", "gn-cholmod", "gn-spqr", "gn-envelope"}) {
    ASSERT_TRUE(doc["floor"].contains(backend)) << backend;
    ASSERT_TRUE(doc["floor"][backend].contains("transfer-50")) << backend;
    const auto& f = doc["floor"][backend]["transfer-50"];
    EXPECT_EQ(f["error"], "");
    const double sum =
        f["jacobian_s"].get<double>() + f["factorize_s"].get<double>() + f["solve_s"].get<double>();
    EXPECT_NEAR(f["floor_s"].get<double>(), sum, 1e-12 * std::max(1.0, sum));  // rounding only
  }
  const std::string md = ReadAll(md_path);
  EXPECT_NE(md.find("| transfer-50 |"), std::string::npos);
  EXPECT_NE(md.find("gn-spqr"), std::string::npos);
  // The speed-ups are against the default backend, with their geometric means.
  EXPECT_NE(md.find("## Speed-up of gn-envelope"), std::string::npos);
  EXPECT_NE(md.find("Geometric mean over the problems"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SolverComparison, BadOptionsExitTwoNamingTheOptionAndValue) {
  const fs::path dir = TempDir("bad");
  const struct {
    const char* args;
    const char* expect;
  } cases[] = {{"--repeats 0", "--repeats"},
               {"--solvers gn-bogus", "gn-bogus"},
               {"--problems transfer-1", "transfer-1"},
               {"--problems batch-999", "batch-999"},
               {"--solvers ceres-sparse-qr", "ceres-sparse-qr"},
               {"--frobnicate", "--frobnicate"}};
  for (const auto& c : cases) {
    const RunResult r = RunHarness(c.args, dir);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
  fs::remove_all(dir);
}

}  // namespace
