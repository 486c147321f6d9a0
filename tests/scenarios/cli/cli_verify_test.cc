// End-to-end tests of `sailtraj verify`: exit 0 on the provided HEO transfer (table and
// --json), 1 on a corrupted copy naming the failed check, 2 on missing or malformed input
// with the flag and value named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sailtraj/mesh/solution_io.h"
#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::CliStderr;
using cli_test::Has;
using cli_test::Sailtraj;

const std::string kData = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/";
const std::string kSol = kData + "verify_heo_0125_w1.json";
const std::string kSso = kData + "verify_sso_theta0.json";

std::string TempPath(const std::string& stem) { return cli_test::TempPath(stem, "in.json"); }

// The reference transfer was designed without the rate limit (max |udot| = 276 deg/day), so
// it passes with --no-rate-limit and fails the rate check (exit 1) without it.
TEST(CliVerify, ProvidedTransferPasses) {
  const CliRun r = Sailtraj("verify " + kSol + " --sso " + kSso + " --no-rate-limit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "PASSED")) << r.output;
  EXPECT_TRUE(Has(r.output, "propagation_mismatch")) << r.output;
  EXPECT_FALSE(Has(r.output, "FAIL ")) << r.output;
  const CliRun limited = Sailtraj("verify " + kSol + " --sso " + kSso);
  EXPECT_EQ(limited.status, 1) << limited.output;
  EXPECT_TRUE(Has(limited.output, "max_rotation_rate")) << limited.output;
}

TEST(CliVerify, JsonIsOneObjectWithEveryCheck) {
  const CliRun r = Sailtraj("verify " + kSol + " --sso " + kSso + " --json --no-rate-limit",
                            CliStderr::kDiscard);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("format"), "sailtraj.verify.v1");
  EXPECT_TRUE(j.at("passed").get<bool>());
  int n = 0;
  for (const auto& c : j.at("checks")) {
    EXPECT_TRUE(c.at("pass").get<bool>()) << c.dump();
    ++n;
  }
  EXPECT_GE(n, 15);
  // Figures agree with the transfer's expected values (printed to 2 decimals / 1 km).
  EXPECT_NEAR(j.at("figures").at("transfer_days").get<double>(), 53.69, 0.005);
  EXPECT_NEAR(j.at("figures").at("apogee_altitude_km").get<double>(), 359076.0, 1.0);
}

TEST(CliVerify, CorruptedCopyExitsOneNamingTheCheck) {
  sailtraj::Solution s = sailtraj::ReadSolutionFile(kSol);
  s.phases[1].x[40](2) += 1e-4;
  const std::string bad = TempPath("cli_verify_bad");
  {
    std::ofstream out(bad);
    out << sailtraj::SolutionToText(s);
  }
  const CliRun r = Sailtraj("verify " + bad + " --sso " + kSso + " --no-rate-limit");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "FAILED")) << r.output;
  EXPECT_TRUE(Has(r.output, "FAIL")) << r.output;
  // Only the propagation check fails (the table marks one row).
  EXPECT_TRUE(Has(r.output, "propagation_mismatch")) << r.output;
  const CliRun j =
      Sailtraj("verify " + bad + " --sso " + kSso + " --json --no-rate-limit", CliStderr::kDiscard);
  EXPECT_EQ(j.status, 1);
  const nlohmann::json parsed = nlohmann::json::parse(j.output);
  for (const auto& c : parsed.at("checks")) {
    // Only the propagation check fails: the perturbed node moved 38 km, nothing else.
    EXPECT_EQ(c.at("pass").get<bool>(), c.at("name") != "propagation_mismatch") << c.dump();
  }
  std::filesystem::remove(bad);
}

TEST(CliVerify, FlagsRelaxTheChecks) {
  // --no-heo and --no-rate-limit turn those checks into reported figures: still exit 0.
  const CliRun r = Sailtraj("verify " + kSol + " --sso " + kSso + " --no-heo --no-rate-limit");
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(CliVerify, BadInputExitsTwoNamingFlagAndValue) {
  const std::string garbage = TempPath("cli_verify_garbage");
  {
    std::ofstream out(garbage);
    out << "{ not json";
  }
  struct Case {
    std::string args, named, value;
  };
  for (const Case& c :
       {Case{"verify /nonexistent_sol.json --sso " + kSso, "SOL", "/nonexistent_sol.json"},
        Case{"verify " + kSol + " --sso /nonexistent_sso.json", "--sso", "/nonexistent_sso.json"},
        Case{"verify " + garbage + " --sso " + kSso, "SOL", garbage},
        Case{"verify " + kSol + " --sso " + garbage, "--sso", garbage},
        Case{"verify " + kSol + " --sso " + kSol, "--sso", kSol},  // a solution is no orbit
        Case{"verify " + kSol + " --sso " + kSso + " --target-offset abc", "--target-offset",
             "abc"},
        Case{"verify " + kSol, "--sso", ""}}) {
    const CliRun r = Sailtraj(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.named)) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.value)) << c.args << "\n" << r.output;
  }
  std::filesystem::remove(garbage);
}

}  // namespace
