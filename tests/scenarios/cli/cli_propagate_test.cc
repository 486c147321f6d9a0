// End-to-end tests of `sailtraj propagate`: a periodic orbit closes in the written CSV
// whose last row is exactly at TF; backward sail propagation; stop events; a numerical
// failure exits 1 and keeps the file; every kind of bad input exits 2 and leaves no file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/cli_test_util.h"

namespace {

namespace fs = std::filesystem;
namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

class CliPropagate : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_test::FreshTestDir("cli_propagate_test"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Out(const std::string& name = "traj.csv") const { return (dir_ / name).string(); }
  bool DirEmpty() const { return fs::is_empty(dir_); }

  struct Csv {
    std::string header;
    std::vector<std::vector<double>> rows;
  };
  static Csv ReadCsv(const std::string& path) {
    Csv c;
    std::ifstream in(path);
    std::getline(in, c.header);
    std::string line;
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::stringstream ss(line);
      std::string item;
      while (std::getline(ss, item, ',')) row.push_back(std::stod(item));
      c.rows.push_back(row);
    }
    return c;
  }

  fs::path dir_;
};

constexpr const char* kHeader = "t,x,y,z,vx,vy,vz,nx,ny,nz";
// REFERENCE.md, vz0 = 0.30 member of the L2 vertical Lyapunov family.
constexpr const char* kLyapunovState = "1.132718797987354,0,0,0,-0.063655747270531,0.30";
constexpr const char* kLyapunovPeriod = "3.724990786036";

TEST_F(CliPropagate, PeriodicOrbitClosesAndLastRowIsAtTf) {
  const CliRun r = Sailtraj(std::string("propagate --state ") + kLyapunovState + " --t0 0 --tf " +
                            kLyapunovPeriod + " --rtol 1e-13 --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "reached-final-time")) << r.output;
  EXPECT_TRUE(Has(r.output, "days")) << r.output;
  const Csv c = ReadCsv(Out());
  EXPECT_EQ(c.header, kHeader);
  ASSERT_GT(c.rows.size(), 10u);
  for (const auto& row : c.rows) {
    ASSERT_EQ(row.size(), 10u);
    EXPECT_EQ(row[7], 0.0);  // sail off: zero normal
    EXPECT_EQ(row[8], 0.0);
    EXPECT_EQ(row[9], 0.0);
  }
  // %.17g round-trips doubles: the last time is TF exactly.
  EXPECT_EQ(c.rows.back()[0], std::stod(kLyapunovPeriod));
  EXPECT_EQ(c.rows.front()[0], 0.0);
  // Closure after one period: REFERENCE.md measures 4e-12 at rtol 1e-13; 1e-9 bound.
  double err = 0;
  const std::vector<double> x0 = {1.132718797987354, 0, 0, 0, -0.063655747270531, 0.30};
  for (int i = 0; i < 6; ++i) err += std::pow(c.rows.back()[1 + i] - x0[i], 2);
  EXPECT_LT(std::sqrt(err), 1e-9);
  for (size_t k = 1; k < c.rows.size(); ++k) EXPECT_GT(c.rows[k][0], c.rows[k - 1][0]);
}

TEST_F(CliPropagate, BackwardSailPropagation) {
  const CliRun r = Sailtraj(std::string("propagate --state ") + kLyapunovState +
                            " --t0 1 --tf -2.5 --a0 0.1 --theta-s0 0.5 "
                            "--steering cone-clock:-35.26,0 --out " +
                            Out());
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = ReadCsv(Out());
  EXPECT_EQ(c.rows.front()[0], 1.0);
  EXPECT_EQ(c.rows.back()[0], -2.5);
  for (size_t k = 1; k < c.rows.size(); ++k) EXPECT_LT(c.rows[k][0], c.rows[k - 1][0]);
  for (const auto& row : c.rows) {
    // Unit normal; its component along the incoming radiation r43_hat = -r4_hat
    // (Eq. 13) is cos(35.26 deg).
    const double ang = sailtraj::kOmegaSun * row[0] + 0.5;
    const double nx = row[7], ny = row[8], nz = row[9];
    EXPECT_NEAR(std::sqrt(nx * nx + ny * ny + nz * nz), 1.0, 1e-15);
    EXPECT_NEAR(-std::cos(ang) * nx + std::sin(ang) * ny, std::cos(35.26 * sailtraj::kDegToRad),
                1e-14);
  }
  // Forward from the backward end returns to the start (through the CLI's %.17g text).
  const Csv& b = c;
  std::ostringstream st;
  st.precision(17);
  for (int i = 1; i <= 6; ++i) st << (i > 1 ? "," : "") << b.rows.back()[i];
  const CliRun f = Sailtraj("propagate --state " + st.str() +
                            " --t0 -2.5 --tf 1 --a0 0.1 --theta-s0 0.5 "
                            "--steering cone-clock:-35.26,0 --out " +
                            Out("fwd.csv"));
  ASSERT_EQ(f.status, 0) << f.output;
  const Csv fc = ReadCsv(Out("fwd.csv"));
  const std::vector<double> x0 = {1.132718797987354, 0, 0, 0, -0.063655747270531, 0.30};
  double err = 0;
  for (int i = 0; i < 6; ++i) err += std::pow(fc.rows.back()[1 + i] - x0[i], 2);
  // 3.5 TU each way at rtol 1e-12 on an unstable orbit: 1e-9.
  EXPECT_LT(std::sqrt(err), 1e-9);
}

TEST_F(CliPropagate, StopsAtEarthAltitudeEvent) {
  // Radial fall from 0.05 DU above the Earth's centre (x = -mu + 0.05).
  const CliRun r = Sailtraj(
      "propagate --state -0.01215,0,0.05,0,0,0 --t0 0 --tf 5 "
      "--stop-earth-altitude 250 --max-earth-distance 2 --out " +
      Out());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "status: event")) << r.output;
  EXPECT_TRUE(Has(r.output, "Earth altitude below 250 km")) << r.output;
  const Csv c = ReadCsv(Out());
  const auto& last = c.rows.back();
  const double dx = last[1] + sailtraj::kMuEarthMoon;
  const double alt_km =
      std::sqrt(dx * dx + last[2] * last[2] + last[3] * last[3]) * sailtraj::kLengthUnitKm -
      sailtraj::kEarthRadiusKm;
  // Event time to 1e-12 TU at ~1.3 DU/TU: altitude to ~5e-7 km.
  EXPECT_NEAR(alt_km, 250.0, 1e-5);
  EXPECT_LT(last[0], 5.0);
}

TEST_F(CliPropagate, StopsAtMoonAltitudeEvent) {
  // Start 20,000 km above the Moon at rest in the synodic frame: it falls in.
  const double x =
      1 - sailtraj::kMuEarthMoon + (sailtraj::kMoonRadiusKm + 20000.0) / sailtraj::kLengthUnitKm;
  std::ostringstream st;
  st.precision(17);
  st << x << ",0,0,0,0,0";
  const CliRun r = Sailtraj("propagate --state " + st.str() +
                            " --t0 0 --tf 10 --stop-moon-altitude 100 --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "Moon altitude below 100 km")) << r.output;
  const auto csv = ReadCsv(Out());  // a named copy: rows.back() of a temporary would dangle
  const auto& last = csv.rows.back();
  const double dx = last[1] - (1 - sailtraj::kMuEarthMoon);
  EXPECT_NEAR(std::sqrt(dx * dx + last[2] * last[2] + last[3] * last[3]) * sailtraj::kLengthUnitKm -
                  sailtraj::kMoonRadiusKm,
              100.0, 1e-5);
}

TEST_F(CliPropagate, NumericalFailureExitsOneAndKeepsFile) {
  // Exactly at the Earth's centre the right-hand side is 0/0.
  const CliRun r = Sailtraj("propagate --state -0.01215,0,0,0,0,0 --t0 0 --tf 1 --out " + Out());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "non-finite")) << r.output;
  EXPECT_TRUE(fs::exists(Out())) << r.output;
  EXPECT_EQ(ReadCsv(Out()).header, kHeader);
  // Max steps reached.
  const CliRun m = Sailtraj(std::string("propagate --state ") + kLyapunovState +
                            " --t0 0 --tf 30 --max-steps 5 --out " + Out("m.csv"));
  EXPECT_EQ(m.status, 1) << m.output;
  EXPECT_TRUE(Has(m.output, "max-steps")) << m.output;
  EXPECT_TRUE(fs::exists(Out("m.csv")));
}

TEST_F(CliPropagate, BadInputExitsTwoAndWritesNothing) {
  const std::string good = std::string("--state ") + kLyapunovState + " --t0 0 --tf 1 ";
  struct Case {
    std::string args, must_name;
  };
  const std::vector<Case> cases = {
      {"--state 1,2,3,4,5 --t0 0 --tf 1", "--state"},
      {"--state 1,2,3,4,5,6,7 --t0 0 --tf 1", "--state"},
      {"--state 1,2,nan,4,5,6 --t0 0 --tf 1", "nan"},
      {"--state 1,2,3,4,x,6 --t0 0 --tf 1", "'x'"},
      {"--state 1.1,0,0,0,0,0 --t0 0.5 --tf 0.5", "--tf"},
      // The field table's messages (sailtraj.propagate's alike).
      {good + "--rtol 0", "propagate.rtol: value 0 is outside (0, 1)"},
      {good + "--rtol -1e-9", "propagate.rtol: value -1e-9 is outside (0, 1)"},
      {good + "--rtol inf", "propagate.rtol: value inf is outside (0, 1)"},
      {std::string("--state ") + kLyapunovState + " --t0 0 --tf 2e6",
       "tf: value 2e6 is outside [-1e+06, 1e+06] TU"},
      {good + "--steering sideways", "sideways"},
      {good + "--steering cone-clock:120,0", "120"},
      {good + "--steering cone-clock:30", "cone-clock:30"},
      {good + "--a0 -0.1", "a0: value -0.1 is outside [0, 10] DU/TU^2"},
      {good + "--theta-s0 nan", "--theta-s0"},
      {good + "--stop-earth-altitude -5",
       "propagate.stop_earth_altitude_km: value -5 is outside [0, 1e+06] km"},
      {good + "--stop-moon-altitude abc",
       "propagate.stop_moon_altitude_km: expected a number, got \"abc\""},
      {good + "--max-earth-distance 0",
       "propagate.max_earth_distance: value 0 is outside (0, 1000] DU"},
      {good + "--max-steps 2.5", "propagate.max_steps: expected an integer, got 2.5"},
      {good + "--max-steps 0", "propagate.max_steps: value 0 is outside [1, 2000000000]"},
      {"--state 1,0,0,0,0,0 --tf 1", "--t0"},
  };
  for (const Case& c : cases) {
    const CliRun r = Sailtraj("propagate " + c.args + " --out " + Out());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.must_name)) << c.args << "\n" << r.output;
    EXPECT_TRUE(DirEmpty()) << c.args;
  }
  // Unwritable output path.
  const CliRun r = Sailtraj("propagate " + good + "--out " + (dir_ / "no/such/dir/x.csv").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--out")) << r.output;
  EXPECT_TRUE(DirEmpty());
  // Missing --out.
  EXPECT_EQ(Sailtraj("propagate " + good).status, 2);
}

// --from-orbit: the SSO file of tests/data (theta_s0 = 0, 400 intervals over two synodic
// periods). Its model and cone-clock law are the defaults, so one period from phase 0 closes.
const std::string kSsoFile =
    std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json";

TEST_F(CliPropagate, FromOrbitPhaseZeroClosesAfterOnePeriod) {
  const sailtraj::OrbitTable orbit = sailtraj::ReadOrbitFile(kSsoFile);
  std::ostringstream tf;
  tf.precision(17);
  tf << orbit.period;
  const CliRun r = Sailtraj("propagate --from-orbit " + kSsoFile + " --phase 0 --tf " + tf.str() +
                            " --rtol 1e-13 --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = ReadCsv(Out());
  ASSERT_GT(c.rows.size(), 10u);
  EXPECT_EQ(c.rows.front()[0], 0.0);  // --t0 defaults to phase * period
  EXPECT_EQ(c.rows.back()[0], orbit.period);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(c.rows.front()[1 + i], orbit.x[0](i)) << i;
  // The orbit's steering is on: the synodic normal of the pitched law is not zero.
  EXPECT_NEAR(std::hypot(c.rows.front()[7], c.rows.front()[8], c.rows.front()[9]), 1.0, 1e-12);
  // Closure to the orbit's accuracy: the monodromy eigenvalue of this file is 3.2e6, so the
  // integration error (rtol 1e-13) grows to measured 8.6e-9 DU over the period (1.4e-7 at
  // rtol 1e-12); bound 1e-7.
  double err = 0;
  for (int i = 0; i < 6; ++i) err = std::max(err, std::abs(c.rows.back()[1 + i] - orbit.x[0](i)));
  std::cout << "SSO from phase 0 after one period: max |x(P) - x(0)| = " << err << " DU\n";
  EXPECT_LT(err, 1e-7);
}

TEST_F(CliPropagate, FromOrbitHalfPhaseStartsAtTheTablesHalfPeriodState) {
  const sailtraj::OrbitTable orbit = sailtraj::ReadOrbitFile(kSsoFile);
  const size_t half = (orbit.t.size() - 1) / 2;  // 400 intervals: t[200] = P/2 (to rounding)
  ASSERT_NEAR(orbit.t[half], 0.5 * orbit.period, 1e-12);
  const CliRun r =
      Sailtraj("propagate --from-orbit " + kSsoFile + " --phase 0.5 --tf 7 --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = ReadCsv(Out());
  ASSERT_GE(c.rows.size(), 2u);
  EXPECT_EQ(c.rows.front()[0], 0.5 * orbit.period);
  // Within an ulp of t[200] OrbitStateAt takes one Euler step (orbit_state_at.cc): 1e-15.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(c.rows.front()[1 + i], orbit.x[half](i), 1e-12) << i;
  // Flags override the orbit's model: --a0 0 --steering off is ballistic from the same state.
  const CliRun off =
      Sailtraj("propagate --from-orbit " + kSsoFile +
               " --phase 0.5 --t0 0 --tf 0.5 --a0 0 --steering off --out " + Out("off.csv"));
  ASSERT_EQ(off.status, 0) << off.output;
  const Csv o = ReadCsv(Out("off.csv"));
  EXPECT_EQ(o.rows.front()[0], 0.0);  // --t0 given: the start time
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(o.rows.front()[1 + i], orbit.x[half](i), 1e-12) << i;
  EXPECT_EQ(o.rows.front()[7], 0.0);
}

TEST_F(CliPropagate, FromOrbitBadInputExitsTwoNamingTheFlags) {
  const std::string orbit = " --from-orbit " + kSsoFile + " --tf 1";
  struct Case {
    std::string args, must_name;
  };
  const std::vector<Case> cases = {
      {std::string("--state ") + kLyapunovState + " --t0 0" + orbit, "--state, --from-orbit"},
      {"--t0 0 --tf 1", "--state, --from-orbit"},
      {orbit + " --phase 1", "orbit_start.phase: value 1 is outside [0, 1)"},
      {orbit + " --phase -0.1", "orbit_start.phase: value -0.1 is outside [0, 1)"},
      {orbit + " --phase half", "orbit_start.phase: expected a number, got \"half\""},
      {std::string("--state ") + kLyapunovState + " --t0 0 --tf 1 --phase 0.5", "--phase"},
      {" --from-orbit " + Out("missing.json") + " --tf 1", "--from-orbit"},
  };
  for (const Case& c : cases) {
    const CliRun r = Sailtraj("propagate " + c.args + " --out " + Out());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.must_name)) << c.args << "\n" << r.output;
    EXPECT_TRUE(DirEmpty()) << c.args;
  }
  const CliRun help = Sailtraj("propagate --help");
  for (const char* s : {"--from-orbit", "sailtraj.orbit.v1", "--phase", "[0, 1)", "PHASE * period"})
    EXPECT_TRUE(Has(help.output, s)) << s;
}

TEST_F(CliPropagate, HelpExplainsFlagsWithUnits) {
  const CliRun r = Sailtraj("propagate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s :
       {"--state", "[DU, DU/TU]", "--t0", "[TU]", "--a0", "[DU/TU^2]", "--theta-s0", "[rad]",
        "--steering", "cone-clock:ALPHA_DEG,DELTA_DEG", "--stop-earth-altitude", "[km]",
        "--stop-moon-altitude", "--max-earth-distance", "[DU]", "--rtol", "--out"})
    EXPECT_TRUE(Has(r.output, s)) << s;
}

}  // namespace
