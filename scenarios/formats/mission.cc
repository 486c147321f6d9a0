#include "sailtraj/scenarios/formats/mission.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/formats/field_reader.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

using nlohmann::json;
using ordered_json = nlohmann::ordered_json;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Show(const json& j) {
  std::string s = j.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// One JSON object of the mission file: typed, range-checked getters that name the field by
// its path, and a final check that every key was known.
class Fields {
 public:
  Fields(const json& j, std::string path, const std::string& source)
      : j_(j), path_(std::move(path)), source_(source) {
    if (!j_.is_object())
      Fail(path_.empty() ? "(document)" : path_, "expected an object, got " + Show(j_));
  }

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw MissionFormatError(source_ + ": " + field + ": " + what);
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* Find(const std::string& key) {
    known_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  // A field of the table (field_reader.h): checked and set in *m; FieldError -> the message
  // with the source.
  void Read(const std::string& key, Mission* m) {
    const json* e = Find(key);
    if (!e) return;
    try {
      SetMissionField(m, Field(Path(key)), *e);
    } catch (const FieldError& err) {
      throw MissionFormatError(source_ + ": " + err.what());
    }
  }
  // A table field's checked value (no setting), nullopt when absent.
  std::optional<json> Checked(const std::string& key) {
    const json* e = Find(key);
    if (!e) return std::nullopt;
    try {
      return CheckField(Field(Path(key)), *e);
    } catch (const FieldError& err) {
      throw MissionFormatError(source_ + ": " + err.what());
    }
  }
  void Text(const std::string& key, std::string* v) {
    const json* e = Find(key);
    if (!e) return;
    if (!e->is_string()) Fail(Path(key), "expected a string, got " + Show(*e));
    *v = e->get<std::string>();
  }
  // A nested object (nullptr-like empty optional when absent).
  bool Child(const std::string& key, std::optional<Fields>* out) {
    const json* e = Find(key);
    if (!e) return false;
    out->emplace(*e, Path(key), source_);
    return true;
  }
  const json* Raw(const std::string& key) { return Find(key); }

  void Done() const {
    for (const auto& item : j_.items()) {
      if (known_.count(item.key())) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      Fail(Path(item.key()), "unknown field (known here: " + list + ")");
    }
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> known_;
};

// theta_s0: "pi", 0 or pi (the symmetric orbit formulation, D12), snapped to exactly 0 or pi.
double SunPhase(Fields& f, const std::string& key, double fallback) {
  const json* e = f.Raw(key);
  if (!e) return fallback;
  if (e->is_string() && e->get<std::string>() == "pi") return std::numbers::pi;
  if (e->is_number()) {
    const double v = e->get<double>();
    if (std::isfinite(v) && std::abs(std::remainder(v, std::numbers::pi)) <= 1e-6)
      return std::abs(std::remainder(v, 2.0 * std::numbers::pi)) < 1.0 ? 0.0 : std::numbers::pi;
  }
  f.Fail(f.Path(key),
         "value " + Show(*e) + " must be 0 or \"pi\" (the Sun on the x-axis at the northern tip)");
}

}  // namespace

VerifyOptions Mission::VerifyOptionsOf() const {
  VerifyOptions v;
  v.min_earth_altitude_km = transfer.min_earth_altitude_km;
  v.min_moon_altitude_km = transfer.min_moon_altitude_km;
  v.rate_limit = transfer.rate_limit;
  v.max_rotation_rate_deg_per_day = transfer.max_rotation_rate_deg_per_day;
  v.perigee_altitude_km = transfer.perigee_altitude_km;
  v.inclination_deg = transfer.inclination_deg;
  v.argp_deg = transfer.argp_deg;
  v.earth_gm_km3_s2 = transfer.earth_gm_km3_s2;
  return v;
}

PairOptions Mission::PairOptionsOf() const {
  PairOptions p = pair;
  p.transfer = transfer;
  return p;
}

Mission MissionFromJson(const std::string& text, const std::string& source,
                        const std::string& base_dir) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw MissionFormatError(source + ": not valid JSON (" + e.what() + ")");
  }
  Mission m;
  Fields top(doc, "", source);
  std::string format;
  top.Text("format", &format);
  if (format != kMissionFormatV1)
    top.Fail("format",
             "expected \"" + std::string(kMissionFormatV1) + "\", got \"" + format + "\"");
  top.Text("name", &m.name);
  top.Read("a0", &m);

  std::optional<Fields> f;
  if (top.Child("target_orbit", &f)) {
    std::string file;
    f->Text("file", &file);
    std::optional<Fields> s;
    const bool has_sso = f->Child("sso", &s);
    if (!file.empty() && has_sso) f->Fail(f->Path("file"), "give either file or sso, not both");
    if (!file.empty()) {
      // Relative to the mission file's folder; kept absolute so that a written mission
      // (MissionToJson) reads back to the same file from anywhere.
      m.target_orbit_file =
          base_dir.empty() || std::filesystem::path(file).is_absolute()
              ? file
              : std::filesystem::absolute(std::filesystem::path(base_dir) / file).string();
    }
    if (has_sso) {
      if (const auto a0 = s->Checked("a0")) {
        if (m.a0_given && a0->get<double>() != m.a0)
          s->Fail(s->Path("a0"), "value " + ShortestText(a0->get<double>()) +
                                     " differs from the mission's a0 " + ShortestText(m.a0));
        SetMissionField(&m, Field("target_orbit.sso.a0"), *a0);
      }
      s->Read("pitch_deg", &m);
      m.sso.theta_s0 = SunPhase(*s, "theta_s0", m.sso.theta_s0);
      s->Read("synodic_periods", &m);
      s->Read("revolutions", &m);
      s->Read("samples", &m);
      s->Done();
    }
    f->Done();
  }
  TransferOptions& t = m.transfer;
  if (top.Child("parking_orbit", &f)) {
    f->Read("perigee_altitude_km", &m);
    f->Read("inclination_deg", &m);
    f->Read("argp_deg", &m);
    f->Done();
  }
  if (top.Child("path_constraints", &f)) {
    f->Read("min_earth_altitude_km", &m);
    f->Read("min_moon_altitude_km", &m);
    f->Read("rate_limit", &m);
    f->Read("max_rotation_rate_deg_per_day", &m);
    f->Done();
  }
  top.Read("ballistic_days", &m);
  if (top.Child("continuation", &f)) {
    f->Read("rate_steps", &m);
    f->Read("geo_steps", &m);
    f->Read("perigee_steps", &m);
    f->Read("heo_steps", &m);
    f->Read("max_step_halvings", &m);
    f->Read("fast_step_iterations", &m);
    f->Read("slow_step_iterations", &m);
    f->Read("secant_predictor", &m);
    f->Read("fold_lengthen_days", &m);
    f->Read("max_fold_lengthenings", &m);
    f->Read("phi20_candidates", &m);
    f->Read("max_segments", &m);
    f->Read("refine_mesh", &m);
    f->Done();
  }
  if (top.Child("guess_grid", &f)) {
    f->Read("arrival_phases", &m);
    if (const json* w = f->Raw("windows_pi")) {
      if (!w->is_array() || w->empty())
        f->Fail(f->Path("windows_pi"), "expected a non-empty list of numbers, got " + Show(*w));
      t.windows_tu.clear();
      FieldSpec window = Field("guess_grid.windows_pi");
      for (size_t k = 0; k < w->size(); ++k) {
        window.name = f->Path("windows_pi") + "[" + std::to_string(k) + "]";
        try {
          t.windows_tu.push_back(ReadNumberField(window, (*w)[k]) * std::numbers::pi);
        } catch (const FieldError& e) {
          throw MissionFormatError(source + ": " + e.what());
        }
      }
    }
    f->Done();
  }
  if (top.Child("solver", &f)) {
    f->Read("max_iterations", &m);
    f->Read("constraint_tolerance", &m);
    f->Read("progress_window", &m);
    f->Read("progress_min_reduction", &m);
    f->Read("watchdog_steps", &m);
    f->Read("watchdog_max_increase", &m);
    f->Read("reuse_factorization_ratio", &m);
    f->Read("refinement_tolerance", &m);
    f->Read("linear_solver", &m);
    f->Read("globalization", &m);
    f->Read("spqr_step", &m);
    f->Done();
  }
  top.Read("earth_gm", &m);
  t.earth_gm_km3_s2 = m.earth_gm == "standard" ? kMuEarthStandardKm3S2 : kMuEarthCr3bpKm3S2;
  if (top.Child("spacecraft2", &f)) {
    f->Read("departure", &m);
    f->Read("turn_nodes", &m);
    f->Read("departure_steps", &m);
    f->Done();
  }
  top.Done();
  try {
    CheckMissionFields(m);
  } catch (const FieldError& e) {
    throw MissionFormatError(source + ": " + e.what());
  }
  // Backstops: the option structs' own checks (they name their field).
  if (std::string e; !t.Validate(&e)) throw MissionFormatError(source + ": " + e);
  if (m.target_orbit_file.empty())
    if (std::string e; !m.sso.Validate(&e))
      throw MissionFormatError(source + ": target_orbit.sso: " + e);
  return m;
}

Mission ReadMissionFile(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return MissionFromJson(ReadTextFile(path), path, dir);
}

std::string MissionToJson(const Mission& m) {
  const TransferOptions& t = m.transfer;
  ordered_json j;
  j["format"] = kMissionFormatV1;
  j["name"] = m.name;
  j["a0"] = m.target_orbit_file.empty() ? m.sso.a0 : m.a0;
  if (!m.target_orbit_file.empty()) {
    j["target_orbit"] = {{"file", m.target_orbit_file}};
  } else {
    j["target_orbit"]["sso"] = {
        {"a0", m.sso.a0},
        {"pitch_deg", ConvertedThatRoundTrips(m.sso.pitch, kRadToDeg, kDegToRad)},
        {"synodic_periods", m.sso.synodic_periods},
        {"revolutions", m.sso.revolutions},
        {"samples", m.sso.samples}};
    if (m.sso.theta_s0 == 0.0)
      j["target_orbit"]["sso"]["theta_s0"] = 0;
    else
      j["target_orbit"]["sso"]["theta_s0"] = "pi";
  }
  j["parking_orbit"] = {{"perigee_altitude_km", t.perigee_altitude_km},
                        {"inclination_deg", t.inclination_deg},
                        {"argp_deg", t.argp_deg}};
  j["path_constraints"] = {{"min_earth_altitude_km", t.min_earth_altitude_km},
                           {"min_moon_altitude_km", t.min_moon_altitude_km},
                           {"rate_limit", t.rate_limit},
                           {"max_rotation_rate_deg_per_day", t.max_rotation_rate_deg_per_day}};
  j["ballistic_days"] = t.ballistic_days;
  j["continuation"] = {{"rate_steps", t.rate_steps},
                       {"geo_steps", t.geo_steps},
                       {"perigee_steps", t.perigee_steps},
                       {"heo_steps", t.heo_steps},
                       {"max_step_halvings", t.max_step_halvings},
                       {"fast_step_iterations", t.fast_step_iterations},
                       {"slow_step_iterations", t.slow_step_iterations},
                       {"secant_predictor", t.secant_predictor},
                       {"fold_lengthen_days", t.fold_lengthen_days},
                       {"max_fold_lengthenings", t.max_fold_lengthenings},
                       {"phi20_candidates", t.phi20_candidates},
                       {"max_segments", t.max_segments},
                       {"refine_mesh", t.refine_mesh}};
  ordered_json windows = ordered_json::array();
  for (double w : t.windows_tu)
    windows.push_back(ConvertedThatRoundTrips(w, 1.0 / std::numbers::pi, std::numbers::pi));
  j["guess_grid"] = {{"arrival_phases", t.arrival_phases}, {"windows_pi", windows}};
  j["solver"] = {
      {"max_iterations", t.solver.max_iterations},
      {"constraint_tolerance", t.solver.constraint_tolerance},
      {"progress_window", t.solver.progress_window},
      {"progress_min_reduction", t.solver.progress_min_reduction},
      {"watchdog_steps", t.solver.watchdog_steps},
      {"watchdog_max_increase", t.solver.watchdog_max_increase},
      {"reuse_factorization_ratio", t.solver.reuse_factorization_ratio},
      {"refinement_tolerance", t.solver.linear_solver_options.refinement_tolerance},
      {"linear_solver", ToString(t.solver.linear_solver_type)},
      {"globalization", ToString(t.solver.globalization)},
      {"spqr_step", t.solver.linear_solver_options.spqr_semi_normal ? "semi-normal" : "apply-q"}};
  j["earth_gm"] = m.earth_gm;
  j["spacecraft2"] = {{"departure", ToString(m.pair.departure)},
                      {"turn_nodes", m.pair.turn_nodes},
                      {"departure_steps", m.pair.departure_steps}};
  return j.dump(2) + "\n";
}

OrbitTable LoadTargetOrbit(const Mission& m) {
  if (m.target_orbit_file.empty()) {
    const SsoResult r = GenerateSso(m.sso);
    if (!r.ok()) throw std::runtime_error("target orbit: the SSO did not converge: " + r.message);
    return r.table;
  }
  OrbitTable o;
  try {
    o = ReadOrbitFile(m.target_orbit_file);
  } catch (const std::exception& e) {
    throw MissionFormatError("target_orbit.file: " + std::string(e.what()));
  }
  if (m.a0_given && o.model.a0 != m.a0)
    throw MissionFormatError("target_orbit.file: the orbit's a0 " + ShortestText(o.model.a0) +
                             " differs from the mission's a0 " + ShortestText(m.a0));
  return o;
}

}  // namespace sailtraj
