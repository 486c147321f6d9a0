#include "sailtraj/scenarios/transfer/transfer_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sailtraj {

PathConstraintOptions SailPathOptions(const TransferOptions& o) {
  PathConstraintOptions p;
  p.min_earth_altitude_km = o.min_earth_altitude_km;
  p.min_moon_altitude_km = o.min_moon_altitude_km;
  p.rotation_rate = o.rate_limit;
  p.max_rotation_rate_deg_per_day = o.max_rotation_rate_deg_per_day;
  return p;
}

PathConstraintOptions BallisticPathOptions(const TransferOptions& o) {
  PathConstraintOptions p = PathConstraintOptions::None();
  p.earth_altitude = true;
  p.min_earth_altitude_km = o.min_earth_altitude_km;
  p.moon_altitude = true;
  p.min_moon_altitude_km = o.min_moon_altitude_km;
  return p;
}

bool TransferOptions::Validate(std::string* message) const {
  // The message of the first invalid field, "" when every field is valid.
  const std::string why = [&]() -> std::string {
    std::ostringstream os;
    auto bad = [&](const char* field, double v) {
      os << field << ": invalid value " << v;
      return os.str();
    };
    if (geo_steps < 1) return bad("geo_steps", geo_steps);
    if (rate_steps < 0) return bad("rate_steps", rate_steps);
    if (perigee_steps < 1) return bad("perigee_steps", perigee_steps);
    if (!(perigee_altitude_km > -kEarthRadiusKm))
      return bad("perigee_altitude_km", perigee_altitude_km);
    if (!(inclination_deg >= 0 && inclination_deg <= 180))
      return bad("inclination_deg", inclination_deg);
    if (!std::isfinite(argp_deg)) return bad("argp_deg", argp_deg);
    if (!(phi20_grid_step_deg > 0 && phi20_grid_step_deg <= 90))
      return bad("phi20_grid_step_deg", phi20_grid_step_deg);
    if (!(ballistic_days > 0)) return bad("ballistic_days", ballistic_days);
    if (!(node_spacing > 0)) return bad("node_spacing", node_spacing);
    if (!(trim_tolerance_km > 0)) return bad("trim_tolerance_km", trim_tolerance_km);
    if (!(max_rotation_rate_deg_per_day > 0))
      return bad("max_rotation_rate_deg_per_day", max_rotation_rate_deg_per_day);
    if (max_segments < 10) return bad("max_segments", max_segments);
    if (heo_steps < 1) return bad("heo_steps", heo_steps);
    if (phi20_candidates < 1) return bad("phi20_candidates", phi20_candidates);
    if (max_step_halvings < 0) return bad("max_step_halvings", max_step_halvings);
    if (fast_step_iterations < 0) return bad("fast_step_iterations", fast_step_iterations);
    if (slow_step_iterations < 0 ||
        (slow_step_iterations > 0 && slow_step_iterations <= fast_step_iterations))
      return bad("slow_step_iterations", slow_step_iterations);
    if (!(fold_lengthen_days >= 0 && fold_lengthen_days <= 30))
      return bad("fold_lengthen_days", fold_lengthen_days);
    if (max_fold_lengthenings < 0) return bad("max_fold_lengthenings", max_fold_lengthenings);
    if (!(altitude_backoff_margin_km >= 0))
      return bad("altitude_backoff_margin_km", altitude_backoff_margin_km);
    if (altitude_backoff_rounds < 0) return bad("altitude_backoff_rounds", altitude_backoff_rounds);
    if (arrival_phases < 1 || arrival_phases > 100000) return bad("arrival_phases", arrival_phases);
    if (windows_tu.empty()) return "windows_tu: empty list";
    for (size_t k = 0; k < windows_tu.size(); ++k)
      if (!(windows_tu[k] > 0 && windows_tu[k] < 1e3)) {
        os << "windows_tu[" << k << "]: invalid value " << windows_tu[k]
           << " (0 < window < 1000 TU)";
        return os.str();
      }
    if (!(earth_gm_km3_s2 > 0 && std::isfinite(earth_gm_km3_s2)))
      return bad("earth_gm_km3_s2", earth_gm_km3_s2);
    std::string msg;
    if (!solver.Validate(&msg)) return "solver." + msg;
    return "";
  }();
  if (why.empty()) return true;
  if (message != nullptr) *message = why;
  return false;
}

std::pair<double, int> TransferOptions::Guess(int id) const {
  if (id < 0 || id >= NumGuesses())
    throw std::invalid_argument("guess: value " + std::to_string(id) + " is outside 0.." +
                                std::to_string(NumGuesses() - 1));
  return {static_cast<double>(id % arrival_phases) / arrival_phases, id / arrival_phases};
}

double TransferOptions::WindowTu(int window) const {
  if (window < 0 || window >= static_cast<int>(windows_tu.size()))
    throw std::invalid_argument("window: value " + std::to_string(window) + " is outside 0.." +
                                std::to_string(static_cast<int>(windows_tu.size()) - 1));
  return windows_tu[window];
}

}  // namespace sailtraj
