// Launcher performance to a highly elliptical orbit: deliverable mass per launch [kg] as a
// function of the HEO apogee altitude [km], interpolated linearly in a table given as input
// (the paper's Fig. 6 curve is not tabulated; it gives only 335,200 km -> 2 x 1160 kg), and
// optionally extrapolated beyond it by the upper stage's rocket equation.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"

namespace sailtraj {

// Beyond the table, an upper stage's rocket equation (an estimate, not launcher data): the
// stage injects into the HEO with a burn at its perigee, and HEOs of one perigee altitude differ
// only in the perigee speed v_p(h_a) = sqrt(2 mu r_a / (r_p (r_a + r_p))). With the stack at the
// start of that burn unchanged, the mass at burnout (payload plus the stage's dry mass) scales by
// exp(-(v_p(h_a) - v_p(h_ref)) / (Isp g0)), h_ref the table's nearest end:
//   m(h_a) = (m(h_ref) + m_dry) exp(-(v_p(h_a) - v_p(h_ref)) / (Isp g0)) - m_dry.
struct UpperStageModel {
  double isp_s = 0;        // the stage's specific impulse [s]
  double dry_mass_kg = 0;  // its dry mass, carried to the HEO with the payload [kg]
  double perigee_altitude_km = kHeoPerigeeAltitudeKm;  // of every HEO of the table [km]
  double earth_gm_km3_s2 = kMuEarthStandardKm3S2;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
  // Perigee speed of the HEO with this apogee altitude [km/s].
  double PerigeeSpeedKmS(double apogee_km) const;
};

class LauncherPerformance {
 public:
  // Apogee altitudes [km] strictly increasing, masses [kg] positive, same length >= 1.
  // Throws std::invalid_argument naming `source` and the offending entry.
  LauncherPerformance(std::vector<double> apogee_km, std::vector<double> mass_kg,
                      std::string source);

  // CSV text: '#' comment lines and blank lines ignored; one header line
  // "apogee_altitude_km,mass_per_launch_kg"; then one "apogee,mass" row per point.
  // Errors (std::invalid_argument) name `source` and the line number.
  static LauncherPerformance FromCsvText(const std::string& text, const std::string& source);
  // Reads a CSV file (std::runtime_error when it cannot be opened).
  static LauncherPerformance FromCsvFile(const std::string& path);
  // The shipped default, identical to data/soyuz_heo_performance.csv: the paper's single
  // point (Soyuz, HEO apogee 335,200 km -> 2 x 1160 kg = 2320 kg per launch).
  static LauncherPerformance SoyuzPaperPoint();
  static const char* SoyuzPaperPointCsv();

  // Mass per launch [kg] at an apogee altitude [km], by linear interpolation. Apogees up to
  // tolerance_km outside the table are clamped to its nearest end; farther ones throw
  // std::invalid_argument naming the apogee and the table's range.
  double MassPerLaunchKg(double apogee_km, double tolerance_km = 0.0) const;
  // The same inside the table; outside it, the upper stage's rocket equation from the nearest
  // end (UpperStageModel). Throws std::invalid_argument for an invalid model, an apogee that is
  // not finite and positive, or an apogee whose estimate is not a positive mass.
  double MassPerLaunchKg(double apogee_km, const UpperStageModel& stage) const;

  const std::vector<double>& apogee_km() const { return apogee_km_; }
  const std::vector<double>& mass_kg() const { return mass_kg_; }
  const std::string& source() const { return source_; }

 private:
  std::vector<double> apogee_km_, mass_kg_;
  std::string source_;
};

}  // namespace sailtraj
