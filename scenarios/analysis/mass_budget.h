// Preliminary spacecraft mass budget (paper Sec. 7.5, Eqs. 63-64, Tables 4-5): the
// lightness number from a0, the sail area from the critical sail loading, the sail mass
// from the sail loading, and the rest of the spacecraft split by the normalised
// communication-satellite mass fractions of Table 4 (propulsion removed).
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/outcome.h"

namespace sailtraj {

struct MassBudgetOptions {
  double critical_loading_g_m2 = 1.53;  // sigma* [g/m^2], critical sail loading (Eq. 63)
  double sail_loading_g_m2 = 10.0;      // sigma_s [g/m^2], sail areal density (Eq. 64)
  double sun_distance_km = 149.6e6;     // r_S [km] at which beta0 is defined (Eq. 63)
  double mu_sun_km3_s2 = kMuSunKm3S2;   // mu_4 [km^3/s^2] (the paper prints e6: a typo)
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// One row of Table 4.
struct SubsystemFraction {
  std::string name;
  double fraction;  // mass fraction of a communication satellite (Ref. [31]) [-]
};
// Table 4 in its order: Payload, Structure, Thermal, Power, TT&C, ADCS, Propulsion.
const std::vector<SubsystemFraction>& CommunicationSatelliteFractions();
// The subsystems that remain with a sail: all but Propulsion, each fraction divided by
// their sum (Table 4's "normalized fractions"; payload 0.274 / 0.959 = 0.2857).
std::vector<SubsystemFraction> NormalizedSailcraftFractions();

// Dimensional characteristic acceleration [mm/s^2] of a dimensionless a0 [DU/TU^2]
// (a0 = 0.1 -> 0.2697 mm/s^2).
double CharacteristicAccelerationMmS2(double a0);
// Lightness number beta0 = a0 r_S^2 / mu_sun (Eq. 63, right-hand side); 0.0455 at a0 = 0.1.
double LightnessNumber(double a0, const MassBudgetOptions& options = MassBudgetOptions());

struct SubsystemMass {
  std::string name;
  double normalized_fraction = 0;  // share of the non-sail mass [-] (0 for the sail row)
  double mass_kg = 0;              // [kg]
};

// The result shape of lib/outcome.h: status kOk for every computed budget, feasible or not (an
// infeasible budget is an answer, not a failure: `feasible` says which, and message says why
// not, empty when feasible); wall_s the time of the computation.
struct MassBudget : Outcome {
  double a0 = 0;                  // [DU/TU^2]
  double a0_mm_s2 = 0;            // [mm/s^2]
  double beta0 = 0;               // lightness number [-]
  double spacecraft_mass_kg = 0;  // m_3 [kg]
  double sail_area_m2 = 0;        // A_s = beta0 m_3 / sigma* (Eq. 63) [m^2]
  double sail_side_m = 0;         // side of a square sail, sqrt(A_s) [m]
  double sail_mass_kg = 0;        // m_s = A_s sigma_s (Eq. 64) [kg]
  // Table 5 rows: Payload, Structure, Thermal, Power, TT&C, ADCS, Sail.
  std::vector<SubsystemMass> rows;
  double total_kg = 0;  // sum of the rows (= m_3 when feasible) [kg]
  // False when the sail alone would weigh as much as the spacecraft
  // (beta0 sigma_s / sigma* >= 1); then the rows other than the sail are zero.
  bool feasible = false;
};

// Splits a non-sail mass [kg] over the normalised fractions (the first six Table 5 rows).
std::vector<SubsystemMass> SplitNonSailMass(double non_sail_mass_kg);

// The budget of one spacecraft of mass m_3 [kg] with characteristic acceleration a0
// [DU/TU^2]. Throws std::invalid_argument naming the argument for a0 < 0, m_3 <= 0, a
// non-finite value or invalid options.
MassBudget ComputeMassBudget(double a0, double spacecraft_mass_kg,
                             const MassBudgetOptions& options = MassBudgetOptions());

}  // namespace sailtraj
