#include "sailtraj/scenarios/dgeo/dgeo_io.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace sailtraj {

using nlohmann::json;

json DgeoSteadyJson(const DgeoSteadyReport& r) {
  const DgeoSteadyOptions& o = r.march.options;
  const DgeoSteadyResult& m = r.march;
  json j;
  j["format"] = "sailtraj.dgeo_steady.v1";
  j["options"] = {{"h_km", o.h_km},
                  {"south", o.south},
                  {"seasonal_switch", o.seasonal_switch},
                  {"beta0", o.beta0},
                  {"m0_kg", o.m0_kg},
                  {"isp_s", o.isp_s},
                  {"days", o.days},
                  {"dt_days", o.dt_days},
                  {"start_day", o.start_day},
                  {"obliquity_deg", o.obliquity_deg},
                  {"year_days", o.year_days}};
  j["orbit"] = {{"h_km", r.orbit.h_km},
                {"rho_km", r.orbit.rho_km},
                {"pitch_deg", r.orbit.pitch_deg},
                {"acceleration_mm_s2", r.orbit.acceleration_mm_s2},
                {"type_i_acceleration_mm_s2", r.orbit.type_i_acceleration_mm_s2},
                {"type_i_excess_percent", r.orbit.type_i_excess_percent}};
  j["summary"] = {{"final_mass_kg", m.final_mass_kg},
                  {"propellant_kg", m.propellant_kg},
                  {"sep_propellant_kg", r.sep.propellant_kg},
                  {"propellant_saved_kg", r.sep.propellant_kg - m.propellant_kg},
                  {"max_thrust_n", m.max_thrust_n},
                  {"max_thrust_day", m.max_thrust_day},
                  {"cone_at_max_thrust_deg", m.cone_at_max_thrust_deg},
                  {"max_pitch_change_per_half_year_deg", m.max_pitch_change_per_half_year_deg},
                  {"mass_fraction", r.mass_fraction},
                  {"sep_lifetime_years", r.sep_lifetime_years},
                  {"lifetime_years", r.lifetime_years >= 0 ? json(r.lifetime_years) : json()},
                  {"max_lifetime_years", r.max_lifetime_years},
                  {"t_max_n", r.t_max_n},
                  {"max_m0_kg", r.max_m0_kg},
                  {"sep_max_m0_kg", r.sep_max_m0_kg},
                  {"nodes", m.nodes},
                  {"wall_s", m.wall_s}};
  j["history"] = {{"t_days", m.t_days},
                  {"chi_deg", m.chi_deg},
                  {"psi_deg", m.psi_deg},
                  {"side", m.side},
                  {"sail_pitch_deg", m.sail_pitch_deg},
                  {"sail_cone_deg", m.sail_cone_deg},
                  {"sep_pitch_deg", m.sep_pitch_deg},
                  {"sep_acceleration_mm_s2", m.sep_acceleration_mm_s2},
                  {"thrust_n", m.thrust_n},
                  {"mass_kg", m.mass_kg}};
  return j;
}

std::string DgeoHistoryCsv(const DgeoSteadyResult& m) {
  std::ostringstream os;
  os << "t_days,chi_deg,psi_deg,side,sail_pitch_deg,sail_cone_deg,sep_pitch_deg,"
        "sep_acceleration_mm_s2,thrust_n,mass_kg\n";
  char line[320];
  for (size_t i = 0; i < m.t_days.size(); ++i) {
    std::snprintf(line, sizeof line, "%.6f,%.12g,%.12g,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                  m.t_days[i], m.chi_deg[i], m.psi_deg[i], m.side[i], m.sail_pitch_deg[i],
                  m.sail_cone_deg[i], m.sep_pitch_deg[i], m.sep_acceleration_mm_s2[i],
                  m.thrust_n[i], m.mass_kg[i]);
    os << line;
  }
  return os.str();
}

json DgeoBudgetJson(const DgeoBudgetOptions& o, const DgeoBudget& b) {
  json j;
  j["h_km"] = o.steady.h_km;
  j["beta0"] = o.steady.beta0;
  j["lifetime_years"] = o.lifetime_years;
  j["t_max_n"] = o.t_max_n;
  j["isp_s"] = o.steady.isp_s;
  j["seasonal_switch"] = o.steady.seasonal_switch;
  j["hybrid"] = b.hybrid;
  j["feasible"] = b.feasible;
  j["message"] = b.message;
  j["m0_kg"] = b.m0_kg;
  j["m_prop_kg"] = b.m_prop_kg;
  j["m_tank_kg"] = b.m_tank_kg;
  j["m_sep_kg"] = b.m_sep_kg;
  j["m_p_kg"] = b.m_p_kg;
  j["m_gimbal_kg"] = b.m_gimbal_kg;
  j["m_s_kg"] = b.m_s_kg;
  j["m_other_kg"] = b.m_other_kg;
  j["m_pay_kg"] = b.m_pay_kg;
  j["sail_side_m"] = b.sail_side_m;
  j["sail_area_m2"] = b.sail_area_m2;
  j["a_tf_m2"] = b.a_tf_m2;
  j["p_sep_max_w"] = b.p_sep_max_w;
  j["gamma_sep_max_deg"] = b.gamma_sep_max_deg;
  j["peak_thrust_day"] = b.peak_thrust_day;
  j["wall_s"] = b.wall_s;
  return j;
}

json DgeoTransferJson(const DgeoTransferResult& r) {
  const DgeoTransferOptions& o = r.options;
  json j;
  j["format"] = kDgeoTransferFormatV1;
  j["options"] = {{"kind", ToString(o.kind)},
                  {"h_km", o.h_km},
                  {"keep_out_km", o.keep_out_km},
                  {"m0_kg", o.m0_kg},
                  {"t_max_n", o.t_max_n},
                  {"isp_s", o.isp_s},
                  {"max_days", o.MaxDays()},
                  {"guess_days", o.guess_days},
                  {"segments", o.segments},
                  {"direction_regularization", o.direction_regularization},
                  {"state_tolerance", o.refine.state_tolerance},
                  {"objective_tolerance", o.refine.objective_tolerance},
                  {"min_switch_fraction", o.refine.min_switch_fraction}};
  const bool hybrid = o.beta0 > 0;  // SEP files stay as they were (D191)
  if (hybrid) {
    j["options"]["beta0"] = o.beta0;
    j["options"]["sun_elevation_deg"] = o.SunElevationDeg();
    j["options"]["beta0_step"] = o.beta0_step;
  }
  j["summary"] = {{"status", ToString(r.status)},
                  {"message", r.message},
                  {"propellant_g", r.propellant_g},
                  {"impulsive_bound_g",
                   std::isfinite(r.impulsive_bound_g) ? json(r.impulsive_bound_g) : json()},
                  {"tf_days", r.tf_days},
                  {"thetaf_deg", r.thetaf_deg},
                  {"segments", r.segments},
                  {"iterations", r.iterations},
                  {"second_order_certified", r.second_order_certified},
                  {"kkt_error", r.kkt_error},
                  {"max_segment_error", r.max_segment_error},
                  {"end_position_error_km", r.end_position_error_km},
                  {"end_velocity_error_m_s", r.end_velocity_error_m_s},
                  {"max_thrust_n", r.max_thrust_n},
                  {"switch_days", r.switch_days},
                  {"switch_segment_days", r.switch_segment_days},
                  {"wall_s", r.wall_s}};
  json meshes = json::array();
  for (const OdeMeshRecord& m : r.meshes)
    meshes.push_back({{"segments", m.segments},
                      {"iterations", m.iterations},
                      {"converged", m.converged},
                      {"objective", m.objective},
                      {"max_error", m.max_error},
                      {"switch_segments", m.switch_segments},
                      {"seconds", m.seconds}});
  j["meshes"] = meshes;
  j["history"] = {{"t_days", r.t_days},
                  {"dr_km", r.dr_km},
                  {"theta_deg", r.theta_deg},
                  {"phi_deg", r.phi_deg},
                  {"thrust_r_n", r.thrust_r_n},
                  {"thrust_theta_n", r.thrust_theta_n},
                  {"thrust_phi_n", r.thrust_phi_n},
                  {"thrust_n", r.thrust_n},
                  {"mass_kg", r.mass_kg}};
  if (hybrid) {
    json steps = json::array();
    for (const DgeoHybridStep& h : r.continuation)
      steps.push_back({{"beta0", h.beta0},
                       {"converged", h.converged},
                       {"propellant_g", h.propellant_g},
                       {"tf_days", h.tf_days},
                       {"segments", h.segments},
                       {"meshes", h.meshes},
                       {"iterations", h.iterations},
                       {"second_order_certified", h.second_order_certified},
                       {"max_segment_error", h.max_segment_error},
                       {"seconds", h.seconds}});
    j["continuation"] = steps;
    j["history"]["sail_r"] = r.sail_r;
    j["history"]["sail_theta"] = r.sail_theta;
    j["history"]["sail_phi"] = r.sail_phi;
    j["history"]["sail_cone_deg"] = r.sail_cone_deg;
    j["history"]["sail_accel_mm_s2"] = r.sail_accel_mm_s2;
    j["solution"] = {{"node_fractions", r.node_fractions},
                     {"x", std::vector<double>(r.x.data(), r.x.data() + r.x.size())}};
  }
  return j;
}

}  // namespace sailtraj

namespace sailtraj {

DgeoTransferSolution ReadDgeoTransferJson(const json& j) {
  if (!j.is_object() || j.value("format", "") != std::string(kDgeoTransferFormatV1))
    throw std::runtime_error(std::string("not a ") + kDgeoTransferFormatV1 + " file");
  if (!j.contains("solution"))
    throw std::runtime_error(
        "it has no \"solution\" block (node fractions and decision vector): only hybrid "
        "transfers (beta0 > 0) record one (D191)");
  DgeoTransferSolution s;
  const json& o = j.at("options");
  if (!FromString(o.at("kind").get<std::string>(), &s.options.kind))
    throw std::runtime_error("options.kind: unknown value " + o.at("kind").dump());
  s.options.h_km = o.at("h_km").get<double>();
  s.options.keep_out_km = o.at("keep_out_km").get<double>();
  s.options.m0_kg = o.at("m0_kg").get<double>();
  s.options.t_max_n = o.at("t_max_n").get<double>();
  s.options.isp_s = o.at("isp_s").get<double>();
  s.options.max_days = o.at("max_days").get<double>();
  s.options.beta0 = o.at("beta0").get<double>();
  s.options.sun_elevation_deg = o.at("sun_elevation_deg").get<double>();
  if (std::string why; !s.options.Validate(&why) || !(s.options.m0_kg > 0))
    throw std::runtime_error("options: " + (why.empty() ? "m0_kg must be > 0" : why));
  s.propellant_g = j.at("summary").at("propellant_g").get<double>();
  s.node_fractions = j.at("solution").at("node_fractions").get<std::vector<double>>();
  const std::vector<double> x = j.at("solution").at("x").get<std::vector<double>>();
  s.x = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  return s;
}

}  // namespace sailtraj
