#include "sailtraj/scenarios/analysis/ephemeris_table.h"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

// The shortest text that reads back to v, as the field table quotes numbers ("40000", "0.1").
std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::vector<EphemerisRow> TabulateEphemeris(const std::string& epoch, double days,
                                            double step_hours) {
  const TtJulianDate start = ParseIsoEpoch(epoch, "ephemeris.epoch");
  const TtJulianDate end = AddDays(start, days);
  if (!EpochInEphemerisRange(end))
    throw std::invalid_argument("ephemeris.days: value " + Shortest(days) + " ends the table at " +
                                FormatUtcEpoch(end) + " UTC, outside the ephemeris range [" +
                                kEphemerisFirstEpoch + ", " + kEphemerisEndEpoch + ") UTC");
  const double step_days = step_hours / 24.0;
  // The last row: the largest k with k step <= days (to a relative 1e-12, so that 1 day in
  // 6-hour steps has its row at 1 day).
  const double count = std::floor(days / step_days * (1 + 1e-12));
  if (!(count + 1 <= static_cast<double>(kMaxEphemerisRows)))
    throw std::invalid_argument("ephemeris.step_hours: value " + Shortest(step_hours) +
                                " gives more than " + std::to_string(kMaxEphemerisRows) +
                                " rows over " + Shortest(days) + " days");
  std::vector<EphemerisRow> rows;
  rows.reserve(static_cast<size_t>(count) + 1);
  for (long k = 0; k <= static_cast<long>(count); ++k) {
    EphemerisRow r;
    r.tt = AddDays(start, k * step_days);
    r.utc = FormatUtcEpoch(r.tt);
    r.state = SunMoonEphemeris(r.tt, "ephemeris.epoch");
    rows.push_back(std::move(r));
  }
  return rows;
}

void WriteEphemerisCsv(const std::vector<EphemerisRow>& rows, std::ostream& out) {
  out << "utc,tt_jd,sun_x_km,sun_y_km,sun_z_km,sun_vx_km_s,sun_vy_km_s,sun_vz_km_s,"
         "moon_x_km,moon_y_km,moon_z_km,moon_vx_km_s,moon_vy_km_s,moon_vz_km_s,earth_moon_km,"
         "sun_distance_au\n";
  for (const EphemerisRow& r : rows) {
    const SunMoonState& s = r.state;
    out << r.utc << "," << std::fixed << std::setprecision(8) << r.tt.Days();
    out << std::setprecision(3);
    for (int i = 0; i < 3; ++i) out << "," << s.sun_r_km(i);
    out << std::setprecision(9);
    for (int i = 0; i < 3; ++i) out << "," << s.sun_v_kms(i);
    out << std::setprecision(3);
    for (int i = 0; i < 3; ++i) out << "," << s.moon_r_km(i);
    out << std::setprecision(9);
    for (int i = 0; i < 3; ++i) out << "," << s.moon_v_kms(i);
    out << std::setprecision(3) << "," << s.moon_r_km.norm() << std::setprecision(9) << ","
        << s.sun_r_km.norm() / kAuKm << "\n";
    out.unsetf(std::ios::floatfield);
  }
}

}  // namespace sailtraj
