// End-to-end tests of `sailtraj dgeo`: the steady-state march's printout and files (JSON and
// CSV that a plotting script reads), Table 3.2 from `dgeo budget` with no flags, and exit 2
// naming the field and the value on bad input with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

TEST(CliDgeo, SteadyWritesTheHistory) {
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_dgeo_test");
  const std::string json = (dir / "steady.json").string(), csv = (dir / "steady.csv").string();
  CliRun r = Sailtraj("dgeo steady --beta0 0.05 --seasonal-switch --quiet --out " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  // Table 3.1's 35 km row and the SEP lifetime of Sec. 3.3.
  for (const char* v : {"42164.165", "0.0476", "0.1861", "3.704 years"})
    EXPECT_TRUE(Has(r.output, v)) << v << "\n" << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "sailtraj.dgeo_steady.v1");
  // 129 kg saved with the seasonal switch at beta0 = 0.05 (Fig. 3.11; 1.5 kg as in the library
  // test).
  EXPECT_NEAR(j["summary"]["propellant_saved_kg"].get<double>(), 129, 1.5);
  const auto& h = j["history"];
  ASSERT_EQ(h["t_days"].size(), 73051u);
  EXPECT_EQ(h["mass_kg"].size(), h["t_days"].size());
  EXPECT_DOUBLE_EQ(h["mass_kg"].back().get<double>(), j["summary"]["final_mass_kg"].get<double>());

  r = Sailtraj("dgeo steady --beta0 0.1 --days 10 --quiet --out " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream c(csv);
  std::string header, line;
  std::getline(c, header);
  EXPECT_EQ(header,
            "t_days,chi_deg,psi_deg,side,sail_pitch_deg,sail_cone_deg,sep_pitch_deg,"
            "sep_acceleration_mm_s2,thrust_n,mass_kg");
  int rows = 0;
  while (std::getline(c, line)) ++rows;
  EXPECT_EQ(rows, 2001);
  EXPECT_NEAR(cli_test::LastCsvRow(csv)[0], 10.0, 1e-9);
}

TEST(CliDgeo, BudgetReproducesTable32) {
  const CliRun r = Sailtraj("dgeo budget");
  ASSERT_EQ(r.status, 0) << r.output;
  // Rows that agree to the printed decimal with the thesis (brackets hold its values).
  for (const char* v :
       {"89.7 [89.7]", "26.9 [26.9]", "316.0 [316.0]", "51.9 [51.9]", "101.9 [101.9]", "3.9 [3.9]"})
    EXPECT_TRUE(Has(r.output, v)) << v << "\n" << r.output;
  // One column, and a payload that comes out negative: exit 1 with the reason.
  const CliRun one = Sailtraj("dgeo budget --h-km 150 --beta0 0 --lifetime-years 15");
  EXPECT_EQ(one.status, 1) << one.output;
  EXPECT_TRUE(Has(one.output, "infeasible: no payload")) << one.output;
}

TEST(CliDgeo, TransferWritesAVerifiedOptimum) {
  // The 150 km transfer of Table 4.1 with a coarse refinement (about 10 s): the thesis's
  // 184.2 g is a one-burn local optimum; the two-burn one here needs 157.1 g.
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_dgeo_test");
  const std::string out = (dir / "transfer.json").string();
  const CliRun r = Sailtraj(
      "dgeo transfer --h-km 150 --objective-tolerance 1e-4 "
      "--switch-resolution 1e-2 --quiet --out " +
      out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "second-order certified yes")) << r.output;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "sailtraj.dgeo_transfer.v1");
  const auto& s = j["summary"];
  EXPECT_NEAR(s["propellant_g"].get<double>(), 157.1, 0.5);
  EXPECT_GT(s["propellant_g"].get<double>(), s["impulsive_bound_g"].get<double>());
  EXPECT_LE(s["max_segment_error"].get<double>(), 1e-9);
  EXPECT_EQ(s["switch_days"].size(), 4u);
  EXPECT_EQ(j["history"]["thrust_n"].size(), j["history"]["t_days"].size());
  // An SEP file records no solution block (D191): verify says so, exit 2.
  EXPECT_FALSE(j.contains("solution"));
  const CliRun v = Sailtraj("verify " + out);
  EXPECT_EQ(v.status, 2) << v.output;
  EXPECT_TRUE(Has(v.output, "has no \"solution\" block")) << v.output;
}

TEST(CliDgeo, HybridTransferFileVerifiesAndATamperedCopyFails) {
  // Fig. 4.10's propellant-free transfer (beta0 = 0.04, one continuation step; about a minute):
  // `verify` re-propagates the file; a copy claiming 1 g more propellant fails that check.
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_dgeo_test");
  const std::string out = (dir / "hybrid.json").string(), bad = (dir / "bad.json").string();
  const CliRun r = Sailtraj(
      "dgeo transfer --h-km 35 --m0-kg 2912 --beta0 0.04 --beta0-step 0.04 "
      "--objective-tolerance 1e-3 --switch-resolution 1e-2 --quiet --out " +
      out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "hybrid continuation (Fig. 4.10)")) << r.output;
  const CliRun v = Sailtraj("verify " + out);
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_TRUE(Has(v.output, "PASSED")) << v.output;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_LT(j["summary"]["propellant_g"].get<double>(), 1e-3);
  j["summary"]["propellant_g"] = j["summary"]["propellant_g"].get<double>() + 1.0;
  std::ofstream(bad) << j.dump(1);
  const CliRun w = Sailtraj("verify " + bad);
  EXPECT_EQ(w.status, 1) << w.output;
  EXPECT_TRUE(Has(w.output, "FAIL")) << w.output;
  EXPECT_TRUE(Has(w.output, "FAILED")) << w.output;
}

TEST(CliDgeo, BadInputExitsTwoNamingTheField) {
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_dgeo_test");
  const std::string out = (dir / "never.json").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{"steady --h-km -35", "h_km: value -35"},
        Case{"steady --beta0 1.5", "beta0: value 1.5"}, Case{"steady --beta0 x", "beta0"},
        Case{"steady --dt-days 0", "dt_days: value 0"},
        Case{"steady --mass-fraction 1", "mass_fraction: value 1"},
        Case{"steady --south --seasonal-switch", "--south"},
        Case{"budget --t-max-n 0", "t_max_n: value 0"}, Case{"budget --h-km 0", "h_km: value 0"},
        Case{"budget --eps-old 0.5", "eps_old: value 0.5"},
        Case{"transfer --beta0 1.5", "beta0: value 1.5 is outside [0, 1]"},
        Case{"transfer --beta0 -0.01", "beta0: value -0.01"},
        Case{"transfer --beta0 0.02 --kind north-to-south",
             "beta0: value 0.02 is not solved for north-to-south"},
        Case{"transfer --beta0 0.02 --sun-elevation-deg 100", "sun_elevation_deg: value 100"},
        Case{"transfer --beta0 0.02 --beta0-step 0", "beta0_step: value 0"}}) {
    const CliRun r =
        Sailtraj("dgeo " + c.args + " --" + (Has(c.args, "budget") ? "json " : "out ") + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.message)) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
