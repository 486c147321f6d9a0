#include "sailtraj/mesh/solution_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sailtraj/lib/text_file.h"

namespace sailtraj {
namespace {

using json = nlohmann::json;

[[noreturn]] void Fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw SolutionFormatError(source + ": field '" + field + "': " + what);
}

const json& Member(const json& obj, const std::string& key, const std::string& source,
                   const std::string& path) {
  const std::string field = path.empty() ? key : path + "." + key;
  if (!obj.is_object()) Fail(source, path.empty() ? "<root>" : path, "expected an object");
  auto it = obj.find(key);
  if (it == obj.end()) Fail(source, field, "missing");
  return *it;
}

double Number(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_number()) Fail(source, field, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(source, field, "not finite");
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const json& j, const std::string& source,
                                   const std::string& field) {
  if (!j.is_array() || j.size() != N)
    Fail(source, field,
         "expected " + std::to_string(N) + " numbers, got " +
             (j.is_array() ? std::to_string(j.size()) + " entries" : j.dump()));
  Eigen::Matrix<double, N, 1> v;
  for (int k = 0; k < N; ++k) v(k) = Number(j[k], source, field + "[" + std::to_string(k) + "]");
  return v;
}

const json& Array(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_array()) Fail(source, field, "expected an array, got " + j.dump().substr(0, 40));
  return j;
}

void NeedSize(const json& j, size_t n, const std::string& source, const std::string& field,
              const std::string& why) {
  if (j.size() != n)
    Fail(source, field,
         "expected " + std::to_string(n) + " entries (" + why + "), got " +
             std::to_string(j.size()));
}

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
  s.converged = g.converged();
  s.iterations = g.num_iterations;
  s.max_constraint = g.final_max_abs_residual;
  s.wall_s = g.time_total;
  return s;
}

void ValidateSolution(const Solution& s, const std::string& source) {
  if (s.phases.empty()) Fail(source, "phases", "no phases");
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const PhaseValues& v = s.phases[p];
    const std::string f = "phases[" + std::to_string(p) + "]";
    const size_t n = v.t.size();
    if (n < 2) Fail(source, f + ".t", "needs at least 2 node times");
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(v.t[i])) Fail(source, f + ".t[" + std::to_string(i) + "]", "not finite");
      if (i > 0 && !(v.t[i] > v.t[i - 1]))
        Fail(source, f + ".t[" + std::to_string(i) + "]", "times must increase strictly");
    }
    auto size = [&](const char* name, size_t got, size_t want, const char* why) {
      if (got != want)
        Fail(source, f + "." + name,
             "expected " + std::to_string(want) + " entries (" + why + "), got " +
                 std::to_string(got));
    };
    size("x", v.x.size(), n, "one per node");
    size("u", v.u.size(), n, "one per node");
    size("udot", v.udot.size(), n - 1, "one per segment");
    size("x_internal", v.x_internal.size(), n - 1, "one per segment");
    size("slack", v.slack.size(), n - 1, "one per segment");
    for (size_t i = 0; i + 1 < n; ++i)
      if (v.slack[i].size() != v.slack[0].size())
        Fail(source, f + ".slack[" + std::to_string(i) + "]",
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
  j["summary"] = {{"converged", s.summary.converged},
                  {"iterations", s.summary.iterations},
                  {"max_constraint", s.summary.max_constraint},
                  {"wall_s", s.summary.wall_s}};
  if (!s.design.empty()) j["design"] = s.design;
  return j;
}

std::string SolutionToText(const Solution& s) { return SolutionToJson(s).dump(1) + "\n"; }

Solution SolutionFromJson(const json& j, const std::string& source) {
  Solution s;
  const json& fmt = Member(j, "format", source, "");
  if (!fmt.is_string() || fmt.get<std::string>() != kSolutionFormatV1)
    Fail(source, "format",
         "expected \"" + std::string(kSolutionFormatV1) + "\", got " + fmt.dump());
  const json& m = Member(j, "model", source, "");
  s.model.mu = Number(Member(m, "mu", source, "model"), source, "model.mu");
  s.model.a0 = Number(Member(m, "a0", source, "model"), source, "model.a0");
  s.model.omega_s = Number(Member(m, "omega_s", source, "model"), source, "model.omega_s");
  s.model.theta_s0 = Number(Member(m, "theta_s0", source, "model"), source, "model.theta_s0");
  s.phi20_deg = Number(Member(m, "phi20_deg", source, "model"), source, "model.phi20_deg");
  if (!(s.model.mu > 0 && s.model.mu < 0.5))
    Fail(source, "model.mu", "must be in (0, 0.5), got " + std::to_string(s.model.mu));
  if (s.model.a0 < 0) Fail(source, "model.a0", "must be >= 0");
  const json& phases = Array(Member(j, "phases", source, ""), source, "phases");
  if (phases.empty()) Fail(source, "phases", "no phases");
  for (size_t p = 0; p < phases.size(); ++p) {
    const std::string f = "phases[" + std::to_string(p) + "]";
    const json& pj = phases[p];
    PhaseValues v;
    const json& name = Member(pj, "name", source, f);
    if (!name.is_string()) Fail(source, f + ".name", "expected a string");
    v.name = name.get<std::string>();
    const json& ctl = Member(pj, "control", source, f);
    if (!ctl.is_string() || !FromString(ctl.get<std::string>(), &v.control))
      Fail(source, f + ".control", "expected \"none\", \"fixed\" or \"free\", got " + ctl.dump());
    const json& on = Member(pj, "sail_on", source, f);
    if (!on.is_boolean()) Fail(source, f + ".sail_on", "expected true or false");
    if (on.get<bool>() != v.sail_on())
      Fail(source, f + ".sail_on", "contradicts control \"" + ToString(v.control) + "\"");
    const json& t = Array(Member(pj, "t", source, f), source, f + ".t");
    const size_t n = t.size();
    if (n < 2) Fail(source, f + ".t", "needs at least 2 node times");
    for (size_t i = 0; i < n; ++i)
      v.t.push_back(Number(t[i], source, f + ".t[" + std::to_string(i) + "]"));
    const json& x = Array(Member(pj, "x", source, f), source, f + ".x");
    NeedSize(x, n, source, f + ".x", "one per node");
    for (size_t i = 0; i < n; ++i)
      v.x.push_back(Vector<6>(x[i], source, f + ".x[" + std::to_string(i) + "]"));
    const json& u = Array(Member(pj, "u", source, f), source, f + ".u");
    NeedSize(u, n, source, f + ".u", "one per node");
    for (size_t i = 0; i < n; ++i)
      v.u.push_back(Vector<3>(u[i], source, f + ".u[" + std::to_string(i) + "]"));
    const json& ud = Array(Member(pj, "udot", source, f), source, f + ".udot");
    NeedSize(ud, n - 1, source, f + ".udot", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i)
      v.udot.push_back(Vector<3>(ud[i], source, f + ".udot[" + std::to_string(i) + "]"));
    const json& xi = Array(Member(pj, "x_internal", source, f), source, f + ".x_internal");
    NeedSize(xi, n - 1, source, f + ".x_internal", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i) {
      const std::string fi = f + ".x_internal[" + std::to_string(i) + "]";
      if (!xi[i].is_array() || xi[i].size() != 2)
        Fail(source, fi, "expected 2 states [x_i2, x_i3]");
      v.x_internal.push_back(
          {Vector<6>(xi[i][0], source, fi + "[0]"), Vector<6>(xi[i][1], source, fi + "[1]")});
    }
    const json& sl = Array(Member(pj, "slack", source, f), source, f + ".slack");
    NeedSize(sl, n - 1, source, f + ".slack", "one per segment");
    for (size_t i = 0; i + 1 < n; ++i) {
      const std::string fi = f + ".slack[" + std::to_string(i) + "]";
      const json& e = Array(sl[i], source, fi);
      Eigen::VectorXd ev(e.size());
      for (size_t k = 0; k < e.size(); ++k)
        ev[k] = Number(e[k], source, fi + "[" + std::to_string(k) + "]");
      v.slack.push_back(ev);
    }
    s.phases.push_back(std::move(v));
  }
  const json& sm = Member(j, "summary", source, "");
  const json& conv = Member(sm, "converged", source, "summary");
  if (!conv.is_boolean()) Fail(source, "summary.converged", "expected true or false");
  s.summary.converged = conv.get<bool>();
  const json& it = Member(sm, "iterations", source, "summary");
  if (!it.is_number_integer()) Fail(source, "summary.iterations", "expected an integer");
  s.summary.iterations = it.get<int>();
  s.summary.max_constraint =
      Number(Member(sm, "max_constraint", source, "summary"), source, "summary.max_constraint");
  s.summary.wall_s = Number(Member(sm, "wall_s", source, "summary"), source, "summary.wall_s");
  if (const auto d = j.find("design"); d != j.end()) {
    if (!d->is_object())
      Fail(source, "design", std::string("expected an object, got ") + d->type_name());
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
