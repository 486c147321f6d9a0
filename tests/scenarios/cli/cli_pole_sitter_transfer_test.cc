// End-to-end tests of `sailtraj pole-sitter-transfer`: exit 2 naming the field and the value on
// bad input with nothing written (every flag goes through the field table), and the short
// transfer's file with a coarse refinement (the figures are the library test's).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

TEST(CliPoleSitterTransfer, BadInputIsRefusedAndNothingIsWritten) {
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_pole_sitter_transfer_test");
  const std::string out = (dir / "never.json").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{"--window medium", "window: value \"medium\" is not one of short"},
        Case{"--beta0 1.5", "beta0: value 1.5"}, Case{"--beta0 -0.1", "beta0: value -0.1"},
        Case{"--beta0 x", "beta0"}, Case{"--beta0 0.05", "beta0: value 0.05"},
        Case{"--t-max-n 0", "t_max_n: value 0"}, Case{"--t-max-n -0.24", "t_max_n: value -0.24"},
        Case{"--weight -1", "weight: value -1"}, Case{"--segments 3", "segments: value 3"},
        Case{"--isp-s 0", "isp_s: value 0"}}) {
    const CliRun r = Sailtraj("pole-sitter-transfer " + c.args + " --quiet --out " + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.message)) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

TEST(CliPoleSitterTransfer, ShortTransferWritesAVerifiedFile) {
  const std::filesystem::path dir = cli_test::FreshTestDir("cli_pole_sitter_transfer_test");
  const std::string out = (dir / "short.json").string();
  // A coarse refinement (switches to 1e-2 of the transfer, J settled to 1e-4): ~20 s.
  const CliRun r = Sailtraj(
      "pole-sitter-transfer --window short --switch-resolution 1e-2 --objective-tolerance 1e-4 "
      "--out " +
      out);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* v : {"mesh 40 segments: converged", "verified yes", "propellant "})
    EXPECT_TRUE(Has(r.output, v)) << v << "\n" << r.output;
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "sailtraj.pole_sitter_transfer.v1");
  const auto& s = j["summary"];
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_TRUE(s["verified"].get<bool>());
  EXPECT_LE(s["max_segment_error"].get<double>(), 1e-9);
  // The history's mass ends at the summary's final mass; the node count matches the segments.
  EXPECT_EQ(j["history"]["t_days"].size(), s["segments"].get<size_t>() + 1);
  EXPECT_DOUBLE_EQ(j["history"]["mass_kg"].back().get<double>(), s["final_mass_kg"].get<double>());
  EXPECT_NEAR(s["start_mass_kg"].get<double>() - s["final_mass_kg"].get<double>(),
              s["propellant_kg"].get<double>(), 1e-9);
}

}  // namespace
