// End-to-end tests of `sailtraj pole-sitter` and the pole-sitter mode of `sailtraj verify`: bad
// input exits 2 naming the flag with no file left behind; the nearly flat Table 2 row (d_max =
// 0.012 AU, one solve on 10 segments, about 10 s: 878.010 kg against 878.007 on 20 and the
// paper's 878.01) is written, passes `verify`, and a copy with its final mass raised by 1 kg
// fails it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

TEST(CliPoleSitter, BadInputExitsTwoNamingTheField) {
  const auto dir = cli_test::FreshTestDir("cli_pole_sitter_bad");
  const std::string out = (dir / "ps.json").string();
  struct Case {
    std::string args, expected;
  };
  for (const Case& c :
       // The field table's messages (Python's too): field, value, range.
       {Case{"--beta0 -0.1", "beta0: value -0.1 is outside [0, 1]"},
        Case{"--beta0 0.05 --dmax 0.001", "d_max: value 0.001 must be > d_min 0.002 AU"},
        Case{"--beta0 0.05 --isp 0", "isp_s: value 0 is outside [1, 1e+06] s"},
        Case{"--beta0 0.05 --segments 1", "segments: value 1 is outside [2, 2000]"},
        Case{"--beta0 0.05 --refine 10",
             "pole_sitter.refine: value 10 must be > the previous mesh's 20 segments"},
        Case{"--beta0 0.05 --refine 60,3000",
             "pole_sitter.refine: value 3000 is outside [2, 2000]"},
        Case{"--beta0 0.05 --max-iterations 0",
             "pole_sitter.max_iterations: value 0 is outside [1, 1000000]"},
        Case{"--beta0 0.05 --d-step 0.1",
             "pole_sitter.d_step: value 0.1 is outside [1e-05, 0.05] AU"},
        Case{"--beta0 0.05 --step-time-limit x",
             "pole_sitter.step_time_limit: expected a number, got \"x\""},
        Case{"--beta0 0.05 --refine-start both",
             "pole_sitter.refine_start: value \"both\" is not one of duals, primal"},
        Case{"--beta0 0.05 --recertify yes",
             "pole_sitter.recertify: value \"yes\" is not one of on, off"},
        Case{"--beta0 0.05 --refine-barrier 0",
             "pole_sitter.refine_barrier: value 0 is outside [1e-12, 1]"},
        Case{"--beta0 0.05 --d-start 0.06",
             "pole_sitter.d_start: value 0.06 is outside [0.002, 0.05] AU"},
        Case{"--beta0 0.05 --dmin 0.005 --d-start 0.004",
             "pole_sitter.d_start: value 0.004 must be > d_min 0.005 AU (--d-start)"},
        Case{"--beta0 0.05 --direct-max-infeasibility 0",
             "pole_sitter.direct_max_infeasibility: value 0 is outside [1e-08, 1e+08]"},
        Case{"--beta0 abc", "beta0: expected a number, got \"abc\""}}) {
    const CliRun r = Sailtraj("pole-sitter " + c.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.expected)) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const CliRun r = Sailtraj("pole-sitter --beta0 0.05 --out " + (dir / "no/such/ps.json").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--out")) << r.output;
}

TEST(CliPoleSitter, SolvesTheFlatRowAndVerifyChecksTheFile) {
  const auto dir = cli_test::FreshTestDir("cli_pole_sitter_solve");
  const std::string out = (dir / "ps.json").string();
  const CliRun r = Sailtraj("pole-sitter --beta0 0.05 --dmax 0.012 --segments 10 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "final mass 878.0")) << r.output;  // Table 2: 878.01
  nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["format"], "sailtraj.polesitter.v1");
  EXPECT_EQ(j["problem"]["d_max_au"], 0.012);
  EXPECT_EQ(j["t"].size(), 11u);
  EXPECT_EQ(j["summary"]["converged"], true);
  EXPECT_NEAR(j["figures"]["final_mass_kg"].get<double>(), 878.01, 0.01);

  const CliRun v = Sailtraj("verify " + out);
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_TRUE(Has(v.output, "PASSED")) << v.output;
  const CliRun vj = Sailtraj("verify --json " + out, cli_test::CliStderr::kDiscard);
  EXPECT_EQ(nlohmann::json::parse(vj.output)["passed"], true) << vj.output;
  // A pole-sitter file takes none of the transfer's flags.
  EXPECT_EQ(Sailtraj("verify --sso x.json " + out).status, 2);

  // 1 kg more at the end: the last segment's dynamics no longer hold.
  j["x"][10][6] = j["x"][10][6].get<double>() + 1e-3;
  const std::string bad = (dir / "heavier.json").string();
  std::ofstream(bad) << j.dump();
  const CliRun f = Sailtraj("verify " + bad);
  EXPECT_EQ(f.status, 1) << f.output;
  EXPECT_TRUE(Has(f.output, "FAILED")) << f.output;
  // A field missing: bad input, named.
  j.erase("x_internal");
  std::ofstream(bad) << j.dump();
  const CliRun m = Sailtraj("verify " + bad);
  EXPECT_EQ(m.status, 2) << m.output;
  EXPECT_TRUE(Has(m.output, "x_internal")) << m.output;
}

}  // namespace
