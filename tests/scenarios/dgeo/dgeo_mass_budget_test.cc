// Tests of scenarios/dgeo/dgeo_mass_budget.h against Table 3.2 of the thesis, the closed-form
// pieces of Eqs. 3.32-3.35, and Eq. 3.36's margins.
#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sailtraj {
namespace {

DgeoBudget Budget(double h, double beta0, double years) {
  DgeoBudgetOptions o;
  o.steady.h_km = h;
  o.steady.beta0 = beta0;
  o.lifetime_years = years;
  return ComputeDgeoBudget(o);
}

TEST(DgeoMassBudget, Table32) {
  struct Column {
    double h, beta0, years, m0, prop, tank, sep, p, gimbal, s, pay, l_s, a_tf;
  };
  const Column table[] = {
      {35, 0.0, 5, 1075, 654.1, 65.4, 89.7, 99.7, 0, 0, 166.1, 0, 0},
      {35, 0.05, 5, 1729, 570.8, 57.1, 89.7, 3.9, 26.9, 282.7, 697.9, 237.8, 39.2},
      {35, 0.05, 15, 1729, 1064.1, 106.4, 89.7, 3.9, 26.9, 282.7, 155.3, 237.8, 39.2},
      {150, 0.0, 0.2, 251, 37.7, 3.8, 89.8, 99.7, 0, 0, 20.0, 0, 0},
      {150, 0.05, 0.2, 316, 38.8, 3.9, 89.6, 5.7, 26.9, 51.9, 99.2, 101.9, 56.9},
      {150, 0.05, 0.5, 316, 86.8, 8.7, 89.6, 5.7, 26.9, 51.9, 46.4, 101.9, 56.9},
  };
  for (const Column& c : table) {
    const DgeoBudget b = Budget(c.h, c.beta0, c.years);
    ASSERT_TRUE(b.ok()) << b.message;
    EXPECT_TRUE(b.feasible) << b.message;
    const std::string col = std::to_string(c.h) + " km, beta0 " + std::to_string(c.beta0) + ", " +
                            std::to_string(c.years) + " years";
    // The initial mass and the propellant within 0.3 % (the constants of the steady-state
    // tests); the printed masses have one decimal.
    EXPECT_NEAR(b.m0_kg, c.m0, 0.003 * c.m0) << col;
    EXPECT_NEAR(b.m_prop_kg, c.prop, std::max(0.6, 0.003 * c.prop)) << col;
    EXPECT_NEAR(b.m_tank_kg, c.tank, 0.25) << col;
    EXPECT_NEAR(b.m_sep_kg, c.sep, 0.25) << col;
    EXPECT_NEAR(b.m_gimbal_kg, c.gimbal, 0.1) << col;
    EXPECT_NEAR(b.m_s_kg, c.s, 0.5) << col;
    EXPECT_NEAR(b.sail_side_m, c.l_s, 0.3) << col;
    EXPECT_NEAR(b.a_tf_m2, c.a_tf, 0.4) << col;
    if (b.hybrid) {
      EXPECT_NEAR(b.m_p_kg, c.p, 0.1) << col;
      EXPECT_NEAR(b.m_pay_kg, c.pay, 0.6) << col;
    } else {
      // The thesis's SEP arrays, 99.7 kg, are not k_SA P = 0.022 kg/W x 4483 W = 98.6 kg (its
      // m_SEP = k_SEP P = 89.7 kg is): the payload inherits that 1.1 kg and the propellant's.
      EXPECT_NEAR(b.m_p_kg, 98.63, 0.01) << col;
      EXPECT_NEAR(b.m_pay_kg, c.pay, 2.0) << col;
    }
  }
}

TEST(DgeoMassBudget, ClosedFormPieces) {
  const DgeoBudget b = Budget(35, 0.05, 5);
  // Eq. 3.33: P = T Isp g0 / (2 eta) = 0.2 x 3200 x 9.80665 / 1.4 = 4483.04 W.
  EXPECT_NEAR(b.p_sep_max_w, 0.2 * 3200 * 9.80665 / 1.4, 1e-9);
  EXPECT_NEAR(b.m_sep_kg, 0.02 * b.p_sep_max_w, 1e-12);
  EXPECT_NEAR(b.m_tank_kg, 0.1 * b.m_prop_kg, 1e-12);
  EXPECT_NEAR(b.m_gimbal_kg, 0.3 * b.m_sep_kg, 1e-12);
  // Eq. 3.35.
  EXPECT_NEAR(b.sail_area_m2, 0.05 * b.m0_kg / 1.53e-3 + b.a_tf_m2, 1e-9);
  EXPECT_NEAR(b.m_s_kg, 5e-3 * b.sail_area_m2, 1e-12);
  // Eq. 3.31 closes.
  EXPECT_NEAR(
      b.m_prop_kg + b.m_tank_kg + b.m_sep_kg + b.m_p_kg + b.m_gimbal_kg + b.m_s_kg + b.m_pay_kg,
      b.m0_kg, 1e-9);
}

TEST(DgeoMassBudget, MarginsAndOtherSubsystems) {
  DgeoBudgetOptions o;
  o.lifetime_years = 10;
  const DgeoBudget nominal = ComputeDgeoBudget(o);
  o.f_other = 0.2;
  o.eps_old = 1.05;
  o.eps_new = 1.2;
  const DgeoBudget m = ComputeDgeoBudget(o);
  const double proven =
      m.m_prop_kg + m.m_tank_kg + m.m_sep_kg + m.m_gimbal_kg + 0.2 * (m.m0_kg - m.m_prop_kg);
  EXPECT_NEAR(m.m_pay_kg, m.m0_kg - 1.05 * proven - 1.2 * (m.m_p_kg + m.m_s_kg), 1e-9);
  EXPECT_LT(m.m_pay_kg, nominal.m_pay_kg);
  // Fig. 3.16 / Sec. 3.5: 361 kg of payload for 10 years at 35 km, beta0 0.05 (358.1 kg here:
  // the 5- and 15-year columns of Table 3.2 agree to 0.4 kg, the text's figure to 3 kg).
  EXPECT_NEAR(nominal.m_pay_kg, 361, 5);
}

TEST(DgeoMassBudget, NegativePayloadIsAnAnswer) {
  // SEP alone for 15 years at 150 km: the propellant alone exceeds m0.
  const DgeoBudget b = Budget(150, 0.0, 15);
  EXPECT_TRUE(b.ok());
  EXPECT_FALSE(b.feasible);
  EXPECT_NE(b.message.find("no payload"), std::string::npos) << b.message;
}

TEST(DgeoMassBudget, BadOptionsNameTheField) {
  DgeoBudgetOptions o;
  o.t_max_n = 0;
  DgeoBudget b = ComputeDgeoBudget(o);
  EXPECT_EQ(b.status, Status::kInvalidInput);
  EXPECT_NE(b.message.find("t_max_n: value 0"), std::string::npos) << b.message;
  o = DgeoBudgetOptions();
  o.eps_new = 0.5;
  EXPECT_NE(ComputeDgeoBudget(o).message.find("eps_new"), std::string::npos);
}

}  // namespace
}  // namespace sailtraj
