// End-to-end tests of `sailtraj mass`: the paper's Table 5 from the default flags, a user
// launcher table, and exit status 2 with the flag and value named on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "support/cli_test_util.h"

namespace {

namespace cli_test = sailtraj::cli_test;
using cli_test::CliRun;
using cli_test::Has;
using cli_test::Sailtraj;

TEST(CliMass, DefaultsReproduceTable5) {
  const CliRun r = Sailtraj("mass");
  ASSERT_EQ(r.status, 0) << r.output;
  // Paper Table 5 / Sec. 9.3 figures, as printed (2 decimals).
  for (const char* v : {"232.89", "181.04", "30.60", "58.65", "1160.00", "185.71", "2.01", "1.56",
                        "0.26", "2.34", "0.35", "0.51", "2.97", "10.00", "17.24"})
    EXPECT_TRUE(Has(r.output, v)) << "missing " << v << " in\n" << r.output;
  // The output says where the spacecraft mass came from.
  EXPECT_TRUE(Has(r.output, "335200.0 km")) << r.output;
  EXPECT_TRUE(Has(r.output, "only this point")) << r.output;
}

TEST(CliMass, InterpolatesAUserLauncherTable) {
  const std::string csv = cli_test::TempPath("cli_mass_test", "launcher.csv");
  {
    std::ofstream out(csv);
    out << "# made-up curve\napogee_altitude_km,mass_per_launch_kg\n300000,3000\n400000,2000\n";
  }
  // Midway: 2500 kg per launch, 2 spacecraft -> 1250 kg each.
  const CliRun r = Sailtraj("mass --launcher " + csv + " --apogee-km 350000");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "1250.00 kg each")) << r.output;
  // Outside the table (beyond the tolerance): exit 2 naming the apogee.
  const CliRun out = Sailtraj("mass --launcher " + csv + " --apogee-km 450000");
  EXPECT_EQ(out.status, 2) << out.output;
  EXPECT_TRUE(Has(out.output, "450000")) << out.output;
  std::filesystem::remove(csv);
}

// The flags of a field of the table (--a0, --mass-kg) get its message, which names the field.
TEST(CliMass, BadInputExitsTwoNamingFlagAndValue) {
  struct Case {
    std::string args, flag, value;
  };
  for (const Case& c :
       {Case{"--a0 abc", "a0: expected a number, got \"abc\"", "abc"},
        Case{"--a0 -0.1", "a0: value -0.1 is outside [0, 10] DU/TU^2", "-0.1"},
        Case{"--apogee-km 5e5", "--apogee-km", "500000"},  // off the table
        Case{"--apogee-km 0", "mass.apogee_km: value 0 is outside (0, 1e+07] km", "0"},
        Case{"--mass-kg 0", "mass_kg: value 0 is outside (0, 1e+09] kg", "0"},
        Case{"--spacecraft-per-launch 1.5",
             "mass.spacecraft_per_launch: expected an integer, got 1.5", "1.5"},
        Case{"--sigma-star 0", "mass.sigma_star: value 0 is outside (0, 1e+06] g/m^2", "0"},
        Case{"--upper-stage 0,930", "isp_s: value 0 is outside [1, 1e+06] s", "0"},
        Case{"--launcher /nonexistent.csv", "--launcher", "/nonexistent.csv"},
        Case{"--cubesat-kg nan", "mass.cubesat_kg: value nan is outside (0, 1e+09] kg", "nan"}}) {
    const CliRun r = Sailtraj("mass " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.flag)) << c.args << "\n" << r.output;
    EXPECT_TRUE(Has(r.output, c.value)) << c.args << "\n" << r.output;
  }
}

TEST(CliMass, InfeasibleSailExitsOne) {
  // a0 = 0.4: the sail alone would outweigh the spacecraft (sail fraction > 1).
  const CliRun r = Sailtraj("mass --a0 0.4");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(Has(r.output, "infeasible")) << r.output;
}

// A one-phase solution file whose first node lies on the orbit of perigee altitude 250 km and
// apogee altitude `apogee_km` (i = 6 deg, argp = 178 deg), written to `path`.
sailtraj::Solution HeoSolution(double apogee_km) {
  using namespace sailtraj;
  KeplerElements k;
  const double rp = kEarthRadiusKm + 250.0, ra = kEarthRadiusKm + apogee_km;
  k.a_km = (rp + ra) / 2;
  k.e = (ra - rp) / (ra + rp);
  k.i = 6.0 * kDegToRad;
  k.raan = 0.3;
  k.argp = 178.0 * kDegToRad;
  k.ta = 0.2;
  const double t0 = 1.25, phi20 = 135.4;
  const State6d x0 = EclipticToSynodic(kMuEarthMoon, t0, phi20 * kDegToRad, ElementsToCartesian(k));
  Solution sol;
  sol.model.a0 = 0.1;
  sol.phi20_deg = phi20;
  PhaseValues ph;
  ph.name = "ballistic";
  ph.control = ControlMode::kNone;
  ph.t = {t0, t0 + 0.1};
  ph.x = {x0, x0};
  ph.u = {Vec3d::Zero(), Vec3d::Zero()};
  ph.udot = {Vec3d::Zero()};
  ph.x_internal = {{x0, x0}};
  ph.slack = {Eigen::VectorXd()};
  sol.phases.push_back(ph);
  return sol;
}

void Write(const sailtraj::Solution& sol, const std::string& path) {
  std::ofstream out(path);
  out << sailtraj::SolutionToText(sol);
}

// The default transfer departs from an apogee (375,168 km) that the built-in one-point
// launcher table does not cover: `mass --sol` says what is missing, and takes --mass-kg (or a
// launcher curve) alongside --sol.
TEST(CliMass, SolutionOutsideTheLauncherTableTakesAMassOrACurve) {
  const std::string path = cli_test::TempPath("cli_mass_outside", "sol.json");
  Write(HeoSolution(375168.0), path);
  const CliRun r = Sailtraj("mass --sol " + path);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(Has(r.output, "apogee altitude 375168.0 km")) << r.output;
  EXPECT_TRUE(Has(r.output, "--mass-kg")) << r.output;
  EXPECT_TRUE(Has(r.output, "--launcher")) << r.output;

  const CliRun given = Sailtraj("mass --sol " + path + " --mass-kg 1000");
  EXPECT_EQ(given.status, 0) << given.output;
  EXPECT_TRUE(Has(given.output, "spacecraft mass 1000.00 kg given by --mass-kg")) << given.output;
  EXPECT_TRUE(Has(given.output, "apogee altitude 375168.0 km")) << given.output;
  EXPECT_TRUE(Has(given.output, "a0 = 0.1")) << given.output;

  const std::string csv = cli_test::TempPath("cli_mass_outside", "curve.csv");
  {
    std::ofstream out(csv);
    out << "apogee_altitude_km,mass_per_launch_kg\n300000,3000\n400000,2000\n";
  }
  // The paper's point extrapolated by Fregat's rocket equation (the library test checks the
  // formula; here the command's wiring): a higher apogee than 335,200 km gives less mass.
  const CliRun stage = Sailtraj("mass --sol " + path + " --upper-stage 333.2,930");
  EXPECT_EQ(stage.status, 0) << stage.output;
  EXPECT_TRUE(Has(stage.output, "rocket equation (Isp 333.2 s, dry mass 930.0 kg")) << stage.output;
  EXPECT_FALSE(Has(stage.output, "2320.00 kg per launch")) << stage.output;
  const CliRun bad_stage = Sailtraj("mass --sol " + path + " --upper-stage 333.2");
  EXPECT_EQ(bad_stage.status, 2) << bad_stage.output;
  EXPECT_TRUE(Has(bad_stage.output, "--upper-stage: '333.2' must be ISP_S,DRY_KG"))
      << bad_stage.output;
  const CliRun curve = Sailtraj("mass --sol " + path + " --launcher " + csv);
  EXPECT_EQ(curve.status, 0) << curve.output;
  // Linear between the two points: 3000 - 1000 * 75168 / 100000 = 2248.32 kg per launch.
  EXPECT_TRUE(Has(curve.output, "2248.32 kg per launch / 2 spacecraft = 1124.16 kg each"))
      << curve.output;
  std::filesystem::remove(path);
  std::filesystem::remove(csv);
}

// A design block's departure elements win over the first node's two-body elements: they were
// read with the mission's Earth GM, which the file's model does not record.
TEST(CliMass, DepartureComesFromTheDesignBlock) {
  using namespace sailtraj;
  Solution sol = HeoSolution(375168.0);
  KeplerElements paper;
  const double rp = kEarthRadiusKm + 250.0, ra = kEarthRadiusKm + 335200.0;
  paper.a_km = (rp + ra) / 2;
  paper.e = (ra - rp) / (ra + rp);
  paper.i = 6.0 * kDegToRad;
  paper.argp = 178.0 * kDegToRad;
  DesignRecord record;
  record.command = "transfer";
  record.stage = "heo";
  record.departure = paper;
  sol.design = DesignRecordToJson(record);
  const std::string path = cli_test::TempPath("cli_mass_block", "sol.json");
  Write(sol, path);
  const CliRun r = Sailtraj("mass --sol " + path);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(Has(r.output, "apogee altitude 335200.0 km")) << r.output;
  EXPECT_TRUE(Has(r.output, "design block")) << r.output;
  EXPECT_TRUE(Has(r.output, "1160.00 kg each")) << r.output;
  std::filesystem::remove(path);
}

// A solution file whose first node lies on the paper's HEO (perigee 250 km, apogee
// 335,200 km altitude, i = 6 deg, argp = 178 deg): `mass --sol` must find that apogee and
// hence the 1160-kg spacecraft.
TEST(CliMass, ReadsA0AndApogeeFromASolutionFile) {
  const std::string path = cli_test::TempPath("cli_mass_sol", "sol.json");
  Write(HeoSolution(335200.0), path);
  const CliRun r = Sailtraj("mass --sol " + path);
  EXPECT_EQ(r.status, 0) << r.output;
  // Elements -> state -> elements round trip to ~1e-9 relative: the apogee prints as
  // 335200.0 km and the mass is the paper's.
  EXPECT_TRUE(Has(r.output, "apogee altitude 335200.0 km")) << r.output;
  EXPECT_TRUE(Has(r.output, "perigee altitude 250.0 km")) << r.output;
  EXPECT_TRUE(Has(r.output, "1160.00 kg each")) << r.output;
  EXPECT_TRUE(Has(r.output, "232.89")) << r.output;
  // --sol gives a0 and the apogee: the flags for them are refused, naming them.
  const CliRun both = Sailtraj("mass --sol " + path + " --a0 0.1");
  EXPECT_EQ(both.status, 2) << both.output;
  EXPECT_TRUE(Has(both.output, "--sol")) << both.output;
  EXPECT_TRUE(Has(both.output, "--a0")) << both.output;
  const CliRun apogee = Sailtraj("mass --sol " + path + " --apogee-km 300000");
  EXPECT_EQ(apogee.status, 2) << apogee.output;
  EXPECT_TRUE(Has(apogee.output, "--apogee-km")) << apogee.output;
  std::filesystem::remove(path);
  const CliRun missing = Sailtraj("mass --sol /nonexistent/sol.json");
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_TRUE(Has(missing.output, "/nonexistent/sol.json")) << missing.output;
}

}  // namespace
