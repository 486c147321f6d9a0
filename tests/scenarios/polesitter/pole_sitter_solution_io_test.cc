// Tests of scenarios/polesitter/pole_sitter_solution_io.h: sailtraj.polesitter.v1 files round
// trip bit for bit (decision vector and figures), malformed files name their field, and files
// are written atomically (CheckPoleSitter is tested with a real optimum in
// pole_sitter_design_test.cc). The solution is a made-up decision
// vector on 4 segments (smooth functions of t, not a solve: the file format does not care, and
// it keeps the test fast under the sanitizers).
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sailtraj/lib/text_file.h"

namespace sailtraj {
namespace {

PoleSitterSolution Small() {
  PoleSitterSolution s;
  s.problem.beta0 = 0.05;
  s.problem.d_max = 0.012;
  s.problem.segments = 4;
  PoleSitterResult& r = s.result;
  r.model = PoleSitterModel(s.problem);
  r.collocation = PoleSitterTranscription(s.problem);
  r.decision = r.collocation->InitialGuess(
      [](double t) {
        Eigen::VectorXd x(11);
        x << 1.0 + 0.01 * std::cos(t), 0.01 * std::sin(t), 0.011 + 0.001 * std::cos(2 * t),
            -0.01 * std::sin(t), 0.01 * std::cos(t), -0.002 * std::sin(2 * t), 1.0 - 0.02 * t, 0.01,
            0.0, 0.02, 0.0224;
        return x;
      },
      [](double t) {
        Eigen::VectorXd u(7);
        u << 0.6, 0.1 * std::sin(t), 0.79, 0.45, 0.0, 0.89, 0.02 + 0.001 * std::cos(t);
        return u;
      });
  r.summary.converged = true;
  r.summary.iterations = 7;
  r.summary.termination = "made up";
  DescribePoleSitter(s.problem, &r);
  PoleSitterDesignStep step;
  step.d_max = 0.012;
  step.segments = 4;
  step.iterations = 7;
  step.final_mass_kg = r.final_mass_kg;
  s.steps.push_back(step);
  return s;
}

const PoleSitterSolution& Fixture() {
  static const PoleSitterSolution s = Small();
  return s;
}

TEST(PoleSitterSolutionIo, RoundTripsTheDecisionVectorBitForBit) {
  const PoleSitterSolution& s = Fixture();
  const PoleSitterSolution back =
      PoleSitterFromJson(nlohmann::json::parse(PoleSitterToText(s)), "mem");
  ASSERT_EQ(back.result.decision.size(), s.result.decision.size());
  for (int i = 0; i < s.result.decision.size(); ++i)
    ASSERT_EQ(back.result.decision[i], s.result.decision[i]) << "variable " << i;
  EXPECT_EQ(back.problem.segments, 4);
  EXPECT_EQ(back.problem.d_max, 0.012);
  EXPECT_EQ(back.result.final_mass_kg, s.result.final_mass_kg);
  EXPECT_EQ(back.result.min_d, s.result.min_d);
  EXPECT_EQ(back.result.peak_thrust_mN, s.result.peak_thrust_mN);
  EXPECT_EQ(back.result.summary.iterations, s.result.summary.iterations);
  EXPECT_EQ(back.result.summary.converged, s.result.summary.converged);
  ASSERT_EQ(back.steps.size(), 1u);
  EXPECT_EQ(back.steps[0].final_mass_kg, s.steps[0].final_mass_kg);
}

TEST(PoleSitterSolutionIo, DerivedColumnsAgreeWithTheStates) {
  const PoleSitterSolution& s = Fixture();
  const PoleSitterColumns c = ColumnsOf(s);
  ASSERT_EQ(c.d_au.size(), s.result.t.size());
  // d at the nodes is what the optimizer reports as its range.
  EXPECT_DOUBLE_EQ(*std::min_element(c.d_au.begin(), c.d_au.end()), s.result.min_d);
  EXPECT_DOUBLE_EQ(*std::max_element(c.d_au.begin(), c.d_au.end()), s.result.max_d);
  EXPECT_DOUBLE_EQ(c.mass_kg.back(), s.result.final_mass_kg);
  EXPECT_DOUBLE_EQ(*std::max_element(c.thrust_mN.begin(), c.thrust_mN.end()),
                   s.result.peak_thrust_mN);
  for (double cone : c.cone_deg) {
    EXPECT_GE(cone, 0.0);
    EXPECT_LE(cone, 90.0);
  }
}

// A field of the text replaced; the error must name `field`.
void ExpectError(std::string text, const std::string& from, const std::string& to,
                 const std::string& field) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    PoleSitterFromJson(nlohmann::json::parse(text), "bad.json");
    FAIL() << "accepted " << to;
  } catch (const PoleSitterFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: field '" + field + "'"), std::string::npos)
        << e.what();
  }
}

TEST(PoleSitterSolutionIo, MalformedFilesNameTheField) {
  const std::string text = PoleSitterToText(Fixture());
  ExpectError(text, "\"sailtraj.polesitter.v1\"", "\"sailtraj.solution.v1\"", "format");
  ExpectError(text, "\"segments\": 4", "\"segments\": 5", "t");  // 5 nodes, 6 expected
  ExpectError(text, "\"beta0\": 0.05", "\"beta0\": \"big\"", "problem.beta0");
  ExpectError(text, "\"thrust_slack\": \"magnitude_direction\"", "\"thrust_slack\": \"round\"",
              "problem.thrust_slack");
  ExpectError(text, "\"x_internal\"", "\"x_internal_gone\"", "x_internal");
  ExpectError(text, "\"isp_s\": 3200.0", "\"isp_s\": -1", "problem");
}

TEST(PoleSitterSolutionIo, FilesAreWrittenAtomicallyAndReadBack) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("polesitter_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "ps.json").string();
  WritePoleSitterFile(Fixture(), path);
  const PoleSitterSolution back = ReadPoleSitterFile(path);
  EXPECT_EQ(back.result.decision, Fixture().result.decision);
  EXPECT_THROW(ReadPoleSitterFile((dir / "missing.json").string()), std::runtime_error);
  WriteTextFileAtomically(path, "{not json");
  EXPECT_THROW(ReadPoleSitterFile(path), PoleSitterFormatError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sailtraj
