// End-to-end tests of `sailtraj ephemeris`: the CSV's rows and columns on stdout and in --out,
// --help's units, and exit status 2 naming the field and the value, with nothing written, for a
// malformed date, an epoch outside the ephemeris range and a span <= 0.
#include <gtest/gtest.h>

#include <cmath>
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

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(CliEphemeris, PrintsTheSunAndTheMoonAsCsv) {
  const CliRun r = Sailtraj("ephemeris --epoch 2027-03-15T00:00:00 --days 2 --step-hours 12",
                            cli_test::CliStderr::kSeparate);
  ASSERT_EQ(r.status, 0) << r.output << r.err;
  const std::vector<std::string> lines = Lines(r.output);
  ASSERT_EQ(lines.size(), 6u) << r.output;  // header + 0, 12, 24, 36, 48 h
  EXPECT_EQ(lines[0].rfind("utc,tt_jd,sun_x_km,", 0), 0u) << lines[0];
  EXPECT_TRUE(Has(lines[0], ",earth_moon_km,sun_distance_au")) << lines[0];
  EXPECT_EQ(lines[1].rfind("2027-03-15T00:00:00.000,2461479.50080074,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[5].rfind("2027-03-17T00:00:00.000,", 0), 0u) << lines[5];
  // The last two columns: the Moon between 356,000 and 407,000 km, the Sun ~0.995 AU in March.
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<double> v;
    std::stringstream ss(lines[i]);
    std::string item;
    std::getline(ss, item, ',');  // utc
    while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
    ASSERT_EQ(v.size(), 15u) << lines[i];
    EXPECT_GT(v[13], 356000.0);
    EXPECT_LT(v[13], 407000.0);
    EXPECT_NEAR(v[14], 0.995, 0.003);
    EXPECT_NEAR(std::hypot(v[7], v[8], v[9]), v[13], 1e-2);
  }
}

TEST(CliEphemeris, WritesOutOnlyWhenComplete) {
  const std::string out = cli_test::TempPath("cli_ephemeris_test", "sun_moon.csv");
  const CliRun r =
      Sailtraj("ephemeris --epoch 2027-06-21T00:00:00 --days 1 --step-hours 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "25 rows from 2027-06-21T00:00:00.000 to 2027-06-22T00:00:00.000"))
      << r.output;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(Lines(text.str()).size(), 26u);
  std::filesystem::remove(out);
}

TEST(CliEphemeris, HelpStatesTheUnitsAndTheRange) {
  const CliRun h = Sailtraj("ephemeris --help");
  ASSERT_EQ(h.status, 0) << h.output;
  for (const char* s : {"GCRS", "km, km/s", "--step-hours HOURS", "[hours]", "[days]",
                        "1960-01-01T00:00:00", "2100-01-01T00:00:00", "UTC -> TAI -> TT"})
    EXPECT_TRUE(Has(h.output, s)) << s << "\n" << h.output;
}

TEST(CliEphemeris, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  const std::string dir = cli_test::TempPath("cli_ephemeris_test", "bad");
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/e.csv";
  const struct {
    std::string args, message;
  } rows[] = {
      {"--epoch 2027-13-01T00:00:00",
       "ephemeris.epoch: value \"2027-13-01T00:00:00\" has month 13 outside [1, 12]"},
      {"--epoch 2027-03-15",
       "ephemeris.epoch: value \"2027-03-15\" is not a UTC date YYYY-MM-DDThh:mm:ss[.fff]"},
      {"--epoch 1959-06-01T00:00:00",
       "ephemeris.epoch: value \"1959-06-01T00:00:00\" is outside the ephemeris range "
       "[1960-01-01T00:00:00, 2100-01-01T00:00:00) UTC"},
      {"--epoch 2150-01-01T00:00:00", "ephemeris.epoch: value \"2150-01-01T00:00:00\" is outside"},
      {"--epoch 2099-12-01T00:00:00 --days 40",
       "ephemeris.days: value 40 ends the table at 2100-01-10T00:00:00.000 UTC, outside the "
       "ephemeris range"},
      {"--epoch 2027-03-15T00:00:00 --days 0",
       "ephemeris.days: value 0 is outside (0, 36525] days"},
      {"--epoch 2027-03-15T00:00:00 --days -3",
       "ephemeris.days: value -3 is outside (0, 36525] days"},
      {"--epoch 2027-03-15T00:00:00 --days x", "ephemeris.days: expected a number, got \"x\""},
      {"--epoch 2027-03-15T00:00:00 --step-hours 0",
       "ephemeris.step_hours: value 0 is outside (0, 8784] h"},
      {"--epoch 1960-01-01T00:00:00 --days 36525 --step-hours 0.5",
       "ephemeris.step_hours: value 0.5 gives more than 1000000 rows over 36525 days"},
  };
  for (const auto& row : rows) {
    const CliRun r = Sailtraj("ephemeris " + row.args + " --out " + out);
    EXPECT_EQ(r.status, 2) << row.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, "sailtraj: error: " + row.message)) << row.args << "\n" << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << row.args;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
