// One set of conventions across the commands (D55): one default Sun phase theta_s0 = pi
// that every --theta-s0 takes as "pi" or a number; typed help placeholders with units;
// `sailtraj --version`; unknown flags named with the subcommand's help and the closest flag;
// the family CSV's angles in degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_parse_hint.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

using cli_test::CliRun;
using cli_test::CliStderr;
using cli_test::FreshTestDir;
using cli_test::Has;
using cli_test::Sailtraj;

// The last CSV row of a `propagate` output as numbers (t, x, y, z, vx, vy, vz, ...).
std::vector<double> LastRow(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<double> v;
  std::stringstream ss(last);
  for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
  return v;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string StateArg(const State6d& x) {
  std::string s;
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + Num(x(i));
  return s;
}

TEST(CliConventions, PropagateOfAnSsoStateFollowsTheSsoWithTheDefaultSunPhase) {
  const auto dir = FreshTestDir("sailtraj_cli_conv");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const OrbitTable o = ReadOrbitFile(sso);
  ASSERT_EQ(o.model.theta_s0, std::numbers::pi);
  // An eighth of the period from the tip, under the orbit's own law (cone -35.26 deg).
  const int k = 50;
  const std::string base =
      "propagate --state " + StateArg(o.x[0]) + " --t0 0 --tf " + Num(o.t[k]) +
      " --a0 0.1 --steering cone-clock:" + Num(o.cone * 180.0 / std::numbers::pi) + ",0 --out ";
  auto miss = [&](const std::string& extra, const std::string& name) {
    const std::string csv = (dir / name).string();
    const CliRun r = Sailtraj(base + csv + extra);
    EXPECT_EQ(r.status, 0) << extra << "\n" << r.output;
    const std::vector<double> last = LastRow(csv);
    double m = 0;
    for (int i = 0; i < 6; ++i) m = std::max(m, std::abs(last.at(1 + i) - o.x[k](i)));
    return m;
  };
  // The orbit table's states are 1e-10-consistent with the propagation (cli_sso_test).
  const double by_default = miss("", "default.csv");
  EXPECT_LT(by_default, 1e-8);
  EXPECT_EQ(miss(" --theta-s0 pi", "pi.csv"), by_default);  // "pi" is the default, bit for bit
  EXPECT_GT(miss(" --theta-s0 0", "zero.csv"), 1e-3);       // the other Sun phase is far off
}

TEST(CliConventions, EveryThetaS0TakesPiAndNumbersWithOneDefault) {
  const auto dir = FreshTestDir("sailtraj_cli_conv");
  const std::string sol = (dir / "c.json").string();
  const std::string ivp =
      "collocate --state 1.12,0,0.1,0,0.2,0 --t0 0 --tf 1 --a0 0.1 "
      "--steering cone-clock:35.26,90 --segments 8 --out " +
      sol;
  for (const std::string flag : {"", " --theta-s0 pi", " --theta-s0 3.141592653589793"}) {
    const CliRun r = Sailtraj(ivp + flag);
    ASSERT_EQ(r.status, 0) << flag << "\n" << r.output;
    EXPECT_EQ(ReadSolutionFile(sol).model.theta_s0, std::numbers::pi) << flag;
  }
  ASSERT_EQ(Sailtraj(ivp + " --theta-s0 0.5").status, 0);  // any finite angle
  EXPECT_EQ(ReadSolutionFile(sol).model.theta_s0, 0.5);
  ASSERT_EQ(Sailtraj(ivp + " --theta-s0 0").status, 0);
  EXPECT_EQ(ReadSolutionFile(sol).model.theta_s0, 0.0);
  // Bad values exit 2 naming the flag, on every command that takes it.
  for (const std::string& cmd :
       {"propagate --state 1.12,0,0.1,0,0.2,0 --t0 0 --tf 1 --out " + (dir / "p.csv").string(), ivp,
        "sso --out " + (dir / "s.json").string(),
        "family --a0-max 0.02 --out " + (dir / "f.csv").string()}) {
    const CliRun r = Sailtraj(cmd + " --theta-s0 pie");
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, "--theta-s0: 'pie'")) << cmd << "\n" << r.output;
    // The help of each gives the unit, the text 'pi' and the default.
    const CliRun h = Sailtraj(cmd.substr(0, cmd.find(' ')) + " --help");
    EXPECT_TRUE(Has(h.output, "--theta-s0 RAD|pi")) << h.output;
    EXPECT_TRUE(Has(h.output, "[rad]")) << h.output;
    EXPECT_TRUE(Has(h.output, "default pi") || Has(h.output, "pi (default")) << h.output;
  }
  // The orbit commands keep their multiple-of-pi restriction.
  const CliRun s = Sailtraj("sso --theta-s0 0.5 --out " + (dir / "s.json").string());
  EXPECT_EQ(s.status, 2) << s.output;
  EXPECT_EQ(cli::ParseSunPhase("--theta-s0", "pi"), std::numbers::pi);
  EXPECT_EQ(cli::ParseSunPhase("--theta-s0", "-2.5"), -2.5);
}

TEST(CliConventions, HelpShowsTypedPlaceholdersNotText) {
  for (const char* cmd : {"propagate", "elements", "collocate", "sso", "family", "mass", "losl-map",
                          "transfer", "pair", "batch", "verify", "export", "optimize"}) {
    const CliRun r = Sailtraj(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_FALSE(Has(r.output, "TEXT")) << cmd << "\n" << r.output;
    EXPECT_FALSE(Has(r.output, " INT")) << cmd << "\n" << r.output;
    EXPECT_FALSE(Has(r.output, "FLOAT")) << cmd << "\n" << r.output;
  }
  const CliRun t = Sailtraj("transfer --help");
  for (const char* what : {"--guess N", "--sso FILE", "--arrival-phase FRACTION", "--out FILE"})
    EXPECT_TRUE(Has(t.output, what)) << what << "\n" << t.output;
  const CliRun p = Sailtraj("propagate --help");
  for (const char* what : {"--t0 TU", "--a0 DU/TU^2", "--stop-earth-altitude KM",
                           "--max-earth-distance DU", "--state X,Y,Z,VX,VY,VZ"})
    EXPECT_TRUE(Has(p.output, what)) << what << "\n" << p.output;
}

TEST(CliConventions, VersionPrintsTheProjectVersion) {
  // The version of project(sailtraj VERSION X.Y.Z) in the top-level CMakeLists.txt.
  std::ifstream in(std::string(SAILTRAJ_SOURCE_DIR) + "/CMakeLists.txt");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string cmake = text.str();
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(sailtraj VERSION ([0-9.]+))")));
  const CliRun r = Sailtraj("--version", CliStderr::kSeparate);
  EXPECT_EQ(r.status, 0) << r.output << r.err;
  EXPECT_EQ(r.output, "sailtraj " + m[1].str() + "\n");
  EXPECT_TRUE(std::regex_match(r.output, std::regex(R"(sailtraj [0-9]+\.[0-9]+\.[0-9]+\n)")));
}

TEST(CliConventions, AnUnknownFlagNamesItTheSubcommandsHelpAndTheClosestFlag) {
  const std::string out = cli_test::TempPath("sailtraj_cli_conv", "never.json");
  const CliRun r = Sailtraj("transfer --guesss 52 --out " + out, CliStderr::kSeparate);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(Has(r.err, "unknown flag --guesss")) << r.err;
  EXPECT_TRUE(Has(r.err, "did you mean --guess?")) << r.err;
  EXPECT_TRUE(Has(r.err, "sailtraj transfer --help")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Too far from every flag: no suggestion, still the subcommand's help.
  const CliRun far = Sailtraj("propagate --zzzzzz 1 --out " + out, CliStderr::kSeparate);
  EXPECT_EQ(far.status, 2) << far.err;
  EXPECT_TRUE(Has(far.err, "unknown flag --zzzzzz")) << far.err;
  EXPECT_FALSE(Has(far.err, "did you mean")) << far.err;
  EXPECT_TRUE(Has(far.err, "sailtraj propagate --help")) << far.err;
  // A negative number is a value, not a flag.
  const CliRun neg =
      Sailtraj("propagate --state 1.1,0,0,0,0,0 --t0 0 --tf -1 --steerin off --out " + out,
               CliStderr::kSeparate);
  EXPECT_EQ(neg.status, 2) << neg.err;
  EXPECT_TRUE(Has(neg.err, "did you mean --steering?")) << neg.err;
  EXPECT_FALSE(Has(neg.err, "unknown flag -1")) << neg.err;
  // No subcommand at all: the top-level hint.
  const CliRun none = Sailtraj("--bogus", CliStderr::kSeparate);
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_TRUE(Has(none.err, "sailtraj --help")) << none.err;
  EXPECT_EQ(cli::EditDistance("--guesss", "--guess"), 1);
  EXPECT_EQ(cli::EditDistance("--gues", "--guess"), 1);
  EXPECT_EQ(cli::EditDistance("--sos", "--sso"), 2);
  EXPECT_EQ(cli::EditDistance("", "abc"), 3);
}

TEST(CliConventions, FamilyCsvGivesTheConeInDegrees) {
  const std::string path = cli_test::TempPath("sailtraj_cli_conv", "fam.csv");
  const CliRun r = Sailtraj("family --a0-max 0.02 --steps 1 --out " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.rfind("param_a0,a0,cone_deg,theta_s0,period,", 0), 0u) << header;
  std::stringstream ss(row);
  std::string f;
  for (int k = 0; k < 3; ++k) std::getline(ss, f, ',');
  EXPECT_NEAR(std::stod(f), -35.26, 1e-9) << row;  // the --alpha-deg default
  std::getline(ss, f, ',');
  EXPECT_DOUBLE_EQ(std::stod(f), std::numbers::pi) << row;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sailtraj
