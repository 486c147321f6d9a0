// Tests of scenarios/mass_budget.h and scenarios/launcher_performance.h against the paper's
// Sec. 7.5 / 9.3 numbers (beta0 = 0.0455, Tables 4 and 5).
#include "sailtraj/scenarios/analysis/mass_budget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sailtraj/scenarios/analysis/launcher_performance.h"

namespace sailtraj {
namespace {

// The value as the paper prints it, to `digits` decimals.
double Printed(double v, int digits) {
  const double s = std::pow(10.0, digits);
  return std::round(v * s) / s;
}
// Printed values are compared exactly after rounding, up to the binary representation of
// the decimal (1e-9 is far below half a unit of the last printed digit).
constexpr double kPrintTol = 1e-9;

double Row(const MassBudget& b, const std::string& name) {
  for (const auto& r : b.rows)
    if (r.name == name) return r.mass_kg;
  ADD_FAILURE() << "no row " << name;
  return NAN;
}

TEST(MassBudget, LightnessNumberOfThePaper) {
  // Sec. 7.5: a0 = 0.1 is 0.2698 mm/s^2 and gives beta0 = 0.0455.
  EXPECT_NEAR(Printed(CharacteristicAccelerationMmS2(0.1), 4), 0.2697, kPrintTol);
  EXPECT_NEAR(Printed(LightnessNumber(0.1), 4), 0.0455, kPrintTol);
  // Eq. 63 is linear in a0.
  EXPECT_NEAR(LightnessNumber(0.05), LightnessNumber(0.1) / 2, 1e-17);
}

TEST(MassBudget, NormalizedFractionsOfTable4) {
  const auto f = NormalizedSailcraftFractions();
  ASSERT_EQ(f.size(), 6u);
  // Table 4, "Normalized fractions" column, to its printed digits. Structure is printed
  // "0.221": 0.213 / 0.959 = 0.2221 with a digit dropped (Table 5's 181.04 kg = 0.2221 x
  // 815.10 kg confirms 0.2221; 0.221 would give 180.1 kg).
  const double printed[] = {0.2857, 0.2221, 0.0375, 0.3326, 0.0501, 0.0719};
  const int digits[] = {4, 4, 4, 4, 4, 4};
  double sum = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_NEAR(Printed(f[i].fraction, digits[i]), printed[i], kPrintTol) << f[i].name;
    sum += f[i].fraction;
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);  // normalised: sums to one up to rounding
}

TEST(MassBudget, Table5CubeSatColumnToThePrintedDigits) {
  const MassBudget b = ComputeMassBudget(0.1, 10.0);
  ASSERT_TRUE(b.feasible) << b.message;
  EXPECT_NEAR(Printed(b.sail_side_m, 2), 17.24, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Payload"), 2), 2.01, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Structure"), 2), 1.56, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Thermal"), 2), 0.26, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Power"), 2), 2.34, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "TT&C"), 2), 0.35, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "ADCS"), 2), 0.51, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Sail"), 2), 2.97, kPrintTol);
  EXPECT_NEAR(b.total_kg, 10.0, 1e-12);  // the rows add up to the spacecraft mass
}

TEST(MassBudget, Table5SpacecraftColumn) {
  const MassBudget b = ComputeMassBudget(0.1, 1160.0);
  ASSERT_TRUE(b.feasible) << b.message;
  EXPECT_NEAR(b.total_kg, 1160.0, 1e-10);
  // Reproduced to the printed digits from Eqs. 63-64 with the paper's constants.
  EXPECT_NEAR(Printed(b.sail_side_m, 2), 185.71, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Payload"), 2), 232.89, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Structure"), 2), 181.04, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "Thermal"), 2), 30.60, kPrintTol);
  EXPECT_NEAR(Printed(Row(b, "ADCS"), 2), 58.65, kPrintTol);
  // The printed sail mass 344.90 kg implies beta0 = 0.045492, while the paper's stated
  // constants give 0.0454886 (sail 344.88 kg, docs/DECISIONS.md): 2 units of the last
  // digit, 6e-5 relative. Power follows the sail mass (271.14 here, 271.13 printed).
  EXPECT_NEAR(Row(b, "Sail"), 344.90, 0.025);
  EXPECT_NEAR(Row(b, "Power"), 271.13, 0.015);
  // TT&C: 0.048 / 0.959 of the non-sail mass is 40.80 kg; the printed 40.90 is a slip
  // (with it the column sums to 1160.11 kg, not 1160).
  EXPECT_NEAR(Printed(Row(b, "TT&C"), 2), 40.80, kPrintTol);
}

TEST(MassBudget, PaperSailMassSplitsIntoThePrintedRows) {
  // With the paper's own sail mass (344.90 kg) the normalised split reproduces every
  // printed subsystem mass except the TT&C slip: the fraction logic matches Table 5.
  const auto rows = SplitNonSailMass(1160.0 - 344.90);
  const double printed[] = {232.89, 181.04, 30.60, 271.13, 40.80 /* printed 40.90 */, 58.65};
  ASSERT_EQ(rows.size(), 6u);
  for (size_t i = 0; i < rows.size(); ++i)
    EXPECT_NEAR(Printed(rows[i].mass_kg, 2), printed[i], kPrintTol) << rows[i].name;
}

TEST(MassBudget, SailAreaScalesWithMassAndInfeasibleSailIsReported) {
  const MassBudget a = ComputeMassBudget(0.1, 100.0), b = ComputeMassBudget(0.1, 400.0);
  EXPECT_NEAR(b.sail_area_m2 / a.sail_area_m2, 4.0, 1e-13);  // A_s proportional to m_3
  EXPECT_NEAR(b.sail_side_m / a.sail_side_m, 2.0, 1e-13);
  // Sail-mass fraction beta0 sigma_s / sigma* = 1 at beta0 = 0.153, a0 ~ 0.336.
  const MassBudget heavy = ComputeMassBudget(0.4, 100.0);
  EXPECT_FALSE(heavy.feasible);
  EXPECT_FALSE(heavy.message.empty());
  // An infeasible budget is an answer, not a failure: the call is ok().
  static_assert(ResultShape<MassBudget>);
  EXPECT_TRUE(heavy.ok()) << ToString(heavy.status);
  EXPECT_TRUE(a.ok());
  EXPECT_TRUE(a.message.empty()) << a.message;
  EXPECT_THROW(ComputeMassBudget(-0.1, 100.0), std::invalid_argument);
  EXPECT_THROW(ComputeMassBudget(0.1, 0.0), std::invalid_argument);
  MassBudgetOptions bad;
  bad.sail_loading_g_m2 = -1;
  try {
    ComputeMassBudget(0.1, 100.0, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sail_loading_g_m2 = -1"), std::string::npos) << e.what();
  }
}

TEST(MassBudgetOptions, ValidateNamesTheFieldAndTheValue) {
  MassBudgetOptions o;
  std::string message = "untouched";
  EXPECT_TRUE(o.Validate(&message));
  EXPECT_EQ(message, "untouched");
  EXPECT_TRUE(o.Validate(nullptr));
  o.critical_loading_g_m2 = 0;
  EXPECT_FALSE(o.Validate(&message));
  EXPECT_EQ(message, "MassBudgetOptions.critical_loading_g_m2 = 0 must be positive and finite");
  EXPECT_FALSE(o.Validate(nullptr));
  UpperStageModel stage;
  EXPECT_FALSE(stage.Validate(&message));  // isp_s = 0
  EXPECT_EQ(message, "isp_s: value 0 must be > 0");
  stage.isp_s = 320;
  EXPECT_TRUE(stage.Validate(&message));
}

TEST(LauncherPerformance, ShippedCsvIsThePaperPoint) {
  const std::string path = std::string(SAILTRAJ_SOURCE_DIR) + "/data/soyuz_heo_performance.csv";
  const LauncherPerformance file = LauncherPerformance::FromCsvFile(path);
  const LauncherPerformance builtin = LauncherPerformance::SoyuzPaperPoint();
  EXPECT_EQ(file.apogee_km(), builtin.apogee_km());
  EXPECT_EQ(file.mass_kg(), builtin.mass_kg());
  // Sec. 9.3: apogee 335,200 km -> two spacecraft of 1160 kg.
  EXPECT_EQ(file.MassPerLaunchKg(335200.0) / 2, 1160.0);
  // Single point: anything else only within the tolerance.
  EXPECT_THROW(file.MassPerLaunchKg(335201.0), std::invalid_argument);
  EXPECT_EQ(file.MassPerLaunchKg(335201.0, 10.0), 2320.0);
}

// The upper stage's rocket equation beyond the table, against vis-viva and Tsiolkovsky written
// out here: v_p^2 = mu (2 / r_p - 1 / a), a = (r_p + r_a) / 2, and
// m(h) + m_dry = (m_ref + m_dry) exp(-(v_p(h) - v_p(h_ref)) / (Isp g0)).
TEST(LauncherPerformance, UpperStageExtrapolationIsTheRocketEquationOnThePerigeeSpeed) {
  const LauncherPerformance p = LauncherPerformance::SoyuzPaperPoint();
  UpperStageModel fregat;
  fregat.isp_s = 333.2;
  fregat.dry_mass_kg = 930.0;
  const double mu = kMuEarthStandardKm3S2, rp = kEarthRadiusKm + 250.0;
  auto vp = [&](double h) {
    const double a = 0.5 * (rp + kEarthRadiusKm + h);
    return std::sqrt(mu * (2.0 / rp - 1.0 / a));
  };
  for (double h : {1e5, 335200.0, 354477.0, 375163.0})
    EXPECT_NEAR(fregat.PerigeeSpeedKmS(h), vp(h), 1e-12 * vp(h)) << h;
  EXPECT_EQ(p.MassPerLaunchKg(335200.0, fregat), 2320.0);  // the table's own point
  for (double h : {300000.0, 354477.0, 375163.0}) {
    const double expect =
        3250.0 * std::exp(-1e3 * (vp(h) - vp(335200.0)) / (333.2 * 9.80665)) - 930.0;
    EXPECT_NEAR(p.MassPerLaunchKg(h, fregat), expect, 1e-9) << h;
  }
  // Higher apogees need a faster perigee, so less mass; a lower one allows more.
  EXPECT_LT(p.MassPerLaunchKg(375163.0, fregat), p.MassPerLaunchKg(354477.0, fregat));
  EXPECT_GT(p.MassPerLaunchKg(300000.0, fregat), 2320.0);
  // Inside a table the model is not used: linear interpolation as before.
  const LauncherPerformance two = LauncherPerformance::FromCsvText(
      "apogee_altitude_km,mass_per_launch_kg\n300000,3000\n400000,2000\n", "t.csv");
  EXPECT_NEAR(two.MassPerLaunchKg(350000.0, fregat), 2500.0, 1e-12);
  // Invalid models and apogees name the field or the value.
  auto error_of = [&](UpperStageModel m, double h) -> std::string {
    try {
      p.MassPerLaunchKg(h, m);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  UpperStageModel bad = fregat;
  bad.isp_s = 0;
  EXPECT_NE(error_of(bad, 354477.0).find("isp_s"), std::string::npos);
  bad = fregat;
  bad.dry_mass_kg = -1;
  EXPECT_NE(error_of(bad, 354477.0).find("dry_mass_kg"), std::string::npos);
  EXPECT_NE(error_of(fregat, NAN).find("apogee altitude"), std::string::npos);
  bad = fregat;
  bad.isp_s = 1.0;  // 105 m/s more at the perigee than an Isp of 1 s can give
  EXPECT_NE(error_of(bad, 1e9).find("no payload"), std::string::npos);
}

TEST(LauncherPerformance, LinearInterpolationAndErrorsNameTheApogee) {
  const LauncherPerformance p = LauncherPerformance::FromCsvText(
      "# test\napogee_altitude_km,mass_per_launch_kg\n100000,3000\n300000,2000\n\n400000,1000\n",
      "t.csv");
  EXPECT_NEAR(p.MassPerLaunchKg(200000.0), 2500.0, 1e-12);  // midpoint of a linear segment
  EXPECT_NEAR(p.MassPerLaunchKg(350000.0), 1500.0, 1e-12);
  EXPECT_EQ(p.MassPerLaunchKg(100000.0), 3000.0);
  EXPECT_EQ(p.MassPerLaunchKg(400000.0), 1000.0);
  try {
    p.MassPerLaunchKg(450000.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("450000"), std::string::npos) << e.what();
  }
  // Malformed tables name the line.
  auto error_of = [](const std::string& text) -> std::string {
    try {
      LauncherPerformance::FromCsvText(text, "t.csv");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("apogee_altitude_km,mass_per_launch_kg\n1,2\nx,3\n").find("t.csv:3"),
            std::string::npos);
  EXPECT_NE(error_of("100,2\n").find("header"), std::string::npos);
  EXPECT_NE(error_of("apogee_altitude_km,mass_per_launch_kg\n2,2\n1,3\n").find("increase"),
            std::string::npos);
  EXPECT_NE(error_of("apogee_altitude_km,mass_per_launch_kg\n").find("no data"), std::string::npos);
  EXPECT_NE(error_of("apogee_altitude_km,mass_per_launch_kg\n1,-2\n").find("mass -2"),
            std::string::npos);
}

}  // namespace
}  // namespace sailtraj
