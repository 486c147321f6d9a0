// `sailtraj batch` designs each problem once (D96): the guesses that repeat an earlier one's
// problem take its design, record it as their own and say so (same_problem_as), and the
// summary says how many of the counted guesses they are. With --resume a repeat whose first
// guess is recorded already designs itself, to the same record.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

using cli_test::FreshTestDir;
using cli_test::Has;
using cli_test::Sailtraj;

std::map<int, nlohmann::json> Records(const std::filesystem::path& file) {
  std::map<int, nlohmann::json> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json r = nlohmann::json::parse(line);
    out[r["id"].get<int>()] = r;
  }
  return out;
}

nlohmann::json WithoutTimes(nlohmann::json r) {
  for (const char* k : {"time_s", "stage_s", "wall_s", "same_problem_as"}) r.erase(k);
  return r;
}

// Guesses 4, 44, 84 and 124 (arrival phase 0.1, all four windows) are one problem, which
// fails in the GEO stage in about 0.2 s.
TEST(CliBatch, ARepeatedProblemIsDesignedOnceAndEachGuessRecordsIt) {
  const auto dir = FreshTestDir("sailtraj_cli_batch_repeat");
  const std::string sso = (dir / "sso.json").string();
  ASSERT_EQ(Sailtraj("sso --out " + sso).status, 0);
  const auto b =
      Sailtraj("batch --sso " + sso + " --guesses 4,44,84,124,5 --out " + (dir / "all").string());
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_TRUE(Has(b.output, "(2 to design, 3 repeating the problem of one of them)")) << b.output;
  EXPECT_TRUE(Has(b.output, "(the problem of guess 4)")) << b.output;
  const auto all = Records(dir / "all" / "results.jsonl");
  ASSERT_EQ(all.size(), 5u);
  EXPECT_FALSE(all.at(4).contains("same_problem_as"));
  EXPECT_FALSE(all.at(5).contains("same_problem_as"));  // another arrival phase
  for (int id : {44, 84, 124}) {
    const nlohmann::json& r = all.at(id);
    EXPECT_EQ(r["same_problem_as"], 4) << r.dump();
    EXPECT_EQ(r["window"], id / 40);
    EXPECT_EQ(r["stage"], all.at(4)["stage"]);
    EXPECT_EQ(r["reason"], all.at(4)["reason"]);
    EXPECT_EQ(r["iterations"], all.at(4)["iterations"]);
    EXPECT_EQ(r["time_s"]["design"], 0.0);
  }
  // --resume with guess 4 recorded: its repeat 44 designs itself, to the same record.
  ASSERT_EQ(Sailtraj("batch --sso " + sso + " --guesses 4 --out " + (dir / "r").string()).status,
            0);
  const auto r =
      Sailtraj("batch --sso " + sso + " --guesses 4,44 --resume --out " + (dir / "r").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(
      Has(r.output, "(1 recorded already, 1 to design, 0 repeating the problem of one of them)"))
      << r.output;
  const auto resumed = Records(dir / "r" / "results.jsonl");
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_FALSE(resumed.at(44).contains("same_problem_as"));
  EXPECT_GT(resumed.at(44)["time_s"]["design"].get<double>(), 0.0);
  EXPECT_EQ(WithoutTimes(resumed.at(44)), WithoutTimes(all.at(44)));
}

}  // namespace
}  // namespace sailtraj
