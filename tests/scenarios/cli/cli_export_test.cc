// End-to-end tests of `sailtraj export` on the provided HEO transfer (a ballistic phase of 13
// segments, then a free-control sail phase of 184): the node export repeats every node once,
// the sampled states between the nodes agree with propagations under the solution's own
// control, the ECI columns are lib/frames.h applied to the synodic state, sail-off rows are
// marked, and bad input exits 2 leaving no file.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/solution_export.h"
#include "sailtraj/mesh/solution_io.h"
#include "support/cli_test_util.h"

namespace sailtraj {
namespace {

namespace fs = std::filesystem;
using cli_test::CliRun;
using cli_test::CliStderr;
using cli_test::Has;

const std::string kSol = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CliRun Sailtraj(const std::string& args) { return cli_test::Sailtraj(args, CliStderr::kMerge); }

struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;  // an empty field reads as NaN
};

Csv ReadCsv(const std::string& path) {
  Csv c;
  std::ifstream in(path);
  std::getline(in, c.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      const std::string item = line.substr(start, comma - start);
      row.push_back(item.empty() ? kNaN : std::stod(item));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    c.rows.push_back(row);
  }
  return c;
}

// Columns of an export row.
enum Col { kT, kPhase, kSailOn, kX, kVx = 6, kEarthAlt = 9, kMoonAlt, kCone, kClock, kNx };

// The synodic state [DU, DU/TU] of a synodic export row.
State6d RowState(const std::vector<double>& row) {
  State6d x;
  for (int i = 0; i < 3; ++i) x(i) = row[kX + i] / kLengthUnitKm;
  for (int i = 0; i < 3; ++i) x(3 + i) = row[kVx + i] / kVelocityUnitKmS;
  return x;
}

class CliExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cli_test::FreshTestDir("cli_export_test");
    sol_ = ReadSolutionFile(kSol);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Out(const std::string& name = "export.csv") const { return (dir_ / name).string(); }

  fs::path dir_;
  Solution sol_;
};

constexpr const char* kSynHeader =
    "t_days,phase,sail_on,x_syn_km,y_syn_km,z_syn_km,vx_syn_kms,vy_syn_kms,vz_syn_kms,"
    "earth_altitude_km,moon_altitude_km,cone_deg,clock_deg,nx_syn,ny_syn,nz_syn";

TEST_F(CliExport, NodesAreWrittenOnceWithTheirStatesAndControls) {
  const CliRun r = Sailtraj("export " + kSol + " --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "barycentre")) << r.output;
  const Csv c = ReadCsv(Out());
  EXPECT_EQ(c.header, kSynHeader);
  ASSERT_EQ(sol_.phases.size(), 2u);
  const PhaseValues& ballistic = sol_.phases[0];
  const PhaseValues& sail = sol_.phases[1];
  ASSERT_FALSE(ballistic.sail_on());
  ASSERT_TRUE(sail.sail_on());
  // 14 + 185 nodes, the deployment node shared by both phases written once.
  ASSERT_EQ(c.rows.size(), ballistic.t.size() + sail.t.size() - 1);
  for (size_t k = 1; k < c.rows.size(); ++k) ASSERT_GT(c.rows[k][kT], c.rows[k - 1][kT]) << k;
  for (size_t k = 0; k < c.rows.size(); ++k) {
    const auto& row = c.rows[k];
    ASSERT_EQ(row.size(), 16u) << k;
    const bool on = k + 1 >= ballistic.t.size();  // the boundary row is the sail phase's first
    const PhaseValues& ph = on ? sail : ballistic;
    const size_t i = on ? k + 1 - ballistic.t.size() : k;
    EXPECT_EQ(row[kPhase], on ? 1.0 : 0.0) << k;
    EXPECT_EQ(row[kSailOn], on ? 1.0 : 0.0) << k;
    // %.17g of t TU -> days and of x DU -> km: a few ulps.
    EXPECT_NEAR(row[kT], TuToDays(ph.t[i]), 1e-14 * std::max(1.0, std::abs(row[kT]))) << k;
    const State6d d = RowState(row) - ph.x[i];
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-14) << k;
    const double re = EarthDistance<double>(sol_.model.mu, ph.x[i].head<3>());
    EXPECT_NEAR(row[kEarthAlt], re * kLengthUnitKm - kEarthRadiusKm, 1e-8) << k;
    if (!on) {
      for (int j = kCone; j <= kNx + 2; ++j) EXPECT_TRUE(std::isnan(row[j])) << k << " " << j;
      continue;
    }
    const ConeClock cc = SsfToConeClock(ph.u[i]);
    EXPECT_NEAR(row[kCone], cc.cone * kRadToDeg, 1e-12) << k;
    EXPECT_NEAR(row[kClock], cc.clock * kRadToDeg, 1e-12) << k;
    const Vec3d n = SunSailFrame<double>(sol_.model, ph.t[i]) * ph.u[i].normalized();
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(row[kNx + j], n(j), 1e-15) << k;
    // Eq. 38 at the nodes: the cone stays below 90 deg (verify's 1e-6 deg tolerance).
    EXPECT_LE(row[kCone], 90.0 + 1e-6) << k;
  }
}

// Between the nodes the export is the collocation polynomial (Eq. 28). A DOP853 propagation
// (rtol 1e-13) from the segment's first node under the solution's own control (the table law,
// Eq. 31: exactly the slopes' control) agrees with it to the accuracy of the degree-7
// interpolant inside a segment, which is below the order-12 accuracy at the nodes: over 9
// points in every one of the 197 segments of this file, measured 4.6e-10 DU worst (the first
// ballistic segment, at GEO), median 3.7e-11, while the node-to-node mismatch is 7e-13
// worst. These 10 rows: 5.6e-11 worst; bound 1e-9 DU. A propagation over the whole phase
// from its first node is not a property of the export: the node mismatches grow along the
// unstable arc, measured 9.5e-7 DU at the sail phase's end (bound 1e-5, reported).
TEST_F(CliExport, SampledStatesAgreeWithPropagationUnderTheSameControl) {
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = Sailtraj("export " + kSol + " --step-days 0.25 --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = ReadCsv(Out());
  ASSERT_GT(c.rows.size(), 200u);
  for (size_t k = 1; k < c.rows.size(); ++k) ASSERT_GT(c.rows[k][kT], c.rows[k - 1][kT]) << k;
  // The phases' end points are rows: first, deployment, last (to the days conversion).
  const double t_deploy = sol_.phases[1].t.front();
  EXPECT_NEAR(c.rows.front()[kT], TuToDays(sol_.phases[0].t.front()), 1e-13);
  EXPECT_NEAR(c.rows.back()[kT], TuToDays(sol_.phases[1].t.back()), 1e-13);
  int at_deploy = 0;
  for (const auto& row : c.rows)
    if (std::abs(row[kT] - TuToDays(t_deploy)) < 1e-12) {
      ++at_deploy;
      EXPECT_EQ(row[kPhase], 1.0);
    }
  EXPECT_EQ(at_deploy, 1);
  // Uniform spacing elsewhere (0.25 days, or shorter before a phase end point).
  for (size_t k = 1; k < c.rows.size(); ++k)
    EXPECT_LE(c.rows[k][kT] - c.rows[k - 1][kT], 0.25 + 1e-12) << k;

  // 10 rows, 3 in the ballistic phase and 7 in the sail phase, none at a node.
  std::vector<size_t> picks;
  std::vector<size_t> ballistic_rows, sail_rows;
  for (size_t k = 1; k + 1 < c.rows.size(); ++k)
    (c.rows[k][kPhase] == 0.0 ? ballistic_rows : sail_rows).push_back(k);
  ASSERT_GE(ballistic_rows.size(), 3u);
  for (int j = 0; j < 3; ++j) picks.push_back(ballistic_rows[j * (ballistic_rows.size() - 1) / 2]);
  for (int j = 0; j < 7; ++j) picks.push_back(sail_rows[(2 * j + 1) * sail_rows.size() / 14]);

  PropagatorOptions po;
  po.rtol = po.atol = 1e-13;
  double worst_local = 0, worst_phase = 0;
  for (size_t k : picks) {
    const auto& row = c.rows[k];
    const int p = static_cast<int>(row[kPhase]);
    const PhaseValues& ph = sol_.phases[p];
    // The exact time: the days column converted back (an ulp of t moves x by ~1e-16 DU).
    const double t = row[kT] / kTimeUnitDays;
    const size_t i = std::upper_bound(ph.t.begin(), ph.t.end(), t) - ph.t.begin() - 1;
    ASSERT_LT(i + 1, ph.t.size());
    ASSERT_GT(t - ph.t[i], 1e-9) << "row " << k << " sits at a node";
    std::unique_ptr<SteeringLaw> law;
    if (ph.sail_on())
      law = std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
    else
      law = std::make_unique<SailOffSteering>();
    const SailTrajectory local = PropagateSail(sol_.model, *law, ph.t[i], ph.x[i], t, {}, po);
    ASSERT_EQ(local.status, PropagationStatus::kReachedFinalTime);
    const double e_local = (local.x.back() - RowState(row)).cwiseAbs().maxCoeff();
    const SailTrajectory whole = PropagateSail(sol_.model, *law, ph.t[0], ph.x[0], t, {}, po);
    ASSERT_EQ(whole.status, PropagationStatus::kReachedFinalTime);
    const double e_phase = (whole.x.back() - RowState(row)).cwiseAbs().maxCoeff();
    std::cout << "row " << k << " phase " << p << " t " << t << " TU, segment " << i
              << ": |x_export - x_prop| from the segment's node " << e_local
              << " DU, from the phase's first node " << e_phase << " DU\n";
    EXPECT_LT(e_local, 1e-9) << "row " << k;
    EXPECT_LT(e_phase, 1e-5) << "row " << k;
    worst_local = std::max(worst_local, e_local);
    worst_phase = std::max(worst_phase, e_phase);
  }
  std::cout << "worst over 10 rows: " << worst_local << " DU from the segment node, " << worst_phase
            << " DU from the phase start\n";
  RecordProperty("worst_local_du", std::to_string(worst_local));
  RecordProperty("worst_phase_du", std::to_string(worst_phase));

  // The same check through `sailtraj propagate` for the ballistic rows (steering off): the CSV's
  // last row is at TF exactly, so only the integration differs.
  for (int j = 0; j < 3; ++j) {
    const auto& row = c.rows[picks[j]];
    const PhaseValues& ph = sol_.phases[0];
    const double t = row[kT] / kTimeUnitDays;
    const size_t i = std::upper_bound(ph.t.begin(), ph.t.end(), t) - ph.t.begin() - 1;
    std::ostringstream args;
    args.precision(17);
    args << "propagate --state ";
    for (int q = 0; q < 6; ++q) args << (q ? "," : "") << ph.x[i](q);
    args << " --t0 " << ph.t[i] << " --tf " << t << " --rtol 1e-13 --out " << Out("prop.csv");
    const CliRun pr = Sailtraj(args.str());
    ASSERT_EQ(pr.status, 0) << pr.output;
    const std::vector<double> v = cli_test::LastCsvRow(Out("prop.csv"));
    ASSERT_EQ(v.size(), 10u);
    State6d x;
    for (int q = 0; q < 6; ++q) x(q) = v[1 + q];
    EXPECT_LT((x - RowState(row)).cwiseAbs().maxCoeff(), 1e-9) << "row " << picks[j];
  }
  std::cout << "test time "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
}

TEST_F(CliExport, EciColumnsAreTheFrameTransformationOfTheSynodicState) {
  const CliRun r = Sailtraj("export " + kSol + " --frame eci --out " + Out());
  ASSERT_EQ(r.status, 0) << r.output;
  const Csv c = ReadCsv(Out());
  EXPECT_EQ(c.header.rfind("t_days,phase,sail_on,x_eci_km,", 0), 0u) << c.header;
  EXPECT_TRUE(Has(c.header, ",nx_eci,ny_eci,nz_eci")) << c.header;
  const PhaseValues& sail = sol_.phases[1];
  const size_t first_sail_row = sol_.phases[0].t.size() - 1;
  const double phi20 = sol_.phi20_deg * kDegToRad;
  for (size_t i : {size_t{0}, size_t{40}, sail.t.size() - 1}) {
    const auto& row = c.rows[first_sail_row + i];
    const CartesianKm eci = SynodicToEci(sol_.model.mu, sail.t[i], phi20, sail.x[i]);
    // %.17g of values of ~1e5 km and ~1 km/s.
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(row[kX + j], eci.r_km(j), 1e-9) << i;
      EXPECT_NEAR(row[kVx + j], eci.v_kms(j), 1e-13) << i;
    }
    // The normal: a direction, rotated SYN -> ECL -> ECI without the origin shift.
    const Vec3d n_syn = SunSailFrame<double>(sol_.model, sail.t[i]) * sail.u[i].normalized();
    const Vec3d n =
        EclipticToEquatorialRotation<double>() * RotationZ<double>(phi20 + sail.t[i]) * n_syn;
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(row[kNx + j], n(j), 1e-14) << i;
    // The Earth altitude is frame independent: |r_eci| - R_E.
    EXPECT_NEAR(row[kEarthAlt], eci.r_km.norm() - kEarthRadiusKm, 1e-8) << i;
  }
  // The ballistic rows are marked in this frame as well.
  EXPECT_EQ(c.rows[0][kSailOn], 0.0);
  EXPECT_TRUE(std::isnan(c.rows[0][kNx]));
}

TEST_F(CliExport, LibraryRowsMatchTheTranscriptionsInterpolation) {
  // SolutionStateAt at a node is the node; at a segment's internal points the stored internal
  // states (the polynomial passes through them; Hermite basis rounding ~1e-16 relative).
  const PhaseValues& sail = sol_.phases[1];
  const auto& g = GaussLobatto7Constants();
  for (int i : {0, 90, 183}) {
    const double dt = sail.t[i + 1] - sail.t[i];
    EXPECT_EQ(SolutionStateAt(sol_, 1, sail.t[i]), sail.x[i]);
    for (int q = 0; q < 2; ++q) {
      const State6d x = SolutionStateAt(sol_, 1, sail.t[i] + g.tau[2 + 2 * q] * dt);
      EXPECT_LT((x - sail.x_internal[i][q]).cwiseAbs().maxCoeff(), 1e-14) << i << " " << q;
    }
  }
  ExportOptions o;
  o.step_tu = 0.0;
  const std::vector<ExportRow> rows = SampleSolution(sol_, o);
  EXPECT_EQ(rows.size(), 198u);
  EXPECT_TRUE(rows[13].node && rows[13].sail_on && rows[13].phase == 1);
  EXPECT_TRUE(std::isnan(rows[12].cone_deg));
  o.step_tu = -1.0;
  EXPECT_THROW(SampleSolution(sol_, o), std::invalid_argument);
}

TEST_F(CliExport, BadInputExitsTwoNamingTheFlagAndWritesNothing) {
  // A malformed solution: one node state cut to 5 numbers.
  const std::string bad = Out("bad.json");
  {
    nlohmann::json j = SolutionToJson(sol_);
    j["phases"][1]["x"][3].erase(5);
    std::ofstream(bad) << j.dump();
  }
  struct Case {
    std::string args, expect;
  };
  for (const Case& k : std::vector<Case>{
           {"export /nonexistent/sol.json", "/nonexistent/sol.json"},
           {"export " + bad, "phases[1].x[3]"},
           {"export " + kSol + " --frame ecliptic",
            "export.frame: value \"ecliptic\" is not one of synodic, eci"},
           {"export " + kSol + " --step-days 0",
            "export.step_days: value 0 is outside (0, 36525] days"},
           {"export " + kSol + " --step-days -2",
            "export.step_days: value -2 is outside (0, 36525] days"},
           {"export " + kSol + " --step-days abc",
            "export.step_days: expected a number, got \"abc\""},
           {"export " + kSol + " --step-days nan",
            "export.step_days: value nan is outside (0, 36525] days"},
           {"export " + kSol + " --step-days 1e-12", "--step-days '1e-12'"},
       }) {
    const CliRun r = Sailtraj(k.args + " --out " + Out());
    EXPECT_EQ(r.status, 2) << k.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, k.expect)) << k.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(Out())) << k.args;
  }
  const CliRun r = Sailtraj("export " + kSol + " --out " + (dir_ / "no/such/dir.csv").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "--out")) << r.output;
  // Nothing but the malformed input is left in the folder (no temporaries).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(CliExport, HelpNamesColumnsUnitsAndFrames) {
  const CliRun r = Sailtraj("export --help");
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* s : {"--frame", "--step-days", "synodic", "eci", "barycentre", "[km/s]",
                        "sail_on", "written once"})
    EXPECT_TRUE(Has(r.output, s)) << s << "\n" << r.output;
}

}  // namespace
}  // namespace sailtraj
