#include "sailtraj/scenarios/orbits/orbit_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sailtraj/lib/text_file.h"

namespace sailtraj {
namespace {

using nlohmann::json;

std::string Num(double v) {
  // nlohmann's serializer writes the shortest text that reads back to the same double.
  return json(v).dump();
}

[[noreturn]] void Fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw OrbitFormatError(source + ": field '" + field + "': " + what);
}

void RequireFiniteField(const std::string& source, const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(source, field, "value " + std::to_string(v) + " is not finite");
}

const json& Member(const std::string& source, const json& obj, const std::string& key,
                   const std::string& field) {
  const auto it = obj.find(key);
  if (it == obj.end()) Fail(source, field, "missing");
  return *it;
}

double NumberField(const std::string& source, const json& j, const std::string& field) {
  if (!j.is_number()) Fail(source, field, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  RequireFiniteField(source, field, v);
  return v;
}

double NumberMember(const std::string& source, const json& obj, const std::string& key,
                    const std::string& field) {
  return NumberField(source, Member(source, obj, key, field), field);
}

std::string Indexed(const std::string& name, size_t i) {
  return name + "[" + std::to_string(i) + "]";
}

}  // namespace

void ValidateOrbitTable(const OrbitTable& o, const std::string& source) {
  const size_t n = o.t.size();
  RequireFiniteField(source, "model.mu", o.model.mu);
  RequireFiniteField(source, "model.a0", o.model.a0);
  RequireFiniteField(source, "model.omega_s", o.model.omega_s);
  RequireFiniteField(source, "model.theta_s0", o.model.theta_s0);
  RequireFiniteField(source, "steering.alpha_deg", o.cone);
  RequireFiniteField(source, "steering.delta_deg", o.clock);
  if (!(o.model.mu > 0 && o.model.mu < 0.5))
    Fail(source, "model.mu", "value " + Num(o.model.mu) + " is outside (0, 0.5)");
  if (o.model.a0 < 0) Fail(source, "model.a0", "value " + Num(o.model.a0) + " is negative");
  if (!(std::isfinite(o.period) && o.period > 0))
    Fail(source, "period", "value " + Num(o.period) + " must be positive and finite");
  if (o.revolutions < 1)
    Fail(source, "revolutions", "value " + std::to_string(o.revolutions) + " must be >= 1");
  if (n < static_cast<size_t>(kMinOrbitSamples))
    Fail(source, "t",
         std::to_string(n) + " samples; at least " + std::to_string(kMinOrbitSamples) +
             " are required");
  if (o.x.size() != n)
    Fail(source, "x",
         std::to_string(o.x.size()) + " states for " + std::to_string(n) +
             " times in 't' (one state per time required)");
  for (size_t i = 0; i < n; ++i) {
    RequireFiniteField(source, Indexed("t", i), o.t[i]);
    for (int c = 0; c < 6; ++c) RequireFiniteField(source, Indexed(Indexed("x", i), c), o.x[i](c));
  }
  if (o.t[0] != 0.0) Fail(source, "t[0]", "value " + Num(o.t[0]) + " must be 0");
  for (size_t i = 1; i < n; ++i)
    if (!(o.t[i] > o.t[i - 1]))
      Fail(source, Indexed("t", i),
           "times must increase strictly: t[" + std::to_string(i - 1) + "] = " + Num(o.t[i - 1]) +
               ", t[" + std::to_string(i) + "] = " + Num(o.t[i]));
  // The last time is the period, up to the rounding of whoever summed the steps.
  if (std::abs(o.t[n - 1] - o.period) > 1e-9 * o.period)
    Fail(source, Indexed("t", n - 1),
         "value " + Num(o.t[n - 1]) + " must equal the period " + Num(o.period));
  for (size_t k = 0; k < o.monodromy_eigenvalues.size(); ++k) {
    RequireFiniteField(source, Indexed("stability", k), o.monodromy_eigenvalues[k].real());
    RequireFiniteField(source, Indexed("stability", k), o.monodromy_eigenvalues[k].imag());
  }
}

std::string OrbitToJson(const OrbitTable& o) {
  ValidateOrbitTable(o, "orbit to write");
  std::ostringstream os;
  os << "{\n";
  os << "  \"format\": \"" << kOrbitFormatV1 << "\",\n";
  os << "  \"model\": {\"mu\": " << Num(o.model.mu) << ", \"a0\": " << Num(o.model.a0)
     << ", \"omega_s\": " << Num(o.model.omega_s) << ", \"theta_s0\": " << Num(o.model.theta_s0)
     << "},\n";
  os << "  \"steering\": {\"type\": \"cone-clock\", \"alpha_deg\": "
     << Num(ConvertedThatRoundTrips(o.cone, kRadToDeg, kDegToRad))
     << ", \"delta_deg\": " << Num(ConvertedThatRoundTrips(o.clock, kRadToDeg, kDegToRad))
     << "},\n";
  os << "  \"period\": " << Num(o.period) << ",\n";
  os << "  \"revolutions\": " << o.revolutions << ",\n";
  if (!o.monodromy_eigenvalues.empty()) {
    os << "  \"stability\": [";
    for (size_t k = 0; k < o.monodromy_eigenvalues.size(); ++k)
      os << (k ? ", " : "") << "[" << Num(o.monodromy_eigenvalues[k].real()) << ", "
         << Num(o.monodromy_eigenvalues[k].imag()) << "]";
    os << "],\n";
  }
  os << "  \"t\": [\n";
  for (size_t i = 0; i < o.t.size(); ++i)
    os << "    " << Num(o.t[i]) << (i + 1 < o.t.size() ? ",\n" : "\n");
  os << "  ],\n";
  os << "  \"x\": [\n";
  for (size_t i = 0; i < o.x.size(); ++i) {
    os << "    [";
    for (int c = 0; c < 6; ++c) os << (c ? ", " : "") << Num(o.x[i](c));
    os << (i + 1 < o.x.size() ? "],\n" : "]\n");
  }
  os << "  ]\n}\n";
  return os.str();
}

OrbitTable OrbitFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw OrbitFormatError(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw OrbitFormatError(source + ": expected a JSON object at the top");
  OrbitTable o;

  const json& fmt = Member(source, j, "format", "format");
  if (!fmt.is_string() || fmt.get<std::string>() != kOrbitFormatV1)
    Fail(source, "format", "expected \"" + std::string(kOrbitFormatV1) + "\", got " + fmt.dump());

  const json& model = Member(source, j, "model", "model");
  if (!model.is_object()) Fail(source, "model", "expected an object, got " + model.dump());
  o.model.mu = NumberMember(source, model, "mu", "model.mu");
  o.model.a0 = NumberMember(source, model, "a0", "model.a0");
  o.model.omega_s = NumberMember(source, model, "omega_s", "model.omega_s");
  o.model.theta_s0 = NumberMember(source, model, "theta_s0", "model.theta_s0");

  const json& steering = Member(source, j, "steering", "steering");
  if (!steering.is_object()) Fail(source, "steering", "expected an object, got " + steering.dump());
  const json& type = Member(source, steering, "type", "steering.type");
  if (!type.is_string() || type.get<std::string>() != "cone-clock")
    Fail(source, "steering.type", "expected \"cone-clock\", got " + type.dump());
  o.cone = NumberMember(source, steering, "alpha_deg", "steering.alpha_deg") * kDegToRad;
  o.clock = NumberMember(source, steering, "delta_deg", "steering.delta_deg") * kDegToRad;

  o.period = NumberMember(source, j, "period", "period");

  if (const auto it = j.find("revolutions"); it != j.end()) {
    if (!it->is_number_integer())
      Fail(source, "revolutions", "expected an integer, got " + it->dump());
    o.revolutions = it->get<int>();
  }
  if (const auto it = j.find("stability"); it != j.end()) {
    if (!it->is_array()) Fail(source, "stability", "expected an array, got " + it->dump());
    for (size_t k = 0; k < it->size(); ++k) {
      const json& e = (*it)[k];
      const std::string f = Indexed("stability", k);
      if (!e.is_array() || e.size() != 2) Fail(source, f, "expected [re, im], got " + e.dump());
      o.monodromy_eigenvalues.emplace_back(NumberField(source, e[0], f + "[0]"),
                                           NumberField(source, e[1], f + "[1]"));
    }
  }

  const json& t = Member(source, j, "t", "t");
  if (!t.is_array()) Fail(source, "t", "expected an array of numbers");
  o.t.reserve(t.size());
  for (size_t i = 0; i < t.size(); ++i) o.t.push_back(NumberField(source, t[i], Indexed("t", i)));

  const json& x = Member(source, j, "x", "x");
  if (!x.is_array()) Fail(source, "x", "expected an array of [6] arrays");
  o.x.reserve(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const json& row = x[i];
    const std::string f = Indexed("x", i);
    if (!row.is_array() || row.size() != 6)
      Fail(source, f,
           "expected 6 numbers [x, y, z, vx, vy, vz], got " +
               (row.is_array() ? std::to_string(row.size()) + " entries" : row.dump()));
    State6d s;
    for (int c = 0; c < 6; ++c) s(c) = NumberField(source, row[c], Indexed(f, c));
    o.x.push_back(s);
  }
  ValidateOrbitTable(o, source);
  return o;
}

void WriteOrbitFile(const OrbitTable& orbit, const std::string& path) {
  WriteTextFileAtomically(path, OrbitToJson(orbit));
}

OrbitTable ReadOrbitFile(const std::string& path) {
  return OrbitFromJson(ReadTextFile(path), path);
}

}  // namespace sailtraj
