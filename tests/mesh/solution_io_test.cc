// Tests of mesh/solution_io.h: bit-exact round trip through the JSON text (a solved
// multi-phase transcription), and errors that name the offending field.
#include "sailtraj/mesh/solution_io.h"

#include <gtest/gtest.h>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
  return t;
}

Solution MakeSample() {
  TranscriptionSpec spec;
  spec.model.a0 = kDefaultA0;
  spec.model.theta_s0 = 0.25;
  PhaseSpec p0, p1;
  p0.name = "deploy";
  p0.t = Linspace(0.0, 0.3, 3);
  p0.control = ControlMode::kNone;
  p1.name = "transfer";
  p1.t = Linspace(0.3, 1.0 / 3.0 + 1.0, 5);
  p1.control = ControlMode::kFree;
  spec.phases = {p0, p1};
  Transcription tr(spec);
  Eigen::VectorXd X = tr.InitialGuess(
      [](double t) {
        State6d s;
        s << 1.1 + 0.1 * std::sin(t), 0.1 * t, 0.05, 0.3 / 7.0, -0.2, 0.1 * std::cos(t);
        return s;
      },
      [](double t) { return Vec3d(0.9, 0.1 * t, -0.3); });
  Solution s = MakeSolution(tr, X, 135.4);
  s.summary.status = Status::kOk;
  s.summary.iterations = 4;
  s.summary.max_constraint = 3.25e-11;
  s.summary.wall_s = 0.125;
  return s;
}

TEST(SolutionIo, RoundTripIsBitExact) {
  const Solution s = MakeSample();
  const std::string text = SolutionToText(s);
  const Solution r = SolutionFromText(text);
  EXPECT_EQ(r.model.mu, s.model.mu);
  EXPECT_EQ(r.model.a0, s.model.a0);
  EXPECT_EQ(r.model.omega_s, s.model.omega_s);
  EXPECT_EQ(r.model.theta_s0, s.model.theta_s0);
  EXPECT_EQ(r.phi20_deg, 135.4);
  ASSERT_EQ(r.phases.size(), 2u);
  for (size_t p = 0; p < 2; ++p) {
    const PhaseValues &a = s.phases[p], &b = r.phases[p];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.control, b.control);
    EXPECT_EQ(a.t, b.t);  // shortest round-trip decimal: identical bits
    for (size_t i = 0; i < a.x.size(); ++i) {
      EXPECT_EQ(a.x[i], b.x[i]);
      EXPECT_EQ(a.u[i], b.u[i]);
    }
    for (size_t i = 0; i + 1 < a.t.size(); ++i) {
      EXPECT_EQ(a.udot[i], b.udot[i]);
      EXPECT_EQ(a.x_internal[i][0], b.x_internal[i][0]);
      EXPECT_EQ(a.x_internal[i][1], b.x_internal[i][1]);
      EXPECT_EQ(a.slack[i], b.slack[i]);
    }
  }
  EXPECT_EQ(r.phases[1].slack[0].size(), 4);
  EXPECT_TRUE(r.summary.ok());
  static_assert(ResultShape<SolutionSummary>);
  EXPECT_EQ(r.summary.iterations, 4);
  EXPECT_EQ(r.summary.max_constraint, 3.25e-11);
  EXPECT_EQ(r.summary.wall_s, 0.125);
}

// Expects a SolutionFormatError whose message contains `needle`.
void ExpectError(const nlohmann::json& j, const std::string& needle) {
  try {
    SolutionFromJson(j, "test.json");
    ADD_FAILURE() << "no error, expected one naming " << needle;
  } catch (const SolutionFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SolutionIo, MalformedFilesNameTheField) {
  const nlohmann::json good = SolutionToJson(MakeSample());
  {
    auto j = good;
    j["format"] = "sailtraj.solution.v0";
    ExpectError(j, "'format'");
  }
  {
    auto j = good;
    j["model"].erase("a0");
    ExpectError(j, "'model.a0': missing");
  }
  {
    auto j = good;
    j["phases"][1].erase("udot");
    ExpectError(j, "'phases[1].udot': missing");
  }
  {
    auto j = good;
    j["phases"][1]["x"][2] = {1, 2, 3, 4, 5};
    ExpectError(j, "'phases[1].x[2]': expected 6 numbers");
  }
  {
    auto j = good;
    j["phases"][0]["u"].erase(0);
    ExpectError(j, "'phases[0].u'");
  }
  {
    auto j = good;
    j["phases"][1]["x_internal"][0] = {j["phases"][1]["x"][0]};
    ExpectError(j, "'phases[1].x_internal[0]'");
  }
  {
    auto j = good;
    j["phases"][1]["slack"][2] = {1.0};
    ExpectError(j, "'phases[1].slack[2]'");
  }
  {
    auto j = good;
    j["phases"][0]["control"] = "losl";
    ExpectError(j, "'phases[0].control'");
  }
  {
    auto j = good;
    j["summary"]["max_constraint"] = "small";
    ExpectError(j, "'summary.max_constraint'");
  }
  EXPECT_THROW(SolutionFromText("{not json", "x.json"), SolutionFormatError);
}

TEST(SolutionIo, PacksBackIntoTheTranscription) {
  // The file holds everything the transcription needs: Pack(Unpack(X)) from the file's
  // phases reproduces X.
  TranscriptionSpec spec;
  PhaseSpec ph;
  ph.t = Linspace(0.0, 1.0, 4);
  ph.control = ControlMode::kFree;
  spec.phases = {ph};
  Transcription tr(spec);
  Eigen::VectorXd X = Eigen::VectorXd::LinSpaced(tr.NumVariables(), 0.1, 0.9);
  const Solution r = SolutionFromText(SolutionToText(MakeSolution(tr, X)));
  EXPECT_EQ(tr.Pack(r.phases), X);
}

}  // namespace
}  // namespace sailtraj
