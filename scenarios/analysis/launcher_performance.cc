#include "sailtraj/scenarios/analysis/launcher_performance.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/validation.h"

namespace sailtraj {
namespace {

std::string Str(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool ParseDouble(const std::string& text, double* v) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  size_t used = 0;
  try {
    *v = std::stod(t, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == t.size() && std::isfinite(*v);
}

}  // namespace

LauncherPerformance::LauncherPerformance(std::vector<double> apogee_km, std::vector<double> mass_kg,
                                         std::string source)
    : apogee_km_(std::move(apogee_km)), mass_kg_(std::move(mass_kg)), source_(std::move(source)) {
  if (apogee_km_.empty() || apogee_km_.size() != mass_kg_.size())
    throw std::invalid_argument("launcher table '" + source_ + "': needs >= 1 point and as " +
                                "many masses as apogees");
  for (size_t i = 0; i < apogee_km_.size(); ++i) {
    if (!(std::isfinite(apogee_km_[i]) && apogee_km_[i] > 0))
      throw std::invalid_argument("launcher table '" + source_ + "': apogee " + Str(apogee_km_[i]) +
                                  " km must be positive");
    if (!(std::isfinite(mass_kg_[i]) && mass_kg_[i] > 0))
      throw std::invalid_argument("launcher table '" + source_ + "': mass " + Str(mass_kg_[i]) +
                                  " kg at apogee " + Str(apogee_km_[i]) + " km must be positive");
    if (i > 0 && !(apogee_km_[i] > apogee_km_[i - 1]))
      throw std::invalid_argument("launcher table '" + source_ + "': apogees must increase " +
                                  "strictly (" + Str(apogee_km_[i - 1]) + " then " +
                                  Str(apogee_km_[i]) + " km)");
  }
}

LauncherPerformance LauncherPerformance::FromCsvText(const std::string& text,
                                                     const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  std::vector<double> apo, mass;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no);
    const auto comma = t.find(',');
    if (comma == std::string::npos || t.find(',', comma + 1) != std::string::npos)
      throw std::invalid_argument(where + ": expected two comma-separated columns, got '" + t +
                                  "'");
    double a = 0, m = 0;
    const bool numeric =
        ParseDouble(t.substr(0, comma), &a) && ParseDouble(t.substr(comma + 1), &m);
    if (!header_seen) {
      header_seen = true;
      if (!numeric) {
        if (Trim(t.substr(0, comma)) != "apogee_altitude_km" ||
            Trim(t.substr(comma + 1)) != "mass_per_launch_kg")
          throw std::invalid_argument(where + ": expected the header " +
                                      "'apogee_altitude_km,mass_per_launch_kg', got '" + t + "'");
        continue;
      }
      throw std::invalid_argument(where + ": missing the header line " +
                                  "'apogee_altitude_km,mass_per_launch_kg'");
    }
    if (!numeric) throw std::invalid_argument(where + ": '" + t + "' is not two numbers");
    apo.push_back(a);
    mass.push_back(m);
  }
  if (apo.empty()) throw std::invalid_argument(source + ": no data rows");
  return LauncherPerformance(std::move(apo), std::move(mass), source);
}

LauncherPerformance LauncherPerformance::FromCsvFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open launcher table '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return FromCsvText(ss.str(), path);
}

const char* LauncherPerformance::SoyuzPaperPointCsv() {
  return "apogee_altitude_km,mass_per_launch_kg\n335200,2320\n";
}

LauncherPerformance LauncherPerformance::SoyuzPaperPoint() {
  return FromCsvText(SoyuzPaperPointCsv(), "built-in Soyuz point (data/soyuz_heo_performance.csv)");
}

double LauncherPerformance::MassPerLaunchKg(double apogee_km, double tolerance_km) const {
  const double lo = apogee_km_.front(), hi = apogee_km_.back();
  if (!std::isfinite(apogee_km) || apogee_km < lo - tolerance_km || apogee_km > hi + tolerance_km)
    throw std::invalid_argument("apogee altitude " + Str(apogee_km) +
                                " km is outside the launcher table '" + source_ + "' (" + Str(lo) +
                                " to " + Str(hi) + " km, tolerance " + Str(tolerance_km) + " km)");
  if (apogee_km <= lo) return mass_kg_.front();
  if (apogee_km >= hi) return mass_kg_.back();
  size_t k = 1;
  while (apogee_km_[k] < apogee_km) ++k;
  const double w = (apogee_km - apogee_km_[k - 1]) / (apogee_km_[k] - apogee_km_[k - 1]);
  return (1 - w) * mass_kg_[k - 1] + w * mass_kg_[k];
}

bool UpperStageModel::Validate(std::string* message) const {
  if (!(std::isfinite(isp_s) && isp_s > 0))
    return ValidIfEmpty("isp_s: value " + Str(isp_s) + " must be > 0", message);
  if (!(std::isfinite(dry_mass_kg) && dry_mass_kg >= 0))
    return ValidIfEmpty("dry_mass_kg: value " + Str(dry_mass_kg) + " must be >= 0", message);
  if (!(std::isfinite(perigee_altitude_km) && perigee_altitude_km > 0))
    return ValidIfEmpty("perigee_altitude_km: value " + Str(perigee_altitude_km) + " must be > 0",
                        message);
  if (!(std::isfinite(earth_gm_km3_s2) && earth_gm_km3_s2 > 0))
    return ValidIfEmpty("earth_gm_km3_s2: value " + Str(earth_gm_km3_s2) + " must be > 0", message);
  return true;
}

double UpperStageModel::PerigeeSpeedKmS(double apogee_km) const {
  const double rp = kEarthRadiusKm + perigee_altitude_km, ra = kEarthRadiusKm + apogee_km;
  return std::sqrt(2.0 * earth_gm_km3_s2 * ra / (rp * (ra + rp)));
}

double LauncherPerformance::MassPerLaunchKg(double apogee_km, const UpperStageModel& stage) const {
  if (std::string invalid; !stage.Validate(&invalid))
    throw std::invalid_argument("upper stage: " + invalid);
  if (!(std::isfinite(apogee_km) && apogee_km > stage.perigee_altitude_km))
    throw std::invalid_argument("apogee altitude " + Str(apogee_km) +
                                " km must be finite and above the perigee altitude " +
                                Str(stage.perigee_altitude_km) + " km");
  const double lo = apogee_km_.front(), hi = apogee_km_.back();
  if (apogee_km >= lo && apogee_km <= hi) return MassPerLaunchKg(apogee_km);
  const double ref = apogee_km < lo ? lo : hi;
  const double ref_mass = apogee_km < lo ? mass_kg_.front() : mass_kg_.back();
  const double dv_m_s = 1e3 * (stage.PerigeeSpeedKmS(apogee_km) - stage.PerigeeSpeedKmS(ref));
  const double m =
      (ref_mass + stage.dry_mass_kg) * std::exp(-dv_m_s / (stage.isp_s * kStandardGravityMS2)) -
      stage.dry_mass_kg;
  if (!(m > 0))
    throw std::invalid_argument("apogee altitude " + Str(apogee_km) +
                                " km: the upper stage's rocket equation gives no payload (" +
                                Str(m) + " kg)");
  return m;
}

}  // namespace sailtraj
