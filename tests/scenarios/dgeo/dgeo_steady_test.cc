// Tests of scenarios/dgeo/dgeo_steady.h against closed forms and the thesis's Ch. 3 figures:
// the SEP march against the exponential of Eq. 3.10, the SEP lifetimes of Eq. 3.11 (3.7 / 1.7 /
// 0.9 years), the propellant a hybrid sail saves in a year (29 / 94 / 130 / 161 kg, and with the
// seasonal switch 39 / 129 / 178 / 219 kg), the maximum initial masses of Fig. 3.15 and the
// sail's turn over a half year (about 40 deg at beta0 = 0.2).
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sailtraj {
namespace {

DgeoSteadyOptions Options(double beta0, bool seasonal_switch) {
  DgeoSteadyOptions o;
  o.beta0 = beta0;
  o.seasonal_switch = seasonal_switch;
  o.keep_history = false;
  return o;
}

TEST(DgeoSteady, SepMarchMatchesTheExponential) {
  // Eq. 3.29 with a constant acceleration is m0 (1 - a dt / c)^N; Eq. 3.10 integrates to
  // m0 exp(-a t / c). They differ by N (a dt / c)^2 / 2 relative: 2.4e-7 over a year.
  const DgeoSteadyResult r = MaintainDisplacedGeo(Options(0.0, false));
  ASSERT_TRUE(r.ok()) << r.message;
  const double a = TypeIDisplacedGeoAccelerationKmS2(35.0) * 1e3;
  const double c = 3200 * kStandardGravityMS2;
  const double t = kJulianYearDays * kSecondsPerDay;
  // 73,050 roundings of ~1e-16 relative each: 3e-8 kg.
  EXPECT_NEAR(r.final_mass_kg, 1500 * std::pow(1 - a * 0.005 * kSecondsPerDay / c, r.nodes - 1),
              3e-8);
  EXPECT_NEAR(r.final_mass_kg / (1500 * std::exp(-a * t / c)), 1.0, 5e-7);
  EXPECT_NEAR(r.max_thrust_n, 1500 * a, 1e-12);  // at t = 0
}

TEST(DgeoSteady, SepLifetimesOfSection33) {
  // m_f / m0 = 0.5, Isp 3200 s: 3.7, 1.7 and 0.9 years (printed to one decimal).
  EXPECT_NEAR(SepLifetimeYears(35, 0.5, 3200), 3.7, 0.05);
  EXPECT_NEAR(SepLifetimeYears(75, 0.5, 3200), 1.7, 0.05);
  EXPECT_NEAR(SepLifetimeYears(150, 0.5, 3200), 0.9, 0.05);
  // The marched SEP lifetime is the closed form to the march's step (0.005 days).
  const double marched = DisplacedGeoLifetimeYears(Options(0.0, false), 0.5, 10);
  EXPECT_NEAR(marched, SepLifetimeYears(35, 0.5, 3200), 1e-5);
}

TEST(DgeoSteady, PropellantSavedInAYearMatchesFigure311) {
  // h = 35 km, m0 = 1500 kg, Isp 3200 s, dt 0.005 days. The thesis prints whole kilograms; our
  // constants (Julian year, standard GM, 1 AU sail acceleration 5.930 mm/s^2) are not all the
  // thesis's, which moves the larger savings by up to 1.3 kg: 1.5 kg allowed.
  const double sep = MaintainDisplacedGeo(Options(0.0, false)).propellant_kg;
  struct Case {
    double beta0, saved, saved_switch;
  };
  for (const Case& c :
       {Case{0.01, 29, 39}, Case{0.05, 94, 129}, Case{0.1, 130, 178}, Case{0.2, 161, 219}}) {
    const DgeoSteadyResult plain = MaintainDisplacedGeo(Options(c.beta0, false));
    const DgeoSteadyResult season = MaintainDisplacedGeo(Options(c.beta0, true));
    EXPECT_NEAR(sep - plain.propellant_kg, c.saved, 1.5) << c.beta0;
    EXPECT_NEAR(sep - season.propellant_kg, c.saved_switch, 1.5) << c.beta0;
    // The warm start carries the march: the scan runs only at the start and the flips.
    EXPECT_LE(plain.scans, 2);
    EXPECT_LE(season.scans, 4);
  }
  // "a maximum of approximately 40 deg per half year for beta0 = 0.2" (Fig. 3.10a).
  EXPECT_NEAR(MaintainDisplacedGeo(Options(0.2, false)).max_pitch_change_per_half_year_deg, 40, 5);
}

TEST(DgeoSteady, MarchConvergesWithTheStep) {
  // Eq. 3.29 is first order: halving dt from 0.01 to 0.005 days changes the propellant by
  // about as much as the rest of the way to dt -> 0; both are far below a kilogram.
  DgeoSteadyOptions o = Options(0.05, true);
  o.dt_days = 0.01;
  const double p1 = MaintainDisplacedGeo(o).propellant_kg;
  o.dt_days = 0.005;
  const double p2 = MaintainDisplacedGeo(o).propellant_kg;
  o.dt_days = 0.0025;
  const double p3 = MaintainDisplacedGeo(o).propellant_kg;
  EXPECT_LT(std::abs(p2 - p1), 0.01);
  EXPECT_NEAR((p1 - p2) / (p2 - p3), 2.0, 0.2);  // first order
}

TEST(DgeoSteady, MassScalesOut) {
  // m / m0 does not depend on m0: the propellant and the peak thrust scale with it.
  DgeoSteadyOptions o = Options(0.1, true);
  const DgeoSteadyResult a = MaintainDisplacedGeo(o);
  o.m0_kg = 3000;
  const DgeoSteadyResult b = MaintainDisplacedGeo(o);
  EXPECT_NEAR(b.propellant_kg, 2 * a.propellant_kg, 1e-9);
  EXPECT_NEAR(b.max_thrust_n, 2 * a.max_thrust_n, 1e-12);
  EXPECT_NEAR(MaxInitialMassKg(o, 0.2), 0.2 / a.max_thrust_n * 1500, 1e-9);
}

TEST(DgeoSteady, MaximumInitialMassesOfFigure315) {
  // T_max = 0.2 N over the first year with the seasonal switch. SEP: 1075 / 501 / 251 kg;
  // hybrid: 1729 kg (35 km, beta0 0.05), 316 kg (150 km, 0.05), 2912 / 1020 / 436 kg (0.2).
  // Printed to the kilogram; 0.5 % allowed for the constants as above (the 35 km, 0.2 case
  // comes out 0.4 % low).
  struct Case {
    double h, beta0, m0;
  };
  for (const Case& c :
       {Case{35, 0, 1075}, Case{75, 0, 501}, Case{150, 0, 251}, Case{35, 0.05, 1729},
        Case{150, 0.05, 316}, Case{35, 0.2, 2912}, Case{75, 0.2, 1020}, Case{150, 0.2, 436}}) {
    DgeoSteadyOptions o = Options(c.beta0, true);
    o.h_km = c.h;
    EXPECT_NEAR(MaxInitialMassKg(o, 0.2), c.m0, std::max(0.5, 0.005 * c.m0))
        << c.h << " " << c.beta0;
  }
}

TEST(DgeoSteady, LifetimesOfFigure312) {
  // m_f / m0 = 0.5, Isp 3200 s, 35 km: 4.4 years at beta0 = 0.01 without the switch and 4.7
  // with it (the low ends of the thesis's 4.4-9.2 and 4.7-15 year ranges; the high ends are
  // read off a surface plot and depend on which beta0 the plot spans). Hybrid always outlives
  // SEP, and the switch always helps.
  EXPECT_NEAR(DisplacedGeoLifetimeYears(Options(0.01, false), 0.5, 30), 4.4, 0.05);
  EXPECT_NEAR(DisplacedGeoLifetimeYears(Options(0.01, true), 0.5, 30), 4.7, 0.05);
  double previous = SepLifetimeYears(35, 0.5, 3200);
  for (double beta0 : {0.01, 0.05, 0.1}) {
    const double plain = DisplacedGeoLifetimeYears(Options(beta0, false), 0.5, 30);
    const double season = DisplacedGeoLifetimeYears(Options(beta0, true), 0.5, 30);
    EXPECT_GT(plain, previous);
    EXPECT_GT(season, plain);
    previous = plain;
  }
  // 150 km: 0.9 years at the low end, both ways.
  DgeoSteadyOptions o = Options(0.01, false);
  o.h_km = 150;
  EXPECT_NEAR(DisplacedGeoLifetimeYears(o, 0.5, 30), 0.9, 0.05);
  // Not reached within the horizon: -1.
  EXPECT_EQ(DisplacedGeoLifetimeYears(Options(0.2, true), 0.5, 5), -1.0);
}

TEST(DgeoSteady, BadOptionsNameTheField) {
  DgeoSteadyOptions o;
  o.h_km = -35;
  DgeoSteadyResult r = MaintainDisplacedGeo(o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("h_km: value -35"), std::string::npos) << r.message;
  o = DgeoSteadyOptions();
  o.beta0 = 1.5;
  r = MaintainDisplacedGeo(o);
  EXPECT_NE(r.message.find("beta0: value 1.5"), std::string::npos) << r.message;
  o = DgeoSteadyOptions();
  o.dt_days = 0;
  EXPECT_NE(MaintainDisplacedGeo(o).message.find("dt_days"), std::string::npos);
}

TEST(DgeoSteady, HistoryIsConsistent) {
  DgeoSteadyOptions o = Options(0.05, true);
  o.keep_history = true;
  o.days = 30;
  const DgeoSteadyResult r = MaintainDisplacedGeo(o);
  ASSERT_EQ(static_cast<int>(r.t_days.size()), r.nodes);
  EXPECT_DOUBLE_EQ(r.mass_kg.front(), 1500.0);
  EXPECT_DOUBLE_EQ(r.mass_kg.back(), r.final_mass_kg);
  for (size_t i = 1; i < r.mass_kg.size(); ++i) {
    // Eq. 3.29 node to node.
    const double dm = r.thrust_n[i - 1] / (3200 * kStandardGravityMS2) * 0.005 * kSecondsPerDay;
    EXPECT_NEAR(r.mass_kg[i - 1] - r.mass_kg[i], dm, 1e-9);
    EXPECT_NEAR(r.thrust_n[i], r.mass_kg[i] * r.sep_acceleration_mm_s2[i] * 1e-3, 1e-12);
  }
  EXPECT_EQ(r.side.front(), 1);
}

}  // namespace
}  // namespace sailtraj
