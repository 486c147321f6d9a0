// End-to-end tests of `sailtraj verify`: exit 0 on the provided HEO transfer (table and
// --json), 1 on a corrupted copy naming the failed check, 2 on missing or malformed input
// with the flag and value named; and `verify FILE` with no flags on the files of every
// writer whose target orbit was generated from a mission (no orbit file anywhere).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sailtraj/lib/text_file.h"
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
        Case{"verify " + kSol + " --sso " + kSso + " --target-offset abc",
             "target_time_offset: expected a number, got \"abc\"", "abc"},
        Case{"verify " + kSol + " --sso " + kSso + " --target-offset -2e6",
             "target_time_offset: value -2e6 is outside [-1e+06, 1e+06] TU", "-2e6"},
        Case{"verify " + kSol, "--sso", ""}}) {
    const CliRun r = Sailtraj(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.named)) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.value)) << c.args << "\n" << r.output;
  }
  std::filesystem::remove(garbage);
}

nlohmann::json ReadJson(const std::filesystem::path& p) {
  return nlohmann::json::parse(sailtraj::ReadTextFile(p.string()));
}

// The check `name` of `verify --json` output ({"missing": true} when it has none).
nlohmann::json CheckOf(const std::string& json_output, const std::string& name) {
  const nlohmann::json j = nlohmann::json::parse(json_output, nullptr, false);
  if (j.is_object() && j.contains("checks"))
    for (const auto& c : j["checks"])
      if (c.value("name", "") == name) return c;
  ADD_FAILURE() << "no check " << name << " in\n" << json_output;
  return {{"missing", true}, {"bound", nullptr}, {"relation", ""}, {"pass", nullptr}};
}

// A mission without the rate limit and with a 28.5 deg parking orbit, whose target orbit is
// generated: `transfer`, `pair`, `optimize` and `batch` write files that name no orbit file,
// and each verifies with no flags, against its own mission (not the paper's 20 deg/day and
// 6 deg), the orbit regenerated from the design block's SSO parameters.
TEST(CliVerifyFromFile, EveryWriterOfAGeneratedOrbitVerifiesWithNoFlags) {
  const auto dir = cli_test::FreshTestDir("sailtraj_cli_verify_from_file");
  const std::string m = (dir / "m.json").string();
  std::ofstream(m) << R"({"format": "sailtraj.mission.v1", "name": "no-rate 28.5",
    "path_constraints": {"rate_limit": false}, "parking_orbit": {"inclination_deg": 28.5}})";
  const std::string t = (dir / "t.json").string();
  const CliRun tr = Sailtraj("transfer --mission " + m + " --guess 52 --out " + t);
  ASSERT_EQ(tr.status, 0) << tr.output;
  const nlohmann::json d = ReadJson(t)["design"];
  EXPECT_FALSE(d.contains("target_orbit_file"));
  ASSERT_TRUE(d["target_orbit"].contains("sso")) << d["target_orbit"].dump();
  EXPECT_FALSE(d["target_orbit"].contains("table"));
  EXPECT_EQ(d["target_orbit"]["sso"]["theta_s0"], "pi");

  const CliRun v = Sailtraj("verify " + t);
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_TRUE(Has(v.output, "regenerated from design.target_orbit.sso")) << v.output;
  EXPECT_TRUE(Has(v.output, "no rate limit")) << v.output;
  const CliRun vj = Sailtraj("verify " + t + " --json", CliStderr::kDiscard);
  EXPECT_EQ(vj.status, 0) << vj.output;
  EXPECT_EQ(CheckOf(vj.output, "inclination").at("bound"), 28.5) << vj.output;
  EXPECT_EQ(CheckOf(vj.output, "max_rotation_rate").at("relation"), "info") << vj.output;
  // Explicit flags still override: the paper's mission checks 6 deg and 20 deg/day.
  const std::string paper = std::string(SAILTRAJ_SOURCE_DIR) + "/data/paper-mission.json";
  const CliRun vp =
      Sailtraj("verify " + t + " --mission " + paper + " --json", CliStderr::kDiscard);
  EXPECT_EQ(vp.status, 1) << vp.output;
  EXPECT_FALSE(CheckOf(vp.output, "inclination").at("pass").get<bool>()) << vp.output;
  EXPECT_EQ(Sailtraj("verify " + t + " --sso " + kSso).status, 1);  // another orbit: fails

  const std::string p = (dir / "p.json").string();
  const CliRun pr = Sailtraj("pair --mission " + m + " --sc1 " + t + " --out " + p);
  ASSERT_EQ(pr.status, 0) << pr.output;
  const CliRun vp2 = Sailtraj("verify " + p);
  EXPECT_EQ(vp2.status, 0) << vp2.output;

  const std::string o = (dir / "o.json").string();
  const CliRun opt = Sailtraj("optimize " + t + " --max-iterations 0 --out " + o);
  ASSERT_EQ(opt.status, 0) << opt.output;
  const CliRun vo = Sailtraj("verify " + o);
  EXPECT_EQ(vo.status, 0) << vo.output;
  EXPECT_TRUE(Has(vo.output, "regenerated from design.target_orbit.sso")) << vo.output;

  const CliRun b = Sailtraj("batch --mission " + m + " --guesses 52 --out " + (dir / "b").string());
  ASSERT_EQ(b.status, 0) << b.output;
  ASSERT_TRUE(Has(b.output, "guess 52: pair stage")) << b.output;
  for (const char* f : {"guess_52_perigee.json", "guess_52_heo.json", "guess_52_sc2.json"}) {
    const CliRun vb = Sailtraj("verify " + (dir / "b" / f).string());
    EXPECT_EQ(vb.status, 0) << f << "\n" << vb.output;
  }
}

// A block that lacks what verification needs is an error naming it (exit 2), not a verdict:
// an older block with no target orbit, one whose parameters do not give the recorded orbit,
// one with no mission; a file without a block needs --sso.
TEST(CliVerifyFromFile, WhatTheBlockLacksIsNamed) {
  const auto dir = cli_test::FreshTestDir("sailtraj_cli_verify_lacks");
  sailtraj::Solution s = sailtraj::ReadSolutionFile(kSol);
  const nlohmann::json block = {
      {"command", "transfer"},
      {"stage", "heo"},
      {"target_time_offset", 0.0},
      {"mission",
       nlohmann::json::parse(
           R"({"format": "sailtraj.mission.v1", "path_constraints": {"rate_limit": false},
                          "target_orbit": {"sso": {"theta_s0": 0}}})")}};
  auto write = [&](const std::string& name, const nlohmann::json& design) {
    s.design = design;
    const std::string path = (dir / name).string();
    std::ofstream(path) << sailtraj::SolutionToText(s);
    return path;
  };
  struct Case {
    std::string file, named;
  };
  nlohmann::json stale = block;  // parameters of today's generator, an orbit of an older one
  stale["target_orbit"] = {{"sso", block["mission"]["target_orbit"]["sso"]},
                           {"fingerprint", "0123456789abcdef"}};
  stale["target_orbit"]["sso"].update({{"a0", 0.1},
                                       {"pitch_deg", -35.26},
                                       {"synodic_periods", 2},
                                       {"revolutions", 3},
                                       {"samples", 400},
                                       {"arcs_per_revolution", 8}});
  nlohmann::json no_mission = block;
  no_mission.erase("mission");
  no_mission["target_orbit_file"] = kSso;
  for (const Case& c : {Case{write("old.json", block), "design.target_orbit"},
                        Case{write("stale.json", stale), "is not the one the design used"},
                        Case{write("no_mission.json", no_mission), "design.mission"},
                        Case{kSol, "no design block"}}) {
    const CliRun r = Sailtraj("verify " + c.file);
    EXPECT_EQ(r.status, 2) << c.file << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.named)) << c.file << "\n" << r.output;
  }
  // With the orbit file named (relative to the solution's folder) the old block verifies.
  std::filesystem::copy_file(kSso, dir / "sso.json");
  nlohmann::json named = block;
  named["target_orbit_file"] = "sso.json";
  const CliRun r = Sailtraj("verify " + write("named.json", named));
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
