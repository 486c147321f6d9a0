// Mission files (scenarios/formats/mission.h): the defaults, the shipped
// data/default-mission.json and data/paper-mission.json, round trips, and every kind of bad field
// named in the error.
#include "sailtraj/scenarios/formats/mission.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

const std::string kMinimal = R"({"format": "sailtraj.mission.v1"})";

TEST(Mission, AnEmptyMissionIsThePapersAndSoIsTheShippedFile) {
  const Mission m = MissionFromJson(kMinimal);
  const TransferOptions paper;
  EXPECT_EQ(m.transfer.perigee_altitude_km, paper.perigee_altitude_km);
  EXPECT_EQ(m.transfer.inclination_deg, 6.0);
  EXPECT_EQ(m.transfer.argp_deg, 178.0);
  EXPECT_EQ(m.transfer.min_moon_altitude_km, 6952.0);
  EXPECT_TRUE(m.transfer.rate_limit);
  EXPECT_EQ(m.transfer.windows_tu, paper.windows_tu);
  EXPECT_EQ(m.transfer.earth_gm_km3_s2, kMuEarthCr3bpKm3S2);
  EXPECT_TRUE(m.target_orbit_file.empty());
  EXPECT_EQ(m.sso.theta_s0, std::numbers::pi);
  // data/default-mission.json spells out every default: the same options, bit for bit.
  const Mission shipped =
      ReadMissionFile(std::string(SAILTRAJ_SOURCE_DIR) + "/data/default-mission.json");
  EXPECT_EQ(MissionToJson(shipped), MissionToJson(m));
  EXPECT_EQ(shipped.transfer.windows_tu, paper.windows_tu);  // 3 pi .. 6 pi exactly
  EXPECT_EQ(shipped.sso.pitch, SsoOptions().pitch);
}

// data/paper-mission.json is the default mission solved by the paper's method (D100): the
// natural-parameter continuation and the line search of Eq. 55 without the progress rule,
// no chord steps and every linear step refined (as before D105), and nothing else different.
TEST(Mission, ThePaperMissionFileDiffersFromTheDefaultsOnlyInTheMethod) {
  const Mission paper =
      ReadMissionFile(std::string(SAILTRAJ_SOURCE_DIR) + "/data/paper-mission.json");
  EXPECT_FALSE(paper.transfer.secant_predictor);
  EXPECT_EQ(paper.transfer.solver.globalization, Globalization::kLineSearch);
  EXPECT_EQ(paper.transfer.solver.progress_window, 0);
  EXPECT_EQ(paper.transfer.solver.reuse_factorization_ratio, 0.0);
  EXPECT_EQ(paper.transfer.solver.linear_solver_options.refinement_tolerance, 0.0);
  EXPECT_EQ(paper.transfer.fold_lengthen_days, 0.0);
  Mission m = MissionFromJson(kMinimal);
  EXPECT_TRUE(m.transfer.secant_predictor);
  EXPECT_EQ(m.transfer.solver.globalization, Globalization::kDogleg);
  EXPECT_EQ(m.transfer.solver.progress_window, 20);
  EXPECT_EQ(m.transfer.solver.reuse_factorization_ratio, 0.1);
  EXPECT_EQ(m.transfer.solver.linear_solver_options.refinement_tolerance, 1e-8);
  m.transfer.secant_predictor = false;
  m.transfer.solver.globalization = Globalization::kLineSearch;
  m.transfer.solver.progress_window = 0;
  m.transfer.solver.reuse_factorization_ratio = 0.0;
  m.transfer.solver.linear_solver_options.refinement_tolerance = 0.0;
  EXPECT_EQ(MissionToJson(paper), MissionToJson(m));
}

// data/lengthen-mission.json is the default mission with the lengthening past a fold on
// (D104): 0.5 days, at most 8 in a design; the defaults keep it off.
TEST(Mission, TheLengthenMissionFileDiffersFromTheDefaultsOnlyInTheLengthening) {
  const Mission lengthen =
      ReadMissionFile(std::string(SAILTRAJ_SOURCE_DIR) + "/data/lengthen-mission.json");
  EXPECT_EQ(lengthen.transfer.fold_lengthen_days, 0.5);
  EXPECT_EQ(lengthen.transfer.max_fold_lengthenings, 8);
  Mission m = MissionFromJson(kMinimal);
  EXPECT_EQ(m.transfer.fold_lengthen_days, 0.0);
  m.transfer.fold_lengthen_days = 0.5;
  m.name = lengthen.name;
  EXPECT_EQ(MissionToJson(lengthen), MissionToJson(m));
}

TEST(Mission, WrittenMissionsReadBackTheSame) {
  Mission m = MissionFromJson(R"({"format": "sailtraj.mission.v1", "name": "steep",
    "parking_orbit": {"inclination_deg": 28.5, "perigee_altitude_km": 400},
    "path_constraints": {"rate_limit": false}, "earth_gm": "standard",
    "guess_grid": {"arrival_phases": 20, "windows_pi": [4, 5.5]},
    "target_orbit": {"sso": {"a0": 0.08, "theta_s0": 0}},
    "continuation": {"secant_predictor": false},
    "solver": {"spqr_step": "apply-q", "linear_solver": "spqr"}})");
  EXPECT_EQ(m.transfer.inclination_deg, 28.5);
  EXPECT_FALSE(m.transfer.secant_predictor);                         // the paper's continuation
  EXPECT_TRUE(MissionFromJson(kMinimal).transfer.secant_predictor);  // the default since D100
  EXPECT_EQ(m.transfer.solver.linear_solver_type, LinearSolverType::kSpqr);
  EXPECT_EQ(MissionFromJson(kMinimal).transfer.solver.linear_solver_type,
            LinearSolverType::kEnvelope);  // the default since D91
  EXPECT_FALSE(m.transfer.solver.linear_solver_options.spqr_semi_normal);
  EXPECT_TRUE(MissionFromJson(kMinimal).transfer.solver.linear_solver_options.spqr_semi_normal);
  EXPECT_EQ(m.transfer.earth_gm_km3_s2, kMuEarthStandardKm3S2);
  EXPECT_EQ(m.sso.a0, 0.08);
  EXPECT_EQ(m.sso.theta_s0, 0.0);
  EXPECT_EQ(m.transfer.NumGuesses(), 40);
  const auto [phase, window] = m.transfer.Guess(25);
  EXPECT_EQ(phase, 5.0 / 20.0);
  EXPECT_EQ(window, 1);
  EXPECT_EQ(m.transfer.WindowTu(1), 5.5 * std::numbers::pi);
  EXPECT_THROW(m.transfer.Guess(40), std::invalid_argument);
  const std::string text = MissionToJson(m);
  EXPECT_EQ(MissionToJson(MissionFromJson(text)), text);
}

TEST(Mission, BadFieldsAreNamedWithTheirValue) {
  struct Case {
    std::string json, expect;
  };
  const std::vector<Case> cases = {
      {R"({"format": "sailtraj.mission.v2"})", "m.json: format: "},
      {R"({"format": "sailtraj.mission.v1", "solver": {"globalization": "newton"}})",
       "solver.globalization"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"spqr_step": "q"}})", "solver.spqr_step"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"progress_window": -1}})",
       "solver.progress_window"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"progress_min_reduction": 0.5}})",
       "solver.progress_min_reduction"},
      {R"({"format": "sailtraj.mission.v1", "continuation": {"fold_lengthen_days": -0.5}})",
       "continuation.fold_lengthen_days"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"watchdog_steps": -1}})",
       "solver.watchdog_steps"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"watchdog_max_increase": 0.5}})",
       "solver.watchdog_max_increase"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"reuse_factorization_ratio": 1}})",
       "solver.reuse_factorization_ratio"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"refinement_tolerance": -1e-8}})",
       "solver.refinement_tolerance"},
      {R"({"format": "sailtraj.mission.v1",
           "continuation": {"fast_step_iterations": 5, "slow_step_iterations": 3}})",
       "m.json: continuation.slow_step_iterations: value 3 must exceed "
       "continuation.fast_step_iterations 5 (or be 0: off)"},
      {R"({})", "m.json: format: "},
      {R"({"format": "sailtraj.mission.v1", "parking": {}})", "m.json: parking: unknown field"},
      {R"({"format": "sailtraj.mission.v1", "parking_orbit": {"inclination": 6}})",
       "parking_orbit.inclination"},
      {R"({"format": "sailtraj.mission.v1", "parking_orbit": {"inclination_deg": "6"}})",
       "parking_orbit.inclination_deg: expected a number, got \"6\""},
      {R"({"format": "sailtraj.mission.v1", "parking_orbit": {"inclination_deg": 200}})",
       "m.json: parking_orbit.inclination_deg: value 200 is outside [0, 180] deg"},
      {R"({"format": "sailtraj.mission.v1", "continuation": {"perigee_steps": 0}})",
       "continuation.perigee_steps: value 0 is outside [1, 1000]"},
      {R"({"format": "sailtraj.mission.v1", "continuation": {"geo_steps": 2.5}})",
       "continuation.geo_steps: expected an integer, got 2.5"},
      {R"({"format": "sailtraj.mission.v1", "path_constraints": {"rate_limit": 1}})",
       "path_constraints.rate_limit: expected true or false, got 1"},
      {R"({"format": "sailtraj.mission.v1", "guess_grid": {"windows_pi": []}})",
       "guess_grid.windows_pi"},
      {R"({"format": "sailtraj.mission.v1", "guess_grid": {"windows_pi": [3, -1]}})",
       "guess_grid.windows_pi[1]: value -1 is outside (0, 300] pi TU"},
      {R"({"format": "sailtraj.mission.v1", "earth_gm": "wgs84"})",
       "earth_gm: value \"wgs84\" is not one of cr3bp, standard"},
      {R"({"format": "sailtraj.mission.v1", "solver": {"linear_solver": "mumps"}})",
       "solver.linear_solver"},
      {R"({"format": "sailtraj.mission.v1", "target_orbit": {"sso": {"theta_s0": 1.0}}})",
       "target_orbit.sso.theta_s0: value 1.0 must be 0 or \"pi\""},
      {R"({"format": "sailtraj.mission.v1", "target_orbit": {"file": "a.json", "sso": {}}})",
       "not both"},
      {R"({"format": "sailtraj.mission.v1", "a0": 0.1, "target_orbit": {"sso": {"a0": 0.09}}})",
       "target_orbit.sso.a0"},
      {R"({"format": "sailtraj.mission.v1", "ballistic_days": null})", "ballistic_days"},
      {R"([1, 2])", "expected an object"},
      {R"({"format": "sailtraj.mission.v1",)", "not valid JSON"},
  };
  for (const Case& c : cases) {
    try {
      MissionFromJson(c.json, "m.json");
      ADD_FAILURE() << "accepted: " << c.json;
    } catch (const MissionFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos)
          << c.json << "\n -> " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("m.json", 0), 0u) << e.what();
    }
  }
}

TEST(Mission, TargetOrbitFileIsResolvedBesideTheMissionAndItsA0Checked) {
  const auto dir = std::filesystem::temp_directory_path() / "sailtraj_mission_test";
  std::filesystem::create_directories(dir);
  const std::string orbit_src =
      std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json";
  std::filesystem::copy_file(orbit_src, dir / "orbit.json",
                             std::filesystem::copy_options::overwrite_existing);
  WriteTextFileAtomically((dir / "m.json").string(),
                          R"({"format": "sailtraj.mission.v1", "a0": 0.1,
                              "target_orbit": {"file": "orbit.json"}})");
  const Mission m = ReadMissionFile((dir / "m.json").string());
  EXPECT_TRUE(std::filesystem::path(m.target_orbit_file).is_absolute());
  const OrbitTable o = LoadTargetOrbit(m);
  EXPECT_EQ(o.t.size(), ReadOrbitFile(orbit_src).t.size());
  WriteTextFileAtomically((dir / "m2.json").string(),
                          R"({"format": "sailtraj.mission.v1", "a0": 0.08,
                              "target_orbit": {"file": "orbit.json"}})");
  try {
    LoadTargetOrbit(ReadMissionFile((dir / "m2.json").string()));
    ADD_FAILURE() << "an orbit of another a0 was accepted";
  } catch (const MissionFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("differs from the mission's a0"), std::string::npos);
  }
  WriteTextFileAtomically(
      (dir / "m3.json").string(),
      R"({"format": "sailtraj.mission.v1", "target_orbit": {"file": "none.json"}})");
  EXPECT_THROW(LoadTargetOrbit(ReadMissionFile((dir / "m3.json").string())), MissionFormatError);
  std::filesystem::remove_all(dir);
}

TEST(Mission, VerifyAndPairOptionsCarryTheMissionsConstraints) {
  const Mission m = MissionFromJson(R"({"format": "sailtraj.mission.v1",
    "parking_orbit": {"inclination_deg": 28.5}, "earth_gm": "standard",
    "path_constraints": {"min_moon_altitude_km": 8000, "max_rotation_rate_deg_per_day": 15},
    "spacecraft2": {"departure": "same-state", "turn_nodes": 40}})");
  const VerifyOptions v = m.VerifyOptionsOf();
  EXPECT_EQ(v.inclination_deg, 28.5);
  EXPECT_EQ(v.min_moon_altitude_km, 8000.0);
  EXPECT_EQ(v.max_rotation_rate_deg_per_day, 15.0);
  EXPECT_EQ(v.earth_gm_km3_s2, kMuEarthStandardKm3S2);
  const PairOptions p = m.PairOptionsOf();
  EXPECT_EQ(p.departure, PairDeparture::kSameState);
  EXPECT_EQ(p.turn_nodes, 40);
  EXPECT_EQ(p.transfer.inclination_deg, 28.5);
}

}  // namespace
}  // namespace sailtraj
