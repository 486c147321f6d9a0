#include "sailtraj/scenarios/polesitter/pole_sitter_transfer_io.h"

#include <cmath>

#include "sailtraj/lib/constants.h"

namespace sailtraj {

nlohmann::ordered_json PoleSitterTransferToJson(const PoleSitterTransferResult& r) {
  using nlohmann::ordered_json;
  const PoleSitterTransferOptions& o = r.options;
  const TimeWindow w = WindowOf(o.window);
  ordered_json j;
  j["format"] = kPoleSitterTransferFormatV1;
  j["problem"] = {{"window", ToString(o.window)},
                  {"t0_window_tu", {w.t0_lo, w.t0_hi}},
                  {"tf_window_tu", {w.tf_lo, w.tf_hi}},
                  {"d_au", o.d_au},
                  {"m_inj_kg", o.m_inj_kg},
                  {"t_max_n", o.t_max_n},
                  {"isp_s", o.isp_s},
                  {"g0_m_s2", o.g0_m_s2},
                  {"weight", o.weight},
                  {"count_pole_sitting", o.count_pole_sitting},
                  {"min_earth_distance_au", o.min_earth_distance_au},
                  {"segments", o.segments},
                  {"t0_guess_tu", o.t0_guess},
                  {"tf_guess_tu", o.tf_guess},
                  {"direction_regularization", o.direction_regularization},
                  {"state_tolerance", o.refine.state_tolerance},
                  {"objective_tolerance", o.refine.objective_tolerance},
                  {"min_switch_fraction", o.refine.min_switch_fraction},
                  {"mu", kMuSunEarth},
                  {"au_km", kAuKm},
                  {"time_unit_s", kSunEarthTimeUnitS},
                  {"obliquity_deg", kPoleSitterObliquityDeg}};
  j["summary"] = {{"status", ToString(r.status)},
                  {"message", r.message},
                  {"converged", r.ok()},
                  {"verified", r.verified},
                  {"second_order_certified", r.second_order_certified},
                  {"propellant_kg", r.propellant_kg},
                  {"start_mass_kg", r.start_mass_kg},
                  {"final_mass_kg", r.final_mass_kg},
                  {"guess_start_mass_kg", r.guess_start_mass_kg},
                  {"t0_tu", r.t0},
                  {"tf_tu", r.tf},
                  {"t0_days", r.t0_days},
                  {"tf_days", r.tf_days},
                  {"transfer_days", r.transfer_days},
                  {"observation_days", r.observation_days},
                  {"objective", r.objective},
                  {"segments", r.segments},
                  {"iterations", r.iterations},
                  {"kkt_error", r.kkt_error},
                  {"max_segment_error", r.max_segment_error},
                  {"start_error", r.start_error},
                  {"end_error", r.end_error},
                  {"end_propagated_error", r.end_propagated_error},
                  {"max_thrust_n", r.max_thrust_n},
                  {"min_earth_distance_au", r.min_earth_distance_au},
                  {"switch_days", r.switch_days},
                  {"switch_segment_days", r.switch_segment_days},
                  {"wall_s", r.wall_s}};
  ordered_json meshes = ordered_json::array();
  for (const OdeMeshRecord& m : r.meshes)
    meshes.push_back({{"segments", m.segments},
                      {"iterations", m.iterations},
                      {"converged", m.converged},
                      {"objective", m.objective},
                      {"max_error", m.max_error},
                      {"error_segments", m.error_segments},
                      {"switch_segments", m.switch_segments},
                      {"seconds", m.seconds}});
  j["meshes"] = meshes;
  j["transcription"] = {
      {"node_fractions", r.node_fractions},
      {"x", std::vector<double>(r.x.data(), r.x.data() + r.x.size())},
      {"layout",
       "per node [r (3) LU, v (3) LU/TU, m / m_inj, d (3), G] then the two internal states of "
       "each segment (mesh/ode_collocation.h), then t0, tf [TU]"}};
  ordered_json history;
  std::vector<double> t_days, x, y, z, vx, vy, vz, mass, tx, ty, tz, thrust;
  for (size_t i = 0; i < r.t.size(); ++i) {
    const std::vector<double>& s = r.states[i];
    t_days.push_back(r.t[i] * kSunEarthTimeUnitS / kSecondsPerDay);
    x.push_back(s[0]), y.push_back(s[1]), z.push_back(s[2]);
    vx.push_back(s[3]), vy.push_back(s[4]), vz.push_back(s[5]);
    mass.push_back(s[6] * o.m_inj_kg);
    const std::vector<double>& f = r.thrust_n[i];
    tx.push_back(f[0]), ty.push_back(f[1]), tz.push_back(f[2]);
    thrust.push_back(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
  }
  history["t_days"] = t_days;
  history["x_au"] = x, history["y_au"] = y, history["z_au"] = z;
  history["vx"] = vx, history["vy"] = vy, history["vz"] = vz;
  history["mass_kg"] = mass;
  history["thrust_x_n"] = tx, history["thrust_y_n"] = ty, history["thrust_z_n"] = tz;
  history["thrust_n"] = thrust;
  j["history"] = history;
  return j;
}

}  // namespace sailtraj
