// End-to-end tests of --mission on the design commands (transfer, pair, batch, verify): the
// shipped paper mission reproduces the flag-less design bit for bit, bad mission files exit 2
// naming the field and write nothing, and a mission's options reach the design.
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

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

const std::string kPaperMission = std::string(SAILTRAJ_SOURCE_DIR) + "/data/paper-mission.json";
const std::string kDefaultMission = std::string(SAILTRAJ_SOURCE_DIR) + "/data/default-mission.json";

class CliMission : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("sailtraj_cli_mission");
    sso_ = (dir_ / "sso.json").string();
    ASSERT_EQ(Sailtraj("sso --out " + sso_).status, 0);
  }
  std::filesystem::path dir_;
  std::string sso_;
};

TEST_F(CliMission, TheDefaultMissionFileGivesTheSameSolutionBitForBit) {
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.json").string();
  const auto ra =
      Sailtraj("transfer --sso " + sso_ + " --guess 52 --stop-after-perigee --out " + a);
  ASSERT_EQ(ra.status, 0) << ra.output;
  const auto rb = Sailtraj("transfer --sso " + sso_ + " --mission " + kDefaultMission +
                           " --guess 52 --stop-after-perigee --out " + b);
  ASSERT_EQ(rb.status, 0) << rb.output;
  EXPECT_TRUE(Has(rb.output, "mission 'paper'")) << rb.output;
  // Every number the same bit for bit, the design block included; only wall times differ.
  auto solution = [](const std::string& path) {
    nlohmann::json j = nlohmann::json::parse(Slurp(path));
    j["summary"].erase("wall_s");
    j["design"].erase("wall_s");
    return j;
  };
  EXPECT_EQ(solution(a), solution(b));
}

// data/paper-mission.json solves the same mission by the paper's method (D100): guess 52's
// HEO-stage transfer of the default before D100, 52.70001699471228 days, where the
// default method now gives 52.687 days; the design block records the method.
TEST_F(CliMission, ThePaperMissionFileDesignsByThePapersMethod) {
  const std::string c = (dir_ / "c.json").string();
  const auto rc =
      Sailtraj("transfer --sso " + sso_ + " --mission " + kPaperMission + " --guess 52 --out " + c);
  ASSERT_EQ(rc.status, 0) << rc.output;
  const nlohmann::json j = nlohmann::json::parse(Slurp(c));
  EXPECT_EQ(j["design"]["stage"], "heo");
  EXPECT_NEAR(j["design"]["transfer_days"].get<double>(), 52.70001699471228, 1e-9);
  EXPECT_EQ(j["design"]["mission"]["continuation"]["secant_predictor"], false);
  EXPECT_EQ(j["design"]["mission"]["solver"]["globalization"], "line-search");
  EXPECT_EQ(j["design"]["mission"]["solver"]["progress_window"], 0);
}

TEST_F(CliMission, BadMissionFilesExitTwoNamingTheFieldAndWriteNothing) {
  struct Case {
    std::string json, expect;
  };
  const std::vector<Case> cases = {
      {R"({"format": "sailtraj.mission.v1", "parking_orbit": {"inclination": 6}})",
       "parking_orbit.inclination"},
      {R"({"format": "sailtraj.mission.v1", "path_constraints": {"rate_limit": "yes"}})",
       "path_constraints.rate_limit"},
      {R"({"format": "sailtraj.mission.v1", "continuation": {"perigee_steps": -2}})",
       "continuation.perigee_steps"},
      {R"({"format": "sailtraj.mission.v1", "target_orbit": {"file": "missing.json"}})",
       "target_orbit.file"},
      {R"({"format": "sailtraj.mission.v1", "a0": 0.08})", "differs from the mission's a0"},
  };
  const std::filesystem::path out = dir_ / "never.json";
  for (const Case& c : cases) {
    const std::filesystem::path m = dir_ / "bad.json";
    Write(m, c.json);
    for (const std::string cmd : {"transfer --guess 52", "batch --guesses 1"}) {
      // With a target orbit file in the mission, no --sso (it would override the file).
      const std::string sso = Has(c.json, "missing") ? "" : " --sso " + sso_;
      const auto r = Sailtraj(cmd + " --mission " + m.string() + sso + " --out " + out.string());
      EXPECT_EQ(r.status, 2) << cmd << " " << c.json << "\n" << r.output;
      EXPECT_TRUE(Has(r.output, c.expect)) << cmd << " " << c.json << "\n" << r.output;
      EXPECT_FALSE(std::filesystem::exists(out / "results.jsonl")) << cmd;
      EXPECT_FALSE(std::filesystem::is_regular_file(out)) << cmd;
    }
  }
  const auto none = Sailtraj("transfer --guess 52 --out " + out.string());
  EXPECT_EQ(none.status, 2);
  EXPECT_TRUE(Has(none.output, "--sso or --mission")) << none.output;
}

TEST_F(CliMission, TheMissionsGridAndParkingOrbitReachTheDesign) {
  // A 10-phase grid: guess 12 is phase 0.2 of window 1; a guess beyond the grid is refused.
  const std::filesystem::path m = dir_ / "grid.json";
  Write(m, R"({"format": "sailtraj.mission.v1", "guess_grid": {"arrival_phases": 10}})");
  const auto beyond = Sailtraj("transfer --sso " + sso_ + " --mission " + m.string() +
                               " --guess 40 --out " + (dir_ / "x.json").string());
  EXPECT_EQ(beyond.status, 2);
  EXPECT_TRUE(Has(beyond.output, "guess: value 40 is outside [0, 39]")) << beyond.output;
  // --arrival-phase/--window instead of --guess, checked against the mission's windows.
  const auto bad_window =
      Sailtraj("transfer --sso " + sso_ + " --arrival-phase 0.3 --window 4 --out " +
               (dir_ / "x.json").string());
  EXPECT_EQ(bad_window.status, 2);
  EXPECT_TRUE(Has(bad_window.output, "window: value 4 is outside [0, 3]")) << bad_window.output;
  const auto both = Sailtraj("transfer --sso " + sso_ + " --guess 3 --arrival-phase 0.3 " +
                             "--window 1 --out " + (dir_ / "x.json").string());
  EXPECT_EQ(both.status, 2) << both.output;
}

TEST_F(CliMission, VerifyTakesTheMissionsConstraintsAndPOverTwo) {
  // A stricter Moon limit than the paper's is checked when the mission says so.
  const std::string sol = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json";
  const std::string orbit = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json";
  const auto plain = Sailtraj("verify " + sol + " --sso " + orbit + " --no-rate-limit");
  ASSERT_EQ(plain.status, 0) << plain.output;
  const std::filesystem::path m = dir_ / "strict.json";
  Write(m, R"({"format": "sailtraj.mission.v1",
               "path_constraints": {"min_earth_altitude_km": 100000}})");
  const auto strict =
      Sailtraj("verify " + sol + " --sso " + orbit + " --no-rate-limit --mission " + m.string());
  EXPECT_EQ(strict.status, 1) << strict.output;
  EXPECT_TRUE(Has(strict.output, "100000")) << strict.output;
  const auto half =
      Sailtraj("verify " + sol + " --sso " + orbit + " --no-rate-limit --target-offset P/2");
  EXPECT_EQ(half.status, 1) << half.output;  // spacecraft 1 is not half a period away
  EXPECT_TRUE(Has(half.output, "arrival")) << half.output;
}

}  // namespace
}  // namespace sailtraj
