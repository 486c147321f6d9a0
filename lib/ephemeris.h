// Geocentric Sun and Moon ephemerides from ERFA (Debian liberfa-dev 2.0, the re-licensed IAU
// SOFA routines), and the epochs they take: a TT Julian date in two parts, read from a UTC
// calendar date "YYYY-MM-DDThh:mm:ss[.fff]".
//
// Frame (docs/ephemeris.md): geocentric, axes of the GCRS (the ICRS axes; the J2000.0 mean
// equator and equinox to within 23 mas), units km and km/s, time TT.
//  - Moon: eraMoon98, the Meeus (1998) series for the geocentric Moon, rotated by ERFA into the
//    GCRS. ERFA's notes: against ELP/MPP02 over 1950-2100, RMS errors 2.9 arcsec in direction,
//    6.1 km in position, 36 mm/s in velocity; worst case 18.3 arcsec, 31.7 km, 172 mm/s.
//  - Sun: minus the heliocentric Earth of eraEpv00 (a simplified VSOP2000 solution, BCRS axes,
//    which are the ICRS axes too), a geometric position (no light time, no aberration). ERFA's
//    notes: against DE405 over 1900-2100, heliocentric position RMS 3.7 km, max 11.2 km;
//    velocity RMS 1.4 mm/s, max 5.0 mm/s. eraEpv00 takes TDB; TT is passed (TDB - TT < 2 ms,
//    an Earth displacement below 60 m).
//   The BCRS -> GCRS coordinate change (relativistic, ~1e-8 of the distance, ~1.5 km at 1 AU)
//   is neglected: both sets of axes are the ICRS's.
//
// Validity range: UTC epochs in [1960-01-01T00:00:00, 2100-01-01T00:00:00). The end is
// eraEpv00's documented 1900-2100 (eraMoon98 is documented over 1950-2100); the start is
// 1960 because UTC, and so ERFA's UTC -> TAI (eraUtctai), begins on 1960 January 1. After the
// last leap second of ERFA's table (2017 January 1 in ERFA 2.0.0), TAI - UTC stays at 37 s:
// future leap seconds are unknown, so a future UTC date maps to TT with an error of a few s
// at most, far below the accuracy of the ephemerides for the Moon (0.5 arcsec/s).
#pragma once

#include <string>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// A TT Julian date jd1 + jd2 [days] (ERFA's two-part form: jd1 the larger part).
struct TtJulianDate {
  double jd1 = 0;
  double jd2 = 0;
  double Days() const { return jd1 + jd2; }
};

// The validity range of the ephemerides, as UTC calendar dates (see the header comment).
inline constexpr const char* kEphemerisFirstEpoch = "1960-01-01T00:00:00";
inline constexpr const char* kEphemerisEndEpoch = "2100-01-01T00:00:00";  // excluded

// "YYYY-MM-DDThh:mm:ss" or "...:ss.fff", a UTC date (the seconds may reach 60.x on a leap
// second), to TT: UTC -> TAI -> TT by eraDtf2d, eraUtctai and eraTaitt. std::invalid_argument
// naming `field` and the text for malformed text, a field out of its range (month 13, day 31 of
// a 30-day month, hour 24) or an epoch outside [kEphemerisFirstEpoch, kEphemerisEndEpoch):
//   "<field>: value \"2027-13-01T00:00:00\" has month 13 outside [1, 12]"
//   "<field>: value \"2150-01-01T00:00:00\" is outside the ephemeris range [1960-01-01T00:00:00,
//    2100-01-01T00:00:00) UTC"
TtJulianDate ParseIsoEpoch(const std::string& text, const std::string& field = "epoch");
// The TT date `days` [days] later (negative: earlier).
TtJulianDate AddDays(const TtJulianDate& epoch, double days);
// True when the TT date is inside the validity range.
bool EpochInEphemerisRange(const TtJulianDate& epoch);
// The UTC calendar text "YYYY-MM-DDThh:mm:ss.fff" of a TT date (TT -> TAI -> UTC), to the ms.
std::string FormatUtcEpoch(const TtJulianDate& epoch);

// Geocentric states at one epoch, GCRS axes [km, km/s].
struct SunMoonState {
  Vec3d sun_r_km;
  Vec3d sun_v_kms;
  Vec3d moon_r_km;
  Vec3d moon_v_kms;
};
// The Sun and the Moon at a TT date; std::invalid_argument naming `field` when it is outside
// the validity range.
SunMoonState SunMoonEphemeris(const TtJulianDate& epoch, const std::string& field = "epoch");

}  // namespace sailtraj
