#include "sailtraj/lib/ephemeris.h"

#include <erfa.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

constexpr int kFirstYear = 1960;  // kEphemerisFirstEpoch
constexpr int kEndYear = 2100;    // kEphemerisEndEpoch (excluded)

[[noreturn]] void Fail(const std::string& field, const std::string& text, const std::string& why) {
  throw std::invalid_argument(field + ": value \"" + text + "\" " + why);
}

std::string RangeText() {
  return std::string("[") + kEphemerisFirstEpoch + ", " + kEphemerisEndEpoch + ") UTC";
}

// UTC calendar date -> TT two-part Julian date; ERFA's status codes checked by the caller.
struct Converted {
  TtJulianDate tt;
  int dtf_status = 0;
};
Converted UtcToTt(int y, int mo, int d, int h, int mi, double s) {
  Converted c;
  double u1 = 0, u2 = 0, a1 = 0, a2 = 0;
  c.dtf_status = eraDtf2d("UTC", y, mo, d, h, mi, s, &u1, &u2);
  if (c.dtf_status < 0 || c.dtf_status >= 2) return c;
  // Status +1 of eraUtctai is "dubious year" (after ERFA's leap-second table's horizon): the
  // last TAI - UTC is used, as the header says.
  if (eraUtctai(u1, u2, &a1, &a2) < 0) {
    c.dtf_status = -1;
    return c;
  }
  eraTaitt(a1, a2, &c.tt.jd1, &c.tt.jd2);
  return c;
}

TtJulianDate BoundaryTt(int year) { return UtcToTt(year, 1, 1, 0, 0, 0.0).tt; }

int DaysInMonth(int y, int m) {
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return m == 2 && leap ? 29 : kDays[m - 1];
}

void CheckPart(const std::string& field, const std::string& text, const char* name, int v, int lo,
               int hi) {
  if (v >= lo && v <= hi) return;
  std::ostringstream os;
  os << "has " << name << " " << v << " outside [" << lo << ", " << hi << "]";
  Fail(field, text, os.str());
}

}  // namespace

TtJulianDate ParseIsoEpoch(const std::string& text, const std::string& field) {
  static const std::regex kIso(R"(^(\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2}(\.\d{1,9})?)$)");
  std::smatch m;
  if (!std::regex_match(text, m, kIso))
    Fail(field, text, "is not a UTC date YYYY-MM-DDThh:mm:ss[.fff] (e.g. 2027-03-15T00:00:00)");
  const int y = std::stoi(m[1]), mo = std::stoi(m[2]), d = std::stoi(m[3]);
  const int h = std::stoi(m[4]), mi = std::stoi(m[5]);
  const double s = std::stod(m[6]);
  CheckPart(field, text, "month", mo, 1, 12);
  CheckPart(field, text, "day", d, 1, DaysInMonth(y, mo));
  CheckPart(field, text, "hour", h, 0, 23);
  CheckPart(field, text, "minute", mi, 0, 59);
  if (y < kFirstYear || y >= kEndYear)
    Fail(field, text, "is outside the ephemeris range " + RangeText());
  const Converted c = UtcToTt(y, mo, d, h, mi, s);
  if (c.dtf_status >= 2 || c.dtf_status < 0) {
    // eraDtf2d: the seconds run past the end of the day (60 only in a leap second).
    std::ostringstream os;
    os.precision(17);
    os << "has second " << s << " outside [0, 60) (60.x only in a leap second)";
    Fail(field, text, os.str());
  }
  return c.tt;
}

TtJulianDate AddDays(const TtJulianDate& epoch, double days) {
  return {epoch.jd1, epoch.jd2 + days};
}

bool EpochInEphemerisRange(const TtJulianDate& epoch) {
  static const TtJulianDate first = BoundaryTt(kFirstYear), end = BoundaryTt(kEndYear);
  // Differences of the parts first, so that no resolution is lost to the 2.4e6-day jd1.
  const double from_first = (epoch.jd1 - first.jd1) + (epoch.jd2 - first.jd2);
  const double to_end = (end.jd1 - epoch.jd1) + (end.jd2 - epoch.jd2);
  return std::isfinite(from_first) && from_first >= 0.0 && to_end > 0.0;
}

std::string FormatUtcEpoch(const TtJulianDate& epoch) {
  double a1 = 0, a2 = 0, u1 = 0, u2 = 0;
  eraTttai(epoch.jd1, epoch.jd2, &a1, &a2);
  eraTaiutc(a1, a2, &u1, &u2);
  int y = 0, mo = 0, d = 0, hmsf[4] = {0, 0, 0, 0};
  if (eraD2dtf("UTC", 3, u1, u2, &y, &mo, &d, hmsf) < 0) return "invalid";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03d", y, mo, d, hmsf[0], hmsf[1],
                hmsf[2], hmsf[3]);
  return buf;
}

SunMoonState SunMoonEphemeris(const TtJulianDate& epoch, const std::string& field) {
  if (!EpochInEphemerisRange(epoch)) {
    std::ostringstream os;
    os.precision(17);
    os << field << ": TT Julian date " << epoch.Days() << " is outside the ephemeris range "
       << RangeText();
    throw std::invalid_argument(os.str());
  }
  constexpr double kAuPerDayToKmS = kAuKm / kSecondsPerDay;
  double pvh[2][3], pvb[2][3], pvm[2][3];
  eraEpv00(epoch.jd1, epoch.jd2, pvh, pvb);  // status +1 only outside 1900-2100: excluded above
  eraMoon98(epoch.jd1, epoch.jd2, pvm);
  SunMoonState s;
  for (int i = 0; i < 3; ++i) {
    s.sun_r_km(i) = -pvh[0][i] * kAuKm;  // the geocentric Sun is minus the heliocentric Earth
    s.sun_v_kms(i) = -pvh[1][i] * kAuPerDayToKmS;
    s.moon_r_km(i) = pvm[0][i] * kAuKm;
    s.moon_v_kms(i) = pvm[1][i] * kAuPerDayToKmS;
  }
  return s;
}

}  // namespace sailtraj
