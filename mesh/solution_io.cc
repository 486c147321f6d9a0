#include "sailtraj/mesh/solution_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sailtraj/lib/text_file.h"
#include "sailtraj/mesh/internal/json_fields.h"

namespace sailtraj {
namespace {

using json = nlohmann::json;

using Fields = JsonFields<SolutionFormatError>;

json ToJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

}  // namespace

Solution MakeSolution(const Transcription& tr, const Eigen::VectorXd& X, double phi20_deg) {
  Solution s;
  s.model = tr.model();
  s.phi20_deg = phi20_deg;
  s.phases = tr.Unpack(X);
  return s;
}

SolutionSummary MakeSolutionSummary(const GaussNewtonSummary& g) {
  SolutionSummary s;
  s.status = g.converged() ? Status::kOk : Status::kNotConverged;
  s.message = g.message;
  s.iterations = g.num_iterations;
  s.max_constraint = g.final_max_abs_residual;
  s.wall_s = g.time_total;
  return s;
}

void ValidateSolution(const Solution& s, const std::string& source) {
  const Fields r(source);
  if (s.phases.empty()) r.Fail("phases", "no phases");
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const PhaseValues& v = s.phases[p];
    const std::string f = "phases[" + std::to_string(p) + "]";
    const size_t n = v.t.size();
    if (n < 2) r.Fail(f + ".t", "needs at least 2 node times");
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(v.t[i])) r.Fail(f + ".t[" + std::to_string(i) + "]", "not finite");
      if (i > 0 && !(v.t[i] > v.t[i - 1]))
        r.Fail(f + ".t[" + std::to_string(i) + "]", "times must increase strictly");
    }
    auto size = [&](const char* name, size_t got, size_t want, const char* why) {
      if (got != want)
        r.Fail(f + "." + name, "expected " + std::to_string(want) + " entries (" + why + "), got " +
                                   std::to_string(got));
    };
    size("x", v.x.size(), n, "one per node");
    size("u", v.u.size(), n, "one per node");
    size("udot", v.udot.size(), n - 1, "one per segment");
    size("x_internal", v.x_internal.size(), n - 1, "one per segment");
    size("slack", v.slack.size(), n - 1, "one per segment");
    for (size_t i = 0; i + 1 < n; ++i)
      if (v.slack[i].size() != v.slack[0].size())
        r.Fail(f + ".slack[" + std::to_string(i) + "]",
               "expected " + std::to_string(v.slack[0].size()) + " numbers like slack[0], got " +
                   std::to_string(v.slack[i].size()));
  }
}

json SolutionToJson(const Solution& s) {
  ValidateSolution(s);
  json j;
  j["format"] = kSolutionFormatV1;
  j["model"] = {{"mu", s.model.mu},
                {"a0", s.model.a0},
                {"omega_s", s.model.omega_s},
                {"theta_s0", s.model.theta_s0},
                {"phi20_deg", s.phi20_deg}};
  j["phases"] = json::array();
  for (const PhaseValues& v : s.phases) {
    json p;
    p["name"] = v.name;
    p["control"] = ToString(v.control);
    p["sail_on"] = v.sail_on();
    p["t"] = v.t;
    p["x"] = json::array();
    for (const State6d& x : v.x) p["x"].push_back(ToJson(x));
    p["u"] = json::array();
    for (const Vec3d& u : v.u) p["u"].push_back(ToJson(u));
    p["udot"] = json::array();
    for (const Vec3d& u : v.udot) p["udot"].push_back(ToJson(u));
    p["x_internal"] = json::array();
    for (const auto& xi : v.x_internal)
      p["x_internal"].push_back(json::array({ToJson(xi[0]), ToJson(xi[1])}));
    p["slack"] = json::array();
    for (const Eigen::VectorXd& e : v.slack) p["slack"].push_back(ToJson(e));
    j["phases"].push_back(std::move(p));
  }
  j["summary"] = {{"converged", s.summary.ok()},
                  {"iterations", s.summary.iterations},
                  {"max_constraint", s.summary.max_constraint},
                  {"wall_s", s.summary.wall_s}};
  if (!s.design.empty()) j["design"] = s.design;
  return j;
}

std::string SolutionToText(const Solution& s) { return SolutionToJson(s).dump(1) + "\n"; }

Solution SolutionFromJson(const json& j, const std::string& source) {
  const Fields r(source);
  Solution s;
  const json& fmt = r.Member(j, "format");
  if (!fmt.is_string() || fmt.get<std::string>() != kSolutionFormatV1)
    r.Fail("format", "expected \"" + std::string(kSolutionFormatV1) + "\", got " + fmt.dump());
  const json& m = r.Member(j, "model");
  s.model.mu = r.NumberAt(m, "mu", "model");
  s.model.a0 = r.NumberAt(m, "a0", "model");
  s.model.omega_s = r.NumberAt(m, "omega_s", "model");
  s.model.theta_s0 = r.NumberAt(m, "theta_s0", "model");
  s.phi20_deg = r.NumberAt(m, "phi20_deg", "model");
  if (!(s.model.mu > 0 && s.model.mu < 0.5))
    r.Fail("model.mu", "must be in (0, 0.5), got " + std::to_string(s.model.mu));
  if (s.model.a0 < 0) r.Fail("model.a0", "must be >= 0");
  const json& phases = r.Array(r.Member(j, "phases"), "phases");
  if (phases.empty()) r.Fail("phases", "no phases");
  for (size_t p = 0; p < phases.size(); ++p) {
    const std::string f = "phases[" + std::to_string(p) + "]";
    const json& pj = phases[p];
    PhaseValues v;
    const json& name = r.Member(pj, "name", f);
    if (!name.is_string()) r.Fail(f + ".name", "expected a string");
    v.name = name.get<std::string>();
    const json& ctl = r.Member(pj, "control", f);
    if (!ctl.is_string() || !FromString(ctl.get<std::string>(), &v.control))
      r.Fail(f + ".control", "expected \"none\", \"fixed\" or \"free\", got " + ctl.dump());
    if (r.BooleanAt(pj, "sail_on", f) != v.sail_on())
      r.Fail(f + ".sail_on", "contradicts control \"" + ToString(v.control) + "\"");
    const json& t = r.Array(r.Member(pj, "t", f), f + ".t");
    const size_t n = t.size();
    if (n < 2) r.Fail(f + ".t", "needs at least 2 node times");
    for (size_t i = 0; i < n; ++i)
      v.t.push_back(r.Number(t[i], f + ".t[" + std::to_string(i) + "]"));
    const json& x = r.Array(r.Member(pj, "x", f), n, f + ".x", "one per node");
    for (size_t i = 0; i < n; ++i)
      v.x.push_back(r.Vector<6>(x[i], f + ".x[" + std::to_string(i) + "]"));
    const json& u = r.Array(r.Member(pj, "u", f), n, f + ".u", "one per node");
    for (size_t i = 0; i < n; ++i)
      v.u.push_back(r.Vector<3>(u[i], f + ".u[" + std::to_string(i) + "]"));
    const json& ud = r.Array(r.Member(pj, "udot", f), n - 1, f + ".udot", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i)
      v.udot.push_back(r.Vector<3>(ud[i], f + ".udot[" + std::to_string(i) + "]"));
    const json& xi =
        r.Array(r.Member(pj, "x_internal", f), n - 1, f + ".x_internal", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i) {
      const std::string fi = f + ".x_internal[" + std::to_string(i) + "]";
      if (!xi[i].is_array() || xi[i].size() != 2) r.Fail(fi, "expected 2 states [x_i2, x_i3]");
      v.x_internal.push_back(
          {r.Vector<6>(xi[i][0], fi + "[0]"), r.Vector<6>(xi[i][1], fi + "[1]")});
    }
    const json& sl = r.Array(r.Member(pj, "slack", f), n - 1, f + ".slack", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i) {
      const std::string fi = f + ".slack[" + std::to_string(i) + "]";
      const json& e = r.Array(sl[i], fi);
      Eigen::VectorXd ev(e.size());
      for (size_t k = 0; k < e.size(); ++k)
        ev[k] = r.Number(e[k], fi + "[" + std::to_string(k) + "]");
      v.slack.push_back(ev);
    }
    s.phases.push_back(std::move(v));
  }
  const json& sm = r.Member(j, "summary");
  s.summary.status = r.BooleanAt(sm, "converged", "summary") ? Status::kOk : Status::kNotConverged;
  s.summary.iterations = r.IntegerAt(sm, "iterations", "summary");
  s.summary.max_constraint = r.NumberAt(sm, "max_constraint", "summary");
  s.summary.wall_s = r.NumberAt(sm, "wall_s", "summary");
  if (const auto d = j.find("design"); d != j.end()) {
    if (!d->is_object()) r.Fail("design", std::string("expected an object, got ") + d->type_name());
    s.design = *d;
  }
  ValidateSolution(s, source);
  return s;
}

Solution SolutionFromText(const std::string& text, const std::string& source) {
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw SolutionFormatError(source + ": not valid JSON");
  return SolutionFromJson(j, source);
}

Solution ReadSolutionFile(const std::string& path) {
  return SolutionFromText(ReadTextFile(path), path);
}

void WriteSolutionFile(const Solution& solution, const std::string& path) {
  ValidateSolution(solution, path);
  WriteTextFileAtomically(path, SolutionToText(solution));
}

}  // namespace sailtraj
