#include "sailtraj/scenarios/analysis/mass_budget.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/text_file.h"
#include "sailtraj/lib/validation.h"

namespace sailtraj {

bool MassBudgetOptions::Validate(std::string* message) const {
  auto positive = [](const char* name, double v) -> std::string {
    if (std::isfinite(v) && v > 0) return "";
    return std::string("MassBudgetOptions.") + name + " = " + RoundTripText(v) +
           " must be positive and finite";
  };
  for (const std::string& m :
       {positive("critical_loading_g_m2", critical_loading_g_m2),
        positive("sail_loading_g_m2", sail_loading_g_m2),
        positive("sun_distance_km", sun_distance_km), positive("mu_sun_km3_s2", mu_sun_km3_s2)})
    if (!m.empty()) return ValidIfEmpty(m, message);
  return true;
}

const std::vector<SubsystemFraction>& CommunicationSatelliteFractions() {
  // Paper Table 4, "Fractions" column (communication satellites, Ref. [31]).
  static const std::vector<SubsystemFraction> kTable4 = {
      {"Payload", 0.274}, {"Structure", 0.213}, {"Thermal", 0.036},   {"Power", 0.319},
      {"TT&C", 0.048},    {"ADCS", 0.069},      {"Propulsion", 0.038}};
  return kTable4;
}

std::vector<SubsystemFraction> NormalizedSailcraftFractions() {
  std::vector<SubsystemFraction> out;
  double sum = 0;
  for (const auto& f : CommunicationSatelliteFractions())
    if (f.name != "Propulsion") {
      out.push_back(f);
      sum += f.fraction;
    }
  // Table 4's own fractions add up to 0.997; dividing by the sum of the kept ones (0.959)
  // reproduces its "normalized" column (0.2857, 0.221, 0.0375, 0.3326, 0.0501, 0.0719).
  for (auto& f : out) f.fraction /= sum;
  return out;
}

double CharacteristicAccelerationMmS2(double a0) {
  return a0 * kAccelerationUnitKmS2 * 1e6;  // [km/s^2] -> [mm/s^2]
}

double LightnessNumber(double a0, const MassBudgetOptions& options) {
  // Eq. 63: beta0 = a0,EM r_S^2 / mu_4, all in km and s.
  const double a0_km_s2 = a0 * kAccelerationUnitKmS2;
  return a0_km_s2 * options.sun_distance_km * options.sun_distance_km / options.mu_sun_km3_s2;
}

std::vector<SubsystemMass> SplitNonSailMass(double non_sail_mass_kg) {
  std::vector<SubsystemMass> rows;
  for (const auto& f : NormalizedSailcraftFractions())
    rows.push_back({f.name, f.fraction, f.fraction * non_sail_mass_kg});
  return rows;
}

MassBudget ComputeMassBudget(double a0, double spacecraft_mass_kg,
                             const MassBudgetOptions& options) {
  if (!(std::isfinite(a0) && a0 >= 0))
    throw std::invalid_argument("mass budget: a0 = " + RoundTripText(a0) +
                                " must be finite and non-negative");
  if (!(std::isfinite(spacecraft_mass_kg) && spacecraft_mass_kg > 0))
    throw std::invalid_argument("mass budget: spacecraft mass " +
                                RoundTripText(spacecraft_mass_kg) +
                                " kg must be positive and finite");
  if (std::string m; !options.Validate(&m)) throw std::invalid_argument(m);

  const auto start = std::chrono::steady_clock::now();
  MassBudget b;
  b.a0 = a0;
  b.a0_mm_s2 = CharacteristicAccelerationMmS2(a0);
  b.beta0 = LightnessNumber(a0, options);
  b.spacecraft_mass_kg = spacecraft_mass_kg;
  // Eq. 63: beta0 = sigma* A_s / m_3  ->  A_s = beta0 m_3 / sigma*  (sigma* in kg/m^2).
  b.sail_area_m2 = b.beta0 * spacecraft_mass_kg / (options.critical_loading_g_m2 * 1e-3);
  b.sail_side_m = std::sqrt(b.sail_area_m2);
  b.sail_mass_kg = b.sail_area_m2 * options.sail_loading_g_m2 * 1e-3;  // Eq. 64
  const double non_sail = spacecraft_mass_kg - b.sail_mass_kg;
  b.feasible = non_sail > 0;
  if (!b.feasible) {
    b.message = "the sail alone (" + RoundTripText(b.sail_mass_kg) +
                " kg) is not lighter than the " + RoundTripText(spacecraft_mass_kg) +
                " kg spacecraft: a0 = " + RoundTripText(a0) +
                " needs sail loading below sigma*/beta0 = " +
                RoundTripText(options.critical_loading_g_m2 / b.beta0) + " g/m^2";
  }
  b.rows = SplitNonSailMass(b.feasible ? non_sail : 0.0);
  b.rows.push_back({"Sail", 0.0, b.sail_mass_kg});
  for (const auto& r : b.rows) b.total_kg += r.mass_kg;
  b.status = Status::kOk;
  b.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

}  // namespace sailtraj
