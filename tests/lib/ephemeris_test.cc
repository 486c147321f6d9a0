// Tests of lib/ephemeris.h: the UTC date parser and its range, and the ERFA Sun and Moon
// against published almanac facts. Tolerances: ERFA's stated accuracy (eraEpv00 11.2 km,
// eraMoon98 31.7 km / 18.3 arcsec worst case) is far below each fact's own spread, which sets
// the tolerance and is given beside it.
#include "sailtraj/lib/ephemeris.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

double AngleDeg(const Vec3d& a, const Vec3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}

std::string MessageOf(const std::string& text) {
  try {
    ParseIsoEpoch(text, "ephemeris.epoch");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The extreme of f over [from, from + days] sampled every `step_h` hours; *at the epoch.
double Extreme(const TtJulianDate& from, double days, double step_h, bool max,
               const std::function<double(const SunMoonState&)>& f, TtJulianDate* at) {
  double best = max ? -1e300 : 1e300;
  for (double t = 0; t <= days; t += step_h / 24.0) {
    const TtJulianDate e = AddDays(from, t);
    const double v = f(SunMoonEphemeris(e));
    if (max ? v > best : v < best) best = v, *at = e;
  }
  return best;
}

TEST(Ephemeris, UtcToTtIs69184MillisecondsIn2027) {
  // TAI - UTC = 37 s since 2017 January 1 (no leap second announced since), TT - TAI = 32.184 s.
  const TtJulianDate tt = ParseIsoEpoch("2027-03-15T00:00:00");
  const double utc_jd = 2461479.5;  // 2027 March 15, 0h UTC (JD 2451544.5 was 2000 January 1)
  EXPECT_NEAR(((tt.jd1 - utc_jd) + tt.jd2) * kSecondsPerDay, 69.184, 1e-5);
  EXPECT_EQ(FormatUtcEpoch(tt), "2027-03-15T00:00:00.000");
  EXPECT_EQ(FormatUtcEpoch(ParseIsoEpoch("1999-12-31T23:59:59.250")), "1999-12-31T23:59:59.250");
  // 1 January 2000 is JD 2451544.5, so 1 January 1960 is 14610 days earlier (10 leap years).
  const TtJulianDate y2000 = ParseIsoEpoch("2000-01-01T00:00:00");
  EXPECT_NEAR((y2000.jd1 - 2451544.5 + y2000.jd2) * kSecondsPerDay, 32.184 + 32.0, 1e-5);
}

TEST(Ephemeris, LeapSecondIsAcceptedOnlyWhereOneWas) {
  // 2016 December 31 ended with a leap second (23:59:60); 2027 March 14 did not.
  const TtJulianDate leap = ParseIsoEpoch("2016-12-31T23:59:60.5");
  const TtJulianDate after = ParseIsoEpoch("2017-01-01T00:00:00");
  EXPECT_NEAR(((after.jd1 - leap.jd1) + (after.jd2 - leap.jd2)) * kSecondsPerDay, 0.5, 1e-5);
  EXPECT_NE(MessageOf("2027-03-14T23:59:60").find("second 60"), std::string::npos);
}

TEST(Ephemeris, MalformedAndOutOfRangeEpochsNameTheFieldAndValue) {
  const struct {
    const char* text;
    const char* says;
  } rows[] = {
      {"2027-03-15", "is not a UTC date YYYY-MM-DDThh:mm:ss"},
      {"2027-3-15T00:00:00", "is not a UTC date"},
      {"2027-03-15 00:00:00", "is not a UTC date"},
      {"2027-03-15T00:00:00Z", "is not a UTC date"},
      {"tomorrow", "is not a UTC date"},
      {"", "is not a UTC date"},
      {"2027-13-01T00:00:00", "has month 13 outside [1, 12]"},
      {"2027-00-01T00:00:00", "has month 0 outside [1, 12]"},
      {"2027-02-29T00:00:00", "has day 29 outside [1, 28]"},
      {"2027-04-31T00:00:00", "has day 31 outside [1, 30]"},
      {"2027-03-15T24:00:00", "has hour 24 outside [0, 23]"},
      {"2027-03-15T12:60:00", "has minute 60 outside [0, 59]"},
      {"1959-12-31T23:59:59",
       "is outside the ephemeris range [1960-01-01T00:00:00, "
       "2100-01-01T00:00:00) UTC"},
      {"2100-01-01T00:00:00", "is outside the ephemeris range"},
      {"2150-06-01T00:00:00", "is outside the ephemeris range"},
  };
  for (const auto& r : rows) {
    const std::string m = MessageOf(r.text);
    EXPECT_EQ(m.rfind(std::string("ephemeris.epoch: value \"") + r.text + "\" ", 0), 0u) << m;
    EXPECT_NE(m.find(r.says), std::string::npos) << m;
  }
  // 2028 is a leap year; the range's ends.
  EXPECT_NO_THROW(ParseIsoEpoch("2028-02-29T00:00:00"));
  EXPECT_NO_THROW(ParseIsoEpoch("1960-01-01T00:00:00"));
  EXPECT_NO_THROW(ParseIsoEpoch("2099-12-31T23:59:59.999"));
}

TEST(Ephemeris, DatesOutsideTheRangeAreRefusedByTheEphemerisToo) {
  const TtJulianDate last = ParseIsoEpoch("2099-12-31T00:00:00");
  EXPECT_NO_THROW(SunMoonEphemeris(last));
  EXPECT_TRUE(EpochInEphemerisRange(last));
  EXPECT_FALSE(EpochInEphemerisRange(AddDays(last, 1.01)));
  EXPECT_FALSE(EpochInEphemerisRange(AddDays(ParseIsoEpoch("1960-01-01T00:00:00"), -1e-4)));
  try {
    SunMoonEphemeris(AddDays(last, 2.0), "ephemeris.days");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("ephemeris.days: TT Julian date 2488070.50", 0), 0u)
        << e.what();
  }
}

TEST(Ephemeris, EarthSunDistanceAtPerihelionAndAphelion2027) {
  // The Earth's perihelion falls on 2-5 January and its aphelion on 3-6 July; the distances
  // (Earth centre, not the barycentre of the Earth-Moon pair) are 0.98326-0.98333 AU and
  // 1.01664-1.01675 AU in the 2020s (the Moon shifts them by up to 3e-5 AU year to year):
  // 0.98329 +- 1e-4 AU and 1.01670 +- 1e-4 AU (1e-4 AU = 15,000 km >> ERFA's 11 km).
  auto dist_au = [](const SunMoonState& s) { return s.sun_r_km.norm() / kAuKm; };
  TtJulianDate at;
  const double peri = Extreme(ParseIsoEpoch("2026-12-28T00:00:00"), 14, 1, false, dist_au, &at);
  EXPECT_NEAR(peri, 0.98329, 1e-4);
  EXPECT_GE(FormatUtcEpoch(at), "2027-01-02");
  EXPECT_LT(FormatUtcEpoch(at), "2027-01-06");
  const double aph = Extreme(ParseIsoEpoch("2027-06-25T00:00:00"), 20, 1, true, dist_au, &at);
  EXPECT_NEAR(aph, 1.01670, 1e-4);
  EXPECT_GE(FormatUtcEpoch(at), "2027-07-03");
  EXPECT_LT(FormatUtcEpoch(at), "2027-07-07");
}

TEST(Ephemeris, SunDeclinationAtTheJuneSolsticeAndTheMarchEquinox2027) {
  // The June solstice of 2027 is on 21 June at about 14:11 UT, the March equinox on 20 March at
  // about 20:25 UT (equator and equinox of date). The GCRS axes are J2000's: since J2000 the
  // equinox has precessed 0.375 deg along the ecliptic (50.3 arcsec/yr x 27.2 yr), which the Sun
  // covers in 9.2 hours (0.98 deg/day), so in GCRS axes the Sun's declination peaks about 9 h
  // after the solstice, and crosses zero about 9 h after the equinox. The peak is the
  // inclination of the ecliptic of date to the J2000 equator: the obliquity at J2000,
  // 23.43928 deg, less the ecliptic's turning since then (47 arcsec/century about a node near
  // longitude 174 deg: -12.7 arcsec by 2027), 23.4358 deg, the mean obliquity of date
  // (IAU 2006: 23.43928 - 0.01301 T = 23.4357 deg), to within 0.001 deg (the Sun's ecliptic
  // latitude < 1 arcsec, the 15-minute sampling < 0.1 arcsec, ERFA's 11 km ~ 0.015 arcsec).
  auto dec_deg = [](const SunMoonState& s) {
    return std::asin(s.sun_r_km(2) / s.sun_r_km.norm()) * kRadToDeg;
  };
  TtJulianDate at;
  const double dec = Extreme(ParseIsoEpoch("2027-06-15T00:00:00"), 12, 0.25, true, dec_deg, &at);
  EXPECT_NEAR(dec, 23.4357, 0.001);
  EXPECT_GE(FormatUtcEpoch(at), "2027-06-21T12");
  EXPECT_LT(FormatUtcEpoch(at), "2027-06-22T12");
  const SunMoonState eq0 = SunMoonEphemeris(ParseIsoEpoch("2027-03-21T00:00:00"));
  const SunMoonState eq1 = SunMoonEphemeris(ParseIsoEpoch("2027-03-21T12:00:00"));
  EXPECT_LT(eq0.sun_r_km(2), 0.0);
  EXPECT_GT(eq1.sun_r_km(2), 0.0);
}

TEST(Ephemeris, MoonDistanceOverAYearStaysInItsKnownRange) {
  // The Moon's geocentric distance ranges over 356,355-406,720 km (the extreme perigee and
  // apogee of the millennium); every year has a perigee below 360,000 km and an apogee above
  // 405,000 km. Hourly over 2027 (the Moon moves 0.5 deg/h: the hourly extreme is within 10 km).
  auto dist = [](const SunMoonState& s) { return s.moon_r_km.norm(); };
  TtJulianDate at;
  const TtJulianDate jan1 = ParseIsoEpoch("2027-01-01T00:00:00");
  const double lo = Extreme(jan1, 365, 1, false, dist, &at);
  const double hi = Extreme(jan1, 365, 1, true, dist, &at);
  EXPECT_GT(lo, 356355.0 - 31.7);
  EXPECT_LT(lo, 360000.0);
  EXPECT_LT(hi, 406720.0 + 31.7);
  EXPECT_GT(hi, 405000.0);
}

TEST(Ephemeris, SunMoonElongationAtEclipses) {
  // At the greatest eclipse of a central solar eclipse the Moon's shadow axis meets the Earth,
  // so seen from the Earth's centre the Moon is within asin(R_E / d_Moon) ~ 0.95 deg of the Sun;
  // at a total lunar eclipse the Moon is inside the umbra, within ~0.75 deg of the anti-Sun.
  // Times of greatest eclipse (UT, to the minute; the Moon's elongation changes 0.5 deg/h).
  const struct {
    const char* utc;
    double elongation_deg;
  } rows[] = {
      {"2024-04-08T18:17:00", 0.0},    // total solar eclipse, North America
      {"2027-08-02T10:07:00", 0.0},    // total solar eclipse, Spain - North Africa - Egypt
      {"2022-11-08T10:59:00", 180.0},  // total lunar eclipse
      {"2025-03-14T06:59:00", 180.0},  // total lunar eclipse
  };
  for (const auto& r : rows) {
    const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch(r.utc));
    EXPECT_NEAR(AngleDeg(s.sun_r_km, s.moon_r_km), r.elongation_deg, 1.0) << r.utc;
  }
}

TEST(Ephemeris, VelocitiesAreTheDerivativesOfThePositions) {
  // ERFA's velocities are analytic derivatives of its series (eraMoon98 neglects a term below
  // 3 mm/s); a central difference over +-60 s has error ~ a h^2 / 6 < 1e-8 km/s.
  const TtJulianDate e = ParseIsoEpoch("2027-03-15T00:00:00");
  const double h = 60.0 / kSecondsPerDay;
  const SunMoonState a = SunMoonEphemeris(AddDays(e, -h)), b = SunMoonEphemeris(AddDays(e, h));
  const SunMoonState s = SunMoonEphemeris(e);
  EXPECT_LT(((b.sun_r_km - a.sun_r_km) / 120.0 - s.sun_v_kms).norm(), 1e-6);
  EXPECT_LT(((b.moon_r_km - a.moon_r_km) / 120.0 - s.moon_v_kms).norm(), 5e-6);
  // The Earth's orbital speed 29.3-30.3 km/s, the Moon's 0.96-1.09 km/s.
  EXPECT_GT(s.sun_v_kms.norm(), 29.2);
  EXPECT_LT(s.sun_v_kms.norm(), 30.4);
  EXPECT_GT(s.moon_v_kms.norm(), 0.95);
  EXPECT_LT(s.moon_v_kms.norm(), 1.1);
}

}  // namespace
}  // namespace sailtraj
