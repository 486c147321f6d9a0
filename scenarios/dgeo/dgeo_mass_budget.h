// The mass budget of a displaced-GEO spacecraft (thesis Sec. 3.5, Eqs. 3.31-3.36, Table 3.2):
//   m0 = m_prop + m_tank + m_SEP + m_P + m_gimbal + m_s + m_pay (+ m_other, margins of Eq. 3.36)
// with the initial mass the thrust limit allows (Fig. 3.15: m0 = T_max / max (m/m0)|a_SEP| over
// the sizing horizon), the propellant marched over the lifetime L (scenarios/dgeo/dgeo_steady.h),
// P_SEP,max = T_max Isp g0 / (2 eta_SEP), m_SEP = k_SEP P, m_tank = 0.1 m_prop; SEP alone
// (beta0 = 0) carries solar arrays m_P = k_SA P; a hybrid carries thin-film cells on the sail,
// A_TF = P cos(gamma_SEP,max) / (W eta_TF) (Eq. 3.34 as printed), m_P = sigma_TF A_TF, a gimbal
// 0.3 m_SEP and the sail m_s = sigma_s (beta0 m0 / sigma* + A_TF) (Eq. 3.35).
// Units: kg, N, W, m, m^2, g/m^2, years.
#pragma once

#include <string>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

namespace sailtraj {

struct DgeoBudgetOptions {
  // The orbit and its steering (beta0 = 0: SEP alone). steady.m0_kg and steady.days are set by
  // the budget (m0 from t_max_n; days from lifetime_years); the thesis's budget includes the
  // seasonal switch.
  DgeoSteadyOptions steady = [] {
    DgeoSteadyOptions o;
    o.seasonal_switch = true;
    return o;
  }();
  double lifetime_years = 5.0;           // L [years of 365.25 days]
  double t_max_n = 0.2;                  // the SEP thrust limit [N]
  double sizing_days = kJulianYearDays;  // horizon over which t_max_n bounds the thrust [days]
  // The constants of Sec. 3.5.
  double tank_fraction = 0.1;       // m_tank / m_prop [-]
  double k_sep_kg_w = 0.02;         // SEP thruster specific mass [kg/W]
  double eta_sep = 0.7;             // SEP efficiency [-]
  double k_sa_kg_w = 0.022;         // solar-array specific mass (SEP alone) [kg/W]
  double eta_tf = 0.05;             // thin-film efficiency [-]
  double sigma_tf_g_m2 = 100.0;     // thin-film areal density [g/m^2]
  double gimbal_fraction = 0.3;     // m_gimbal / m_SEP [-]
  double sigma_s_g_m2 = 5.0;        // sail areal density [g/m^2]
  double sigma_star_g_m2 = 1.53;    // critical sail loading sigma* [g/m^2]
  double solar_flux_w_m2 = 1361.0;  // W at 1 AU (IAU 2015 nominal; the thesis gives no value)
  // Eq. 3.36 (defaults: none).
  double f_other = 0.0;  // m_other = f_other (m0 - m_prop) [-]
  double eps_old = 1.0;  // margin on proven technology [-]
  double eps_new = 1.0;  // margin on the sail and the thin films [-]
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// Status kOk for every computed budget, feasible or not: a negative payload is an answer
// (feasible false, message says why), not a failure.
struct DgeoBudget : Outcome {
  bool hybrid = false;
  bool feasible = false;
  double m0_kg = 0, m_prop_kg = 0, m_tank_kg = 0, m_sep_kg = 0, m_p_kg = 0, m_gimbal_kg = 0,
         m_s_kg = 0, m_other_kg = 0, m_pay_kg = 0;
  double p_sep_max_w = 0;        // P_SEP,max [W]
  double a_tf_m2 = 0;            // thin-film area [m^2]
  double sail_area_m2 = 0;       // A_s [m^2]
  double sail_side_m = 0;        // l_s, a square sail [m]
  double gamma_sep_max_deg = 0;  // the sail's cone angle at the peak thrust [deg]
  double peak_thrust_day = 0;    // when the thrust peaks in the sizing horizon [days]
};

DgeoBudget ComputeDgeoBudget(const DgeoBudgetOptions& options);

}  // namespace sailtraj
