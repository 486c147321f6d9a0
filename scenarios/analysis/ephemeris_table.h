// A table of the geocentric Sun and Moon (lib/ephemeris.h) over a span of epochs: what
// `sailtraj ephemeris` prints and `sailtraj.ephemeris` returns. One validation path for both:
// the numbers are first checked by the field table (ephemeris.days, ephemeris.step_hours;
// scenarios/formats/field_reader.h), the epoch and the span here, with messages naming the field
// and the value ("ephemeris.epoch: value \"2027-13-01T00:00:00\" has month 13 outside [1, 12]").
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sailtraj/lib/ephemeris.h"

namespace sailtraj {

struct EphemerisRow {
  TtJulianDate tt;
  std::string utc;  // "YYYY-MM-DDThh:mm:ss.fff"
  SunMoonState state;
};

// The most rows one table may have (a 100-year table hourly has 876,601).
inline constexpr long kMaxEphemerisRows = 1'000'000;

// Rows at epoch, epoch + step, ... up to epoch + days (the last included when the step divides
// the span; days > 0, step_hours > 0 as the field table checks). std::invalid_argument naming
// "ephemeris.epoch" for a bad epoch text, "ephemeris.days" when the span ends outside the
// ephemeris range and "ephemeris.step_hours" beyond kMaxEphemerisRows rows.
std::vector<EphemerisRow> TabulateEphemeris(const std::string& epoch, double days,
                                            double step_hours);

// The rows as CSV: a header line naming each column with its unit, then one line per row:
// utc, tt_jd, sun_{x,y,z}_km, sun_v{x,y,z}_km_s, moon_{x,y,z}_km, moon_v{x,y,z}_km_s,
// earth_moon_km, sun_distance_au (geocentric, GCRS axes).
void WriteEphemerisCsv(const std::vector<EphemerisRow>& rows, std::ostream& out);

}  // namespace sailtraj
