// The design block end to end: `transfer`, `pair` and `batch` write it, `verify` takes its
// defaults from it (no --sso, no --target-offset, no --no-heo needed), and a design that stops
// early writes its last converged stage to OUT.partial.json with how close it got.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

using cli_test::FreshTestDir;
using cli_test::Has;
using cli_test::Sailtraj;

nlohmann::json ReadJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(CliDesignBlock, TransferAndPairRecordTheirDesignAndVerifyNeedsNoFlags) {
  const auto dir = FreshTestDir("sailtraj_cli_design");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const std::string sc1 = (dir / "t52.json").string(), sc2 = (dir / "t52_sc2.json").string();
  const auto t = Sailtraj("transfer --sso " + sso + " --guess 52 --out " + sc1);
  ASSERT_EQ(t.status, 0) << t.output;
  // The progress has one header naming the columns with units; every step line gives the unit
  // of its target, and a trim (no solve) its shift in days under the same columns.
  EXPECT_TRUE(Has(t.output, "  stage    step       target  unit    termination")) << t.output;
  EXPECT_TRUE(Has(t.output, "iterations     max|F| segments  time [s]\n")) << t.output;
  for (const char* line : {"deg/day converged", "km      converged", "days    (start moved)"})
    EXPECT_TRUE(Has(t.output, line)) << line << "\n" << t.output;
  EXPECT_FALSE(Has(t.output, "shift [days]")) << t.output;
  const nlohmann::json d1 = ReadJson(sc1)["design"];
  EXPECT_EQ(d1["command"], "transfer");
  EXPECT_EQ(d1["stage"], "heo");
  EXPECT_EQ(d1["partial"], false);
  EXPECT_EQ(d1["guess"], 52);
  EXPECT_EQ(d1["window"], 1);
  EXPECT_EQ(d1["target_orbit_file"], sso);
  EXPECT_EQ(d1["target_time_offset"], 0.0);
  EXPECT_EQ(d1["mission"]["path_constraints"]["rate_limit"], true);
  // Iterations and wall time of the whole design, not the last solve's.
  EXPECT_GT(d1["iterations"].get<int>(), 100);
  EXPECT_GT(d1["wall_s"].get<double>(), ReadJson(sc1)["summary"]["wall_s"].get<double>());
  const auto v1 = Sailtraj("verify " + sc1);
  EXPECT_EQ(v1.status, 0) << v1.output;
  EXPECT_TRUE(Has(v1.output, "PASSED")) << v1.output;

  const auto p = Sailtraj("pair --sso " + sso + " --sc1 " + sc1 + " --out " + sc2);
  ASSERT_EQ(p.status, 0) << p.output;
  const nlohmann::json d2 = ReadJson(sc2)["design"];
  EXPECT_EQ(d2["command"], "pair");
  EXPECT_EQ(d2["guess"], 52);
  EXPECT_EQ(d2["sc1_solution"], sc1);
  // Half the orbit period [TU], from the orbit file's period.
  EXPECT_DOUBLE_EQ(d2["target_time_offset"].get<double>(),
                   0.5 * ReadJson(sso)["period"].get<double>());
  const auto v2 = Sailtraj("verify " + sc2);  // no --sso, no --target-offset
  EXPECT_EQ(v2.status, 0) << v2.output;
  EXPECT_TRUE(Has(v2.output, "PASSED")) << v2.output;
  // Flags still override the block: at offset 0 spacecraft 2's arrival is wrong.
  const auto v3 = Sailtraj("verify " + sc2 + " --target-offset 0");
  EXPECT_EQ(v3.status, 1) << v3.output;
}

TEST(CliDesignBlock, ADesignThatStopsEarlyLeavesItsLastStageMarkedPartial) {
  const auto dir = FreshTestDir("sailtraj_cli_design");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  // The perigee in one step with no retries cannot converge; the GEO stage does.
  const std::filesystem::path m = dir / "hasty.json";
  std::ofstream(m) << R"({"format": "sailtraj.mission.v1",
    "path_constraints": {"rate_limit": false},
    "continuation": {"perigee_steps": 1, "max_step_halvings": 0}})";
  const std::string out = (dir / "t52.json").string();
  const auto r =
      Sailtraj("transfer --sso " + sso + " --mission " + m.string() + " --guess 52 --out " + out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const std::filesystem::path partial = dir / "t52.partial.json";
  ASSERT_TRUE(std::filesystem::exists(partial)) << r.output;
  EXPECT_TRUE(Has(r.output, "partial result: the geo-stage solution written to")) << r.output;
  EXPECT_TRUE(Has(r.output, "of 250 km") || Has(r.output, "no step of the perigee stage"))
      << r.output;
  const nlohmann::json d = ReadJson(partial)["design"];
  EXPECT_EQ(d["stage"], "geo");
  EXPECT_EQ(d["partial"], true);
  EXPECT_NE(d["reason"].get<std::string>().find("perigee"), std::string::npos) << d["reason"];
  // The partial file is a valid solution: it verifies without the HEO checks by itself.
  const auto v = Sailtraj("verify " + partial.string());
  EXPECT_TRUE(Has(v.output, "no HEO checks")) << v.output;
  // A batch of the same mission names the stage each guess failed at and how close it got:
  // guess 50 (phase 0.25, the arc never nears the Earth) in the GEO stage, 52 in the perigee.
  const auto b = Sailtraj("batch --sso " + sso + " --mission " + m.string() +
                          " --guesses 50,52 --no-pair --out " + (dir / "batch").string());
  EXPECT_EQ(b.status, 0) << b.output;
  EXPECT_TRUE(Has(b.output, "guess 50: failed at geo stage (departure altitude reached"))
      << b.output;
  EXPECT_TRUE(Has(b.output, "km of 35786 km)")) << b.output;
  EXPECT_TRUE(Has(b.output, "guess 52: failed at perigee stage (")) << b.output;
  EXPECT_TRUE(Has(b.output, " s elapsed, 0 skipped)")) << b.output;
  // Each record says where its time went (bench/study_throughput.py sums these): the solver's
  // split lies within the solves, the solves (per outcome and per stage) within the design.
  std::ifstream results(dir / "batch" / "results.jsonl");
  int records = 0;
  for (std::string line; std::getline(results, line);) {
    const nlohmann::json rec = nlohmann::json::parse(line);
    ++records;
    const nlohmann::json& t = rec["time_s"];
    for (const char* key :
         {"guess", "jacobian", "factorization", "linear_solve", "line_search", "refine", "trim",
          "converged_solves", "failed_solves", "verify", "design"})
      EXPECT_GE(t.value(key, -1.0), 0.0) << key << " in " << line;
    const double solves = t["converged_solves"].get<double>() + t["failed_solves"].get<double>();
    EXPECT_GT(t["jacobian"].get<double>(), 0.0) << line;
    EXPECT_LE(t["jacobian"].get<double>() + t["factorization"].get<double>() +
                  t["linear_solve"].get<double>() + t["line_search"].get<double>(),
              solves + 1e-9)
        << line;
    EXPECT_LE(solves, t["design"].get<double>()) << line;
    EXPECT_LE(t["design"].get<double>(), rec["wall_s"].get<double>()) << line;
    double per_stage = 0;
    for (const auto& [stage, s] : rec["stage_s"].items()) per_stage += s.get<double>();
    EXPECT_NEAR(per_stage, solves, 1e-9 * (1 + solves)) << line;
  }
  EXPECT_EQ(records, 2);
  // Guess 107 of the paper's mission without the rate limit reaches GEO altitude a few km
  // before a perigee just inside GEO, a dip shorter than one step of the trim's propagation:
  // before D97 the trim found no outbound crossing there and the guess failed; now it is an
  // HEO-feasible transfer (56.50 days by the paper's method in D97's study, 56.83 days by the
  // default method of D100, 56.82 with D105's chord steps).
  const auto g = Sailtraj("batch --sso " + sso + " --no-rate-limit --guesses 107 --no-pair --out " +
                          (dir / "batch107").string());
  EXPECT_EQ(g.status, 0) << g.output;
  EXPECT_TRUE(Has(g.output, "guess 107: heo stage, 56.82 days")) << g.output;
}

// The batch's files are self-describing too: each stage's file says its stage, its own
// departure and time, and spacecraft 2's the half-period offset and spacecraft 1's file, so
// `verify FILE` passes every one of them with no flags, to 1e-9 DU (D62).
TEST(CliDesignBlock, BatchFilesVerifyWithNoFlags) {
  const auto dir = FreshTestDir("sailtraj_cli_design_batch");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const auto b = Sailtraj("batch --sso " + sso + " --guesses 52 --out " + (dir / "b").string());
  ASSERT_EQ(b.status, 0) << b.output;
  ASSERT_TRUE(Has(b.output, "guess 52: pair stage")) << b.output;
  const nlohmann::json perigee = ReadJson(dir / "b" / "guess_52_perigee.json")["design"];
  const nlohmann::json heo = ReadJson(dir / "b" / "guess_52_heo.json")["design"];
  const nlohmann::json sc2 = ReadJson(dir / "b" / "guess_52_sc2.json")["design"];
  EXPECT_EQ(perigee["stage"], "perigee");
  EXPECT_EQ(perigee["partial"], false);  // the design went on to the HEO
  EXPECT_EQ(heo["stage"], "heo");
  EXPECT_EQ(heo["guess"], 52);
  EXPECT_EQ(sc2["command"], "pair");
  EXPECT_EQ(sc2["sc1_solution"], "guess_52_heo.json");
  EXPECT_GT(sc2["target_time_offset"].get<double>(), 6.0);  // half of the 13.58 TU period
  // The perigee stage's own departure: perigee 250 km (the HEO's elements come later).
  EXPECT_NEAR(perigee["departure"]["perigee_altitude_km"].get<double>(), 250.0, 1e-3);
  EXPECT_LT(perigee["transfer_days"].get<double>(), heo["transfer_days"].get<double>() + 1.0);
  for (const char* f : {"guess_52_perigee.json", "guess_52_heo.json", "guess_52_sc2.json"}) {
    const auto v =
        Sailtraj("verify " + (dir / "b" / f).string() + " --json", cli_test::CliStderr::kDiscard);
    EXPECT_EQ(v.status, 0) << f << "\n" << v.output;
    const nlohmann::json report = nlohmann::json::parse(v.output);
    EXPECT_TRUE(report["passed"].get<bool>()) << f << "\n" << v.output;
    for (const auto& c : report["checks"]) {
      if (c["name"] == "propagation_mismatch") {
        EXPECT_LE(c["value"].get<double>(), 1e-9) << f;
      }
    }
  }
}

}  // namespace
}  // namespace sailtraj
