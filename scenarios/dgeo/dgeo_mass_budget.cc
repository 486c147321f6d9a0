#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "sailtraj/lib/validation.h"

namespace sailtraj {

bool DgeoBudgetOptions::Validate(std::string* message) const {
  if (!steady.Validate(message)) return false;
  std::ostringstream os;
  auto positive = [&](const char* name, double v) {
    if (os.tellp() == 0 && !(v > 0 && std::isfinite(v)))
      os << name << ": value " << v << " must be finite and > 0";
  };
  auto fraction = [&](const char* name, double v) {
    if (os.tellp() == 0 && !(v >= 0 && v <= 1))
      os << name << ": value " << v << " is outside [0, 1]";
  };
  if (!(lifetime_years > 0 && lifetime_years <= 100))
    os << "lifetime_years: value " << lifetime_years << " is outside (0, 100] years";
  positive("t_max_n", t_max_n);
  if (os.tellp() == 0 && !(sizing_days >= steady.dt_days && sizing_days <= 100 * kJulianYearDays))
    os << "sizing_days: value " << sizing_days << " is outside [dt_days, 36525] days";
  fraction("tank_fraction", tank_fraction);
  positive("k_sep_kg_w", k_sep_kg_w);
  fraction("eta_sep", eta_sep);
  positive("eta_sep", eta_sep);
  positive("k_sa_kg_w", k_sa_kg_w);
  fraction("eta_tf", eta_tf);
  positive("eta_tf", eta_tf);
  positive("sigma_tf_g_m2", sigma_tf_g_m2);
  fraction("gimbal_fraction", gimbal_fraction);
  positive("sigma_s_g_m2", sigma_s_g_m2);
  positive("sigma_star_g_m2", sigma_star_g_m2);
  positive("solar_flux_w_m2", solar_flux_w_m2);
  fraction("f_other", f_other);
  if (os.tellp() == 0 && !(eps_old >= 1 && eps_old <= 10))
    os << "eps_old: value " << eps_old << " is outside [1, 10]";
  if (os.tellp() == 0 && !(eps_new >= 1 && eps_new <= 10))
    os << "eps_new: value " << eps_new << " is outside [1, 10]";
  return ValidIfEmpty(os.str(), message);
}

DgeoBudget ComputeDgeoBudget(const DgeoBudgetOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  DgeoBudget b;
  if (std::string why; !o.Validate(&why)) {
    b.status = Status::kInvalidInput;
    b.message = why;
    return b;
  }
  b.hybrid = o.steady.beta0 > 0;
  // The initial mass the thrust limit allows, and the sail's attitude at the peak (Eq. 3.34).
  DgeoSteadyOptions sizing = o.steady;
  sizing.days = o.sizing_days;
  sizing.m0_kg = 1.0;
  sizing.keep_history = false;
  const DgeoSteadyResult unit = MaintainDisplacedGeo(sizing);
  b.m0_kg = o.t_max_n / unit.max_thrust_n;
  b.gamma_sep_max_deg = unit.cone_at_max_thrust_deg;
  b.peak_thrust_day = unit.max_thrust_day;
  // The propellant over the lifetime (the march scales with m0).
  DgeoSteadyOptions life = o.steady;
  life.days = o.lifetime_years * kJulianYearDays;
  life.m0_kg = 1.0;
  life.keep_history = false;
  const DgeoSteadyResult lived = MaintainDisplacedGeo(life);
  b.m_prop_kg = lived.propellant_kg * b.m0_kg;
  b.m_tank_kg = o.tank_fraction * b.m_prop_kg;
  // Eqs. 3.32-3.33.
  b.p_sep_max_w = o.t_max_n * o.steady.isp_s * kStandardGravityMS2 / (2.0 * o.eta_sep);
  b.m_sep_kg = o.k_sep_kg_w * b.p_sep_max_w;
  if (b.hybrid) {
    b.a_tf_m2 = b.p_sep_max_w / (o.solar_flux_w_m2 * o.eta_tf) *
                std::cos(b.gamma_sep_max_deg * kDegToRad);  // Eq. 3.34 as printed
    b.m_p_kg = o.sigma_tf_g_m2 * 1e-3 * b.a_tf_m2;
    b.m_gimbal_kg = o.gimbal_fraction * b.m_sep_kg;
    b.sail_area_m2 = o.steady.beta0 * b.m0_kg / (o.sigma_star_g_m2 * 1e-3) + b.a_tf_m2;  // 3.35
    b.sail_side_m = std::sqrt(b.sail_area_m2);
    b.m_s_kg = o.sigma_s_g_m2 * 1e-3 * b.sail_area_m2;
  } else {
    b.m_p_kg = o.k_sa_kg_w * b.p_sep_max_w;
  }
  b.m_other_kg = o.f_other * (b.m0_kg - b.m_prop_kg);
  // Eq. 3.36 (Eq. 3.31 with the default margins).
  const double proven = b.m_prop_kg + b.m_tank_kg + b.m_sep_kg + b.m_gimbal_kg + b.m_other_kg +
                        (b.hybrid ? 0 : b.m_p_kg);
  const double fresh = b.hybrid ? b.m_p_kg + b.m_s_kg : 0.0;
  b.m_pay_kg = b.m0_kg - o.eps_old * proven - o.eps_new * fresh;
  b.feasible = b.m_pay_kg >= 0;
  if (!b.feasible) {
    std::ostringstream os;
    os << "no payload: the other masses exceed m0 = " << b.m0_kg << " kg by " << -b.m_pay_kg
       << " kg over a lifetime of " << o.lifetime_years << " years";
    b.message = os.str();
  }
  b.status = Status::kOk;
  b.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

}  // namespace sailtraj
