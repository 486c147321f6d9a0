// End-to-end tests of `sailtraj ephemeris-orbit`: the SSO of `sailtraj sso` continued in the
// ephemeris model, its summary and CSV; --help's units; exit status 2 naming the field and the
// value, with nothing written, for bad dates and options.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

TEST(CliEphemerisOrbit, ContinuesTheSsoAndWritesTheSampledOrbit) {
  const auto dir = cli_test::FreshTestDir("cli_ephemeris_orbit_test");
  const std::string sso = (dir / "sso.json").string(), csv = (dir / "eph.csv").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const CliRun r = Sailtraj("ephemeris-orbit --sso " + sso + " --step-hours 6 --out " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "epoch 2027-03-22T10:19:00.")) << r.output;
  EXPECT_TRUE(Has(r.output, "cone -35.26 deg, clock 0.00 deg")) << r.output;
  EXPECT_TRUE(Has(r.output, "shooting: 33 patch points, Gauss-Newton")) << r.output;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("utc,t_s,patch,x_km,y_km,z_km,vx_km_s,", 0), 0u) << header;
  int rows = 0, patches = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string utc, t, patch;
    std::getline(ss, utc, ',');
    std::getline(ss, t, ',');
    std::getline(ss, patch, ',');
    if (patch != "-1") ++patches;
  }
  EXPECT_EQ(patches, 33);       // 4 periods x 8 + 1
  EXPECT_GT(rows, 4 * 29 * 4);  // every 6 h over four synodic months
  std::filesystem::remove_all(dir);
}

TEST(CliEphemerisOrbit, HelpStatesTheUnits) {
  const CliRun h = Sailtraj("ephemeris-orbit --help");
  ASSERT_EQ(h.status, 0) << h.output;
  for (const char* s : {"--sso ORBIT.json", "[hours]", "km, km/s", "true Sun-sail frame",
                        "2027-03-01T00:00:00", "synodic periods"})
    EXPECT_TRUE(Has(h.output, s)) << s << "\n" << h.output;
}

TEST(CliEphemerisOrbit, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  const auto dir = cli_test::FreshTestDir("cli_ephemeris_orbit_test");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const std::string out_dir = (dir / "out").string();
  std::filesystem::create_directories(out_dir);
  const std::string out = out_dir + "/e.csv";
  const struct {
    std::string args, message;
  } rows[] = {
      {"--epoch 2027-02-30T00:00:00",
       "ephemeris_orbit.epoch: value \"2027-02-30T00:00:00\" has day 30 outside [1, 28]"},
      {"--epoch 2027-03-01", "ephemeris_orbit.epoch: value \"2027-03-01\" is not a UTC date"},
      {"--epoch 2150-01-01T00:00:00",
       "ephemeris_orbit.epoch: value \"2150-01-01T00:00:00\" is outside the ephemeris range"},
      {"--epoch 2099-11-01T00:00:00",
       "ephemeris_orbit.epoch: value \"2099-11-01T00:00:00\" needs the ephemeris from 600 s "
       "before it to 157.6 days after it (the Moon's acceleration, a 31-day search and 4 "
       "synodic periods), which leaves the ephemeris range [1960-01-01T00:00:00, "
       "2100-01-01T00:00:00) UTC"},
      {"--epoch 1960-01-01T00:00:00",
       "ephemeris_orbit.epoch: value \"1960-01-01T00:00:00\" needs the ephemeris from 600 s "
       "before it"},
      {"--periods 3", "ephemeris_orbit.periods: value 3 is outside [4, 36]"},
      {"--periods x", "ephemeris_orbit.periods: expected an integer, got \"x\""},
      {"--patches 2", "ephemeris_orbit.patches: value 2 is outside [4, 64]"},
      {"--step-hours 0", "ephemeris_orbit.step_hours: value 0 is outside (0, 24] h"},
      {"--patch-epochs moon",
       "ephemeris_orbit.patch_epochs: value \"moon\" is not one of sun-angle, time"},
      {"--member best", "ephemeris_orbit.member: value \"best\" is not one of min-norm, nearest"},
  };
  for (const auto& row : rows) {
    const CliRun r = Sailtraj("ephemeris-orbit --sso " + sso + " " + row.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << row.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, "sailtraj: error: " + row.message)) << row.args << "\n" << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(out_dir)) << row.args;
  }
  const CliRun missing =
      Sailtraj("ephemeris-orbit --sso " + (dir / "none.json").string() + " --out " + out);
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_TRUE(Has(missing.output, "sailtraj: error: --sso: ")) << missing.output;
  EXPECT_TRUE(std::filesystem::is_empty(out_dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
