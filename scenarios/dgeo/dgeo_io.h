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
//   thrust_phi_n, thrust_n, mass_kg); a hybrid transfer (beta0 > 0) adds options beta0,
//   sun_elevation_deg and beta0_step, "continuation" (each step of beta0), the history's sail
//   columns (sail_r, sail_theta, sail_phi, sail_cone_deg, sail_accel_mm_s2) and "solution"
//   (node_fractions, x: the final mesh and its decision vector, which `sailtraj verify`
//   re-propagates).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"

namespace sailtraj {

nlohmann::json DgeoSteadyJson(const DgeoSteadyReport& report);
std::string DgeoHistoryCsv(const DgeoSteadyResult& march);
nlohmann::json DgeoBudgetJson(const DgeoBudgetOptions& options, const DgeoBudget& budget);
inline constexpr char kDgeoTransferFormatV1[] = "sailtraj.dgeo_transfer.v1";
nlohmann::json DgeoTransferJson(const DgeoTransferResult& result);

// What verification needs of a transfer file: the problem, the propellant it claims, the final
// mesh and its decision vector.
struct DgeoTransferSolution {
  DgeoTransferOptions options;
  double propellant_g = 0;
  std::vector<double> node_fractions;
  Eigen::VectorXd x;
};
// std::runtime_error naming what is wrong (format, a missing block or field, a bad option).
DgeoTransferSolution ReadDgeoTransferJson(const nlohmann::json& j);

}  // namespace sailtraj
