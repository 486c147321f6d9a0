// End-to-end tests of `sailtraj sso` and `sailtraj family`: the written orbit file reads back
// and closes, the family CSV has one row per member, bad input exits 2 naming the flag and
// leaves no file, and an impossible continuation step exits 1 with the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

std::string TempPath(const std::string& name) { return cli_test::TempPath("cli_sso_test", name); }

TEST(CliSso, DefaultWritesThePapersOrbit) {
  const std::string path = TempPath("sso.json");
  const CliRun r = Sailtraj("sso --out " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* what : {"periodicity error", "minimum Moon distance", "monodromy eigenvalues",
                           "10 accepted / 0 rejected", "iterations"})
    EXPECT_TRUE(Has(r.output, what)) << "missing '" << what << "' in\n" << r.output;
  const OrbitTable t = ReadOrbitFile(path);
  EXPECT_NEAR(t.period, 4.0 * 3.141592653589793 / 0.9252, 1e-12);
  EXPECT_DOUBLE_EQ(t.model.a0, 0.1);
  EXPECT_EQ(t.revolutions, 3);
  EXPECT_DOUBLE_EQ(t.model.theta_s0, 3.141592653589793);  // the default Sun phase
  EXPECT_EQ(t.t.size(), 401u);
  EXPECT_EQ(t.monodromy_eigenvalues.size(), 6u);
  // Read back, a mid-table state still propagates onto its successor (the file keeps every
  // bit, orbit_io.h); 1e-10 as in sso_test.
  const ConeClockSteering steering(t.cone, t.clock);
  PropagatorOptions po;
  po.rtol = po.atol = 1e-13;
  const SailTrajectory a = PropagateSail(t.model, steering, t.t[200], t.x[200], t.t[201], {}, po);
  ASSERT_EQ(a.status, PropagationStatus::kReachedFinalTime);
  EXPECT_LT((a.x.back() - t.x[201]).lpNorm<Eigen::Infinity>(), 1e-10);
  std::filesystem::remove(path);
}

TEST(CliSso, OtherSunPhaseIsAvailable) {
  const std::string path = TempPath("sso_pi.json");
  const CliRun r = Sailtraj("sso --theta-s0 0 --out " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  const OrbitTable t = ReadOrbitFile(path);
  EXPECT_EQ(t.model.theta_s0, 0.0);
  std::filesystem::remove(path);
}

TEST(CliSso, BadInputExits2NamingTheFlag) {
  const std::string path = TempPath("bad.json");
  struct Case {
    const char* args;
    const char* flag;
  };
  for (const Case& c :
       // The field table's messages (sailtraj.sso's and a mission file's alike).
       {Case{"--a0 -0.1", "a0: value -0.1 is outside [0, 10] DU/TU^2"},
        Case{"--a0 abc", "a0: expected a number, got \"abc\""},
        Case{"--theta-s0 1.0", "--theta-s0"},
        Case{"--alpha-deg 120", "target_orbit.sso.pitch_deg: value 120 is outside [-90, 90] deg"},
        Case{"--periods 1.5", "target_orbit.sso.synodic_periods: expected an integer, got 1.5"},
        Case{"--revolutions 13", "sso.revolutions: value 13 is outside [0, 12]"},
        Case{"--arcs-per-rev 1", "sso.arcs_per_rev: value 1 is outside [2, 1000]"},
        Case{"--samples 10", "target_orbit.sso.samples: value 10 is outside [200, 100000]"}}) {
    const CliRun r = Sailtraj(std::string("sso ") + c.args + " --out " + path);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.flag)) << r.output;
    EXPECT_FALSE(std::filesystem::exists(path)) << c.args;
  }
  const CliRun r = Sailtraj("sso --out /nonexistent-dir/x.json");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--out")) << r.output;
}

TEST(CliSso, NonexistentOrbitExits1) {
  // One synodic period has no natural start (REFERENCE.md: 3.396 TU is below the family).
  const std::string path = TempPath("p1.json");
  const CliRun r = Sailtraj("sso --periods 1 --out " + path);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "no natural L2 vertical Lyapunov orbit")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path));
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(CliFamily, NaturalFamilyOneRowPerMember) {
  const std::string path = TempPath("fam.csv");
  const CliRun r = Sailtraj(
      "family --kind vertical-lyapunov --point L2 --z0-min 0.05 "
      "--z0-max 0.25 --steps 4 --out " +
      path);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto lines = Lines(path);
  ASSERT_EQ(lines.size(), 6u);  // header + 5 members
  EXPECT_EQ(lines[0],
            "param_z0,a0,cone_deg,theta_s0,period,x0,y0,z0,vx0,vy0,vz0,nu1,nu2,nu3,iterations");
  // Periods rise with z0 (REFERENCE.md).
  double last_period = 0.0;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::stringstream ss(lines[i]);
    std::string field, period;
    for (int k = 0; k < 4; ++k) std::getline(ss, field, ',');  // z0, a0, cone_deg, theta_s0
    std::getline(ss, period, ',');
    EXPECT_GT(std::stod(period), last_period) << lines[i];
    last_period = std::stod(period);
  }
  std::filesystem::remove(path);
}

TEST(CliFamily, SailFamilyInA0) {
  const std::string path = TempPath("fama.csv");
  const CliRun r = Sailtraj("family --a0-max 0.02 --steps 2 --out " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto lines = Lines(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("param_a0,a0,cone_deg,theta_s0,period,", 0), 0u) << lines[0];
  std::filesystem::remove(path);
}

TEST(CliFamily, ImpossibleStepExits1) {
  // One step of 0.1 in a0 moves the nodes by ~0.19 > the family-jump bound 0.05, and no
  // smaller step is allowed: the continuation must stop and say why, leaving no file.
  const std::string path = TempPath("famx.csv");
  const CliRun r =
      Sailtraj("family --a0-max 0.1 --steps 1 --max-step 0.1 --min-step 0.1 --out " + path);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "cannot continue a0")) << r.output;
  EXPECT_TRUE(Has(r.output, "max_node_change")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CliFamily, BadInputExits2) {
  const std::string path = TempPath("famb.csv");
  for (const char* args :
       {"--kind halo", "--point L7", "--steps 0", "--a0-max -1", "--z0-min 0.3 --z0-max 0.2"}) {
    const CliRun r = Sailtraj(std::string("family ") + args + " --out " + path);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(path)) << args;
  }
}

}  // namespace
}  // namespace sailtraj
