#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hybrid_dynamics.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/mesh/internal/json_fields.h"

namespace sailtraj {
namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

constexpr int kX = 7, kU = 6, kCarried = 4;

ordered_json Row(const double* v, int n) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

using Fields = JsonFields<PoleSitterFormatError>;

// How thrust_control holds the SEP force: the direction q, T = s q / |q| (D85); the only form
// since the slack forms "smoothed_cone" and "squared_equality" were removed.
constexpr char kThrustForm[] = "magnitude_direction";

}  // namespace

PoleSitterColumns ColumnsOf(const PoleSitterSolution& solution) {
  const PoleSitterResult& r = solution.result;
  const double thrust_unit_mN = 1e3 * ThrustUnitNewtons(solution.problem.m0_kg);
  const double se = std::sin(kPoleSitterObliquityDeg * kDegToRad),
               ce = std::cos(kPoleSitterObliquityDeg * kDegToRad);
  PoleSitterColumns c;
  for (size_t i = 0; i < r.t.size(); ++i) {
    const Vec3d pole(se * std::cos(r.t[i]), -se * std::sin(r.t[i]), ce);  // Eq. 13
    c.d_au.push_back((r.x[i].head<3>() - Vec3d(1.0 - r.model.mu, 0, 0)).dot(pole));
    c.thrust_mN.push_back(thrust_unit_mN * r.u[i].tail<3>().norm());
    c.cone_deg.push_back(std::acos(std::clamp(r.u[i](0) / r.u[i].head<3>().norm(), -1.0, 1.0)) /
                         kDegToRad);
    c.mass_kg.push_back(r.x[i](6) * solution.problem.m0_kg);
  }
  return c;
}

ordered_json PoleSitterToJson(const PoleSitterSolution& solution) {
  const PoleSitterOptions& p = solution.problem;
  const PoleSitterResult& r = solution.result;
  if (!r.collocation || r.decision.size() != r.collocation->NumVariables())
    throw PoleSitterFormatError("pole-sitter solution: no transcription or decision vector");
  const OdeCollocation& oc = *r.collocation;
  ordered_json j;
  j["format"] = kPoleSitterFormatV1;
  j["units"] = {{"length", "LU = 1 AU = 149597870.7 km"},
                {"time", "TU = 1 year / (2 pi) = 58.13 days; t = 0 the winter solstice"},
                {"mass", "m0 (problem.m0_kg)"},
                {"thrust", "m0 LU/TU^2 (thrust_mN: mN)"},
                {"frame",
                 "Sun-Earth synodic, origin at the barycentre, Earth at [1 - mu, 0, 0], z along "
                 "the orbital angular momentum"}};
  j["problem"] = {{"beta0", p.beta0},
                  {"d_max_au", p.d_max},
                  {"d_min_au", p.d_min},
                  {"isp_s", p.isp_s},
                  {"m0_kg", p.m0_kg},
                  {"segments", p.segments},
                  {"thrust_slack", kThrustForm},
                  {"slack_epsilon", p.slack_epsilon}};
  j["model"] = {{"mu", r.model.mu},
                {"beta0", r.model.beta0},
                {"exhaust_velocity", r.model.exhaust_velocity},
                {"sail_reflectivity", r.model.optics.sail_reflectivity},
                {"film_reflectivity", r.model.optics.film_reflectivity},
                {"film_area_fraction", r.model.optics.film_area_fraction}};
  j["summary"] = {{"converged", r.summary.converged},
                  {"termination", r.summary.termination},
                  {"iterations", r.summary.iterations},
                  {"kkt_error", r.summary.kkt_error},
                  {"second_order_certified", r.summary.second_order_certified},
                  {"hessian", r.summary.hessian_method},
                  {"constraint_violation", r.summary.constraint_violation},
                  {"dual_infeasibility", r.summary.dual_infeasibility},
                  {"wall_s", r.seconds}};
  j["figures"] = {{"final_mass_kg", r.final_mass_kg},
                  {"propellant_fraction", r.propellant_fraction},
                  {"min_d_au", r.min_d},
                  {"max_d_au", r.max_d},
                  {"peak_thrust_mN", r.peak_thrust_mN}};
  ordered_json steps = ordered_json::array();
  for (const PoleSitterDesignStep& s : solution.steps)
    steps.push_back({{"d_max_au", s.d_max},
                     {"segments", s.segments},
                     {"converged", s.converged},
                     {"iterations", s.iterations},
                     {"wall_s", s.seconds},
                     {"final_mass_kg", s.final_mass_kg}});
  j["steps"] = steps;
  // The variables.
  ordered_json t = ordered_json::array(), x = ordered_json::array(), u = ordered_json::array(),
               s = ordered_json::array(), xi = ordered_json::array(), z = ordered_json::array(),
               zi = ordered_json::array(), q = ordered_json::array();
  for (size_t i = 0; i < r.t.size(); ++i) {
    t.push_back(r.t[i]);
    x.push_back(Row(r.x[i].data(), kX));
    u.push_back(Row(r.u[i].data(), kU));
    s.push_back(r.s[i]);
    q.push_back(Row(r.decision.data() + oc.ControlIndex(static_cast<int>(i)) + 3, 3));
    z.push_back(Row(r.decision.data() + oc.StateIndex(static_cast<int>(i)) + kX, kCarried));
  }
  for (int i = 0; i < oc.NumSegments(); ++i) {
    ordered_json pair = ordered_json::array(), zpair = ordered_json::array();
    for (int k = 0; k < 2; ++k) {
      const Eigen::VectorXd xk = oc.internal_state(r.decision, i, k);
      pair.push_back(Row(xk.data(), kX));
      zpair.push_back(Row(xk.data() + kX, kCarried));
    }
    xi.push_back(pair);
    zi.push_back(zpair);
  }
  j["t"] = t;
  j["x"] = x;
  j["u"] = u;
  j["s"] = s;
  j["thrust_control"] = q;
  j["x_internal"] = xi;
  j["carried"] = z;
  j["carried_internal"] = zi;
  const PoleSitterColumns c = ColumnsOf(solution);
  j["d_au"] = c.d_au;
  j["thrust_mN"] = c.thrust_mN;
  j["cone_deg"] = c.cone_deg;
  j["mass_kg"] = c.mass_kg;
  return j;
}

std::string PoleSitterToText(const PoleSitterSolution& solution) {
  return PoleSitterToJson(solution).dump(1) + "\n";
}

PoleSitterSolution PoleSitterFromJson(const json& j, const std::string& source) {
  const Fields r(source);
  const json& format = r.Member(j, "format");
  if (!format.is_string() || format.get<std::string>() != kPoleSitterFormatV1)
    r.Fail("format", std::string("expected \"") + kPoleSitterFormatV1 + "\", got " +
                         format.dump().substr(0, 60));
  PoleSitterSolution sol;
  PoleSitterOptions& p = sol.problem;
  const json& pj = r.Member(j, "problem");
  p.beta0 = r.NumberAt(pj, "beta0", "problem");
  p.d_max = r.NumberAt(pj, "d_max_au", "problem");
  p.d_min = r.NumberAt(pj, "d_min_au", "problem");
  p.isp_s = r.NumberAt(pj, "isp_s", "problem");
  p.m0_kg = r.NumberAt(pj, "m0_kg", "problem");
  p.segments = r.IntegerAt(pj, "segments", "problem");
  const json& slack = r.Member(pj, "thrust_slack", "problem");
  if (slack != kThrustForm)
    r.Fail("problem.thrust_slack",
           std::string("expected \"") + kThrustForm + "\", got " + slack.dump().substr(0, 60));
  p.slack_epsilon = r.NumberAt(pj, "slack_epsilon", "problem");
  if (const std::string e = p.Validate(); !e.empty()) r.Fail("problem", e);

  PoleSitterResult& res = sol.result;
  const json& sj = r.Member(j, "summary");
  res.summary.converged = r.BooleanAt(sj, "converged", "summary");
  const json& term = r.Member(sj, "termination", "summary");
  if (!term.is_string()) r.Fail("summary.termination", "expected a string");
  res.summary.termination = term.get<std::string>();
  res.summary.iterations = r.IntegerAt(sj, "iterations", "summary");
  res.summary.kkt_error = r.NumberAt(sj, "kkt_error", "summary");
  // Written since D124; older files do not have them.
  if (auto c = sj.find("second_order_certified"); c != sj.end() && c->is_boolean())
    res.summary.second_order_certified = c->get<bool>();
  if (auto h = sj.find("hessian"); h != sj.end() && h->is_string())
    res.summary.hessian_method = h->get<std::string>();
  res.summary.constraint_violation = r.NumberAt(sj, "constraint_violation", "summary");
  res.summary.dual_infeasibility = r.NumberAt(sj, "dual_infeasibility", "summary");
  res.seconds = r.NumberAt(sj, "wall_s", "summary");
  if (auto st = j.find("steps"); st != j.end() && st->is_array())
    for (size_t i = 0; i < st->size(); ++i) {
      const std::string f = "steps[" + std::to_string(i) + "]";
      const json& e = (*st)[i];
      PoleSitterDesignStep s;
      s.d_max = r.NumberAt(e, "d_max_au", f);
      s.segments = static_cast<int>(r.NumberAt(e, "segments", f));
      s.converged = r.BooleanAt(e, "converged", f);
      s.iterations = static_cast<int>(r.NumberAt(e, "iterations", f));
      s.seconds = r.NumberAt(e, "wall_s", f);
      s.final_mass_kg = r.NumberAt(e, "final_mass_kg", f);
      sol.steps.push_back(s);
    }

  // The variables, into a decision vector of the problem's transcription.
  res.model = PoleSitterModel(p);
  res.collocation = PoleSitterTranscription(p);
  const OdeCollocation& oc = *res.collocation;
  const size_t nodes = static_cast<size_t>(oc.NumNodes());
  const json& tj = r.Array(r.Member(j, "t"), nodes, "t");
  const json& xj = r.Array(r.Member(j, "x"), nodes, "x");
  const json& uj = r.Array(r.Member(j, "u"), nodes, "u");
  const std::vector<double> s = r.Numbers(r.Member(j, "s"), nodes, "s");
  const json& qj = r.Array(r.Member(j, "thrust_control"), nodes, "thrust_control");
  const json& ij = r.Array(r.Member(j, "x_internal"), nodes - 1, "x_internal");
  const json& zj = r.Array(r.Member(j, "carried"), nodes, "carried");
  const json& zij = r.Array(r.Member(j, "carried_internal"), nodes - 1, "carried_internal");
  Eigen::VectorXd X = Eigen::VectorXd::Zero(oc.NumVariables());
  auto put_state = [&](int index, const std::vector<double>& v, const std::vector<double>& z) {
    for (int k = 0; k < kX; ++k) X[index + k] = v[k];
    for (int k = 0; k < kCarried; ++k) X[index + kX + k] = z[k];
  };
  const double tf = 2.0 * std::numbers::pi;
  for (size_t i = 0; i < nodes; ++i) {
    const std::string n = "[" + std::to_string(i) + "]";
    const double ti = r.Number(tj[i], "t" + n);
    const double expected = tf * oc.node_fractions()[i];
    if (std::abs(ti - expected) > 1e-9)
      r.Fail("t" + n, "expected the equal-segment node time " + std::to_string(expected) +
                          ", got " + std::to_string(ti));
    put_state(oc.StateIndex(static_cast<int>(i)), r.Numbers(xj[i], kX, "x" + n),
              r.Numbers(zj[i], kCarried, "carried" + n));
    const std::vector<double> ui = r.Numbers(uj[i], kU, "u" + n);
    const std::vector<double> qi = r.Numbers(qj[i], 3, "thrust_control" + n);
    for (int k = 0; k < 3; ++k) X[oc.ControlIndex(static_cast<int>(i)) + k] = ui[k];
    for (int k = 0; k < 3; ++k) X[oc.ControlIndex(static_cast<int>(i)) + 3 + k] = qi[k];
    X[oc.ControlIndex(static_cast<int>(i)) + kU] = s[i];
    if (i + 1 < nodes) {
      const json& pair = r.Array(ij[i], 2, "x_internal" + n);
      const json& zpair = r.Array(zij[i], 2, "carried_internal" + n);
      for (int k = 0; k < 2; ++k) {
        const std::string nk = n + "[" + std::to_string(k) + "]";
        put_state(oc.InternalStateIndex(static_cast<int>(i), k),
                  r.Numbers(pair[k], kX, "x_internal" + nk),
                  r.Numbers(zpair[k], kCarried, "carried_internal" + nk));
      }
    }
  }
  res.decision = X;
  DescribePoleSitter(p, &res);
  return sol;
}

PoleSitterSolution ReadPoleSitterFile(const std::string& path) {
  const std::string text = ReadTextFile(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw PoleSitterFormatError(path + ": not JSON: " + e.what());
  }
  return PoleSitterFromJson(j, path);
}

void WritePoleSitterFile(const PoleSitterSolution& solution, const std::string& path) {
  WriteTextFileAtomically(path, PoleSitterToText(solution));
}

}  // namespace sailtraj
