// Files of the displaced-GEO analyses, shared by the CLI and Python:
// - sailtraj.dgeo_steady.v1 (JSON): "format", "options" (the march's inputs, units in the key
//   names), "orbit" (Table 3.1's minimum-acceleration orbit and the Type I acceleration),
//   "summary" (propellant, the SEP reference, peak thrust, lifetime, maximum m0) and "history",
//   one array per column of the CSV below;
// - the history as CSV with a header line: t_days, chi_deg, psi_deg, side (+1 north, -1 south),
//   sail_pitch_deg, sail_cone_deg, sep_pitch_deg, sep_acceleration_mm_s2, thrust_n, mass_kg;
// - a budget (Table 3.2's column) as a JSON object of its masses [kg], areas [m^2], etc.;
// - sailtraj.dgeo_transfer.v1 (JSON): "options", "summary" (propellant, the impulsive bound,
//   tf, the certificate, the re-propagation errors, the switches), "meshes" (each solve) and
//   "history" (per node: t_days, dr_km, theta_deg, phi_deg, thrust_r_n, thrust_theta_n,
//   thrust_phi_n, thrust_n, mass_kg).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"

namespace sailtraj {

nlohmann::json DgeoSteadyJson(const DgeoSteadyReport& report);
std::string DgeoHistoryCsv(const DgeoSteadyResult& march);
nlohmann::json DgeoBudgetJson(const DgeoBudgetOptions& options, const DgeoBudget& budget);
nlohmann::json DgeoTransferJson(const DgeoTransferResult& result);

}  // namespace sailtraj
