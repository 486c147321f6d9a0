// Launcher performance to a highly elliptical orbit: deliverable mass per launch [kg] as a
// function of the HEO apogee altitude [km], interpolated linearly in a table given as input
// (the paper's Fig. 6 curve is not tabulated; it gives only 335,200 km -> 2 x 1160 kg).
#pragma once

#include <string>
#include <vector>

namespace sailtraj {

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

  const std::vector<double>& apogee_km() const { return apogee_km_; }
  const std::vector<double>& mass_kg() const { return mass_kg_; }
  const std::string& source() const { return source_; }

 private:
  std::vector<double> apogee_km_, mass_kg_;
  std::string source_;
};

}  // namespace sailtraj
