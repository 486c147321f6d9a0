// End-to-end tests of `sailtraj family --member K --orbit-out FILE`: the written orbit file
// reads back (sailtraj.orbit.v1) with the period, tip state and model of CSV row K, and it
// starts `propagate --from-orbit`; bad --member/--orbit-out input exits 2 leaving no file.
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

namespace sailtraj {
namespace {

namespace fs = std::filesystem;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

// The data rows of a family CSV (header dropped).
std::vector<std::vector<double>> Rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, ',');) row.push_back(std::stod(item));
    rows.push_back(row);
  }
  return rows;
}

class CliFamilyMember : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = cli_test::FreshTestDir("cli_family_test"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// CSV columns: param, a0, cone_deg, theta_s0, period, x0..vz0 (5-10), nu1..nu3, iterations.
void ExpectMemberMatchesRow(const OrbitTable& orbit, const std::vector<double>& row) {
  ASSERT_EQ(row.size(), 15u);
  // The CSV is written with 17 digits, the orbit file in shortest round-trip form: the same
  // doubles.
  EXPECT_EQ(orbit.model.a0, row[1]);
  EXPECT_NEAR(orbit.cone * kRadToDeg, row[2], 1e-12);  // the CSV column is cone_deg
  EXPECT_EQ(orbit.model.theta_s0, row[3]);
  EXPECT_EQ(orbit.period, row[4]);
  EXPECT_EQ(orbit.t.front(), 0.0);
  EXPECT_EQ(orbit.t.back(), orbit.period);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(orbit.x.front()(j), row[5 + j]) << j;
}

TEST_F(CliFamilyMember, NaturalMemberIsWrittenAsAnOrbitFile) {
  const CliRun r = Sailtraj("family --z0-min 0.05 --z0-max 0.25 --steps 4 --member 2 --orbit-out " +
                            Path("m2.json") + " --out " + Path("fam.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "wrote member 2")) << r.output;
  const auto rows = Rows(Path("fam.csv"));
  ASSERT_EQ(rows.size(), 5u);
  const OrbitTable orbit = ReadOrbitFile(Path("m2.json"));
  EXPECT_EQ(orbit.t.size(), 401u);
  ExpectMemberMatchesRow(orbit, rows[2]);
  EXPECT_NEAR(orbit.x.front()(2), 0.15, 1e-12);  // the label: tip height z0 [DU]
  // The file starts `propagate --from-orbit`; one period returns to the tip (natural L2
  // vertical Lyapunov orbits are mildly unstable: measured ~1e-11, bound 1e-8).
  std::ostringstream tf;
  tf.precision(17);
  tf << orbit.period;
  const CliRun p = Sailtraj("propagate --from-orbit " + Path("m2.json") + " --tf " + tf.str() +
                            " --rtol 1e-13 --out " + Path("p.csv"));
  ASSERT_EQ(p.status, 0) << p.output;
  const std::vector<double> v = cli_test::LastCsvRow(Path("p.csv"));
  ASSERT_EQ(v.size(), 10u);
  double err = 0;
  for (int j = 0; j < 6; ++j) err = std::max(err, std::abs(v[1 + j] - orbit.x.front()(j)));
  std::cout << "member 2 after one period: max |x(P) - x(0)| = " << err << " DU\n";
  EXPECT_LT(err, 1e-8);
}

TEST_F(CliFamilyMember, SailMemberKeepsTheModelAndSteering) {
  const CliRun r = Sailtraj("family --a0-max 0.02 --steps 2 --member 1 --orbit-out " +
                            Path("s1.json") + " --out " + Path("fam.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = Rows(Path("fam.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const OrbitTable orbit = ReadOrbitFile(Path("s1.json"));
  ExpectMemberMatchesRow(orbit, rows[1]);
  EXPECT_NEAR(orbit.model.a0, 0.01, 1e-15);
  EXPECT_NEAR(orbit.cone * kRadToDeg, -35.26, 1e-9);
}

TEST_F(CliFamilyMember, BadMemberInputExitsTwoAndWritesNothing) {
  const std::string base = "family --z0-min 0.05 --z0-max 0.25 --steps 4 --out " + Path("f.csv");
  struct Case {
    std::string args, must_name;
  };
  for (const Case& c : std::vector<Case>{
           {" --member 2", "--member, --orbit-out"},
           {" --orbit-out " + Path("m.json"), "--member, --orbit-out"},
           {" --member 5 --orbit-out " + Path("m.json"), "--member: '5'"},
           {" --member -1 --orbit-out " + Path("m.json"),
            "family.member: value -1 is outside [0, 100000]"},
           {" --member two --orbit-out " + Path("m.json"),
            "family.member: expected an integer, got \"two\""},
           {" --member 1 --orbit-out " + Path("no/such/dir/m.json"), "--orbit-out"},
       }) {
    const CliRun r = Sailtraj(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.must_name)) << c.args << "\n" << r.output;
    EXPECT_TRUE(fs::is_empty(dir_)) << c.args;
  }
}

}  // namespace
}  // namespace sailtraj
