// Physical constants and the canonical units of sailtraj, in one place.
// Sources: paper = van den Oever & Heiligers (2018), Tables 1-2 and Secs. 3.2, 5.3, 7.5;
// ../shared/REFERENCE.md for the values the paper does not print or prints wrongly.
#pragma once

#include <numbers>

namespace sailtraj {

// --- Canonical units (paper Table 1) -------------------------------------------------
inline constexpr double kMuEarthMoon = 0.01215;    // CR3BP mass fraction [-]
inline constexpr double kLengthUnitKm = 384400.0;  // 1 DU = Earth-Moon distance [km]
inline constexpr double kTimeUnitS = 0.3775e6;     // 1 TU [s] (= 4.36921 days)
inline constexpr double kSecondsPerDay = 86400.0;
inline constexpr double kTimeUnitDays = kTimeUnitS / kSecondsPerDay;
inline constexpr double kVelocityUnitKmS = kLengthUnitKm / kTimeUnitS;  // [km/s]
inline constexpr double kAccelerationUnitKmS2 = kLengthUnitKm / (kTimeUnitS * kTimeUnitS);

// --- Sun motion in the synodic frame (paper Table 2, Eqs. 11-13) ----------------------
// Omega_S = P_M / P_syn with the sidereal month 27.3217 d and P_syn = 29.5306 d. Table 1's
// "P_M = 27.4520 d" is just 2*pi*TU and must not be used for Omega_S (REFERENCE.md).
inline constexpr double kOmegaSun = 0.9252;  // [rad/TU]
inline constexpr double kSiderealMonthDays = 27.3217;
inline constexpr double kSynodicMonthDays = 29.5306;
inline constexpr double kEarthYearDays = 365.256;
inline constexpr double kSynodicPeriodTu = 2.0 * std::numbers::pi / kOmegaSun;  // [TU]

// --- Bodies --------------------------------------------------------------------------
// Earth equatorial radius: WGS-84 / IERS value (not printed in the paper).
inline constexpr double kEarthRadiusKm = 6378.137;
// Moon radius: the paper's "four Moon radii = 6,952 km" (Sec. 5.3.2) implies 1738 km.
inline constexpr double kMoonRadiusKm = 1738.0;
// GEO altitude above the Earth's surface (paper Eq. 47 uses it as a radius: a slip).
inline constexpr double kGeoAltitudeKm = 35786.0;
inline constexpr double kGeoRadiusKm = kEarthRadiusKm + kGeoAltitudeKm;  // 42,164 km
// Obliquity of the ecliptic (paper Eq. 17).
inline constexpr double kObliquityDeg = 23.44;
// Earth's gravitational parameter that the CR3BP itself implies with these units:
// (1 - mu) DU^3 / TU^2 = 393,737.9 km^3/s^2. Osculating elements use this value so that
// they describe the two-body orbit the integrated dynamics actually follow near the Earth
// (docs/DECISIONS.md). The standard value is given for reference.
inline constexpr double kMuEarthCr3bpKm3S2 = (1.0 - kMuEarthMoon) * kLengthUnitKm * kLengthUnitKm *
                                             kLengthUnitKm / (kTimeUnitS * kTimeUnitS);
inline constexpr double kMuEarthStandardKm3S2 = 398600.4418;
// Sun's gravitational parameter (the paper prints 1.32712e6: a typo, REFERENCE.md).
inline constexpr double kMuSunKm3S2 = 1.32712e11;

// --- Sail and mission (paper Secs. 3.1, 5.3, 7.5) -------------------------------------
inline constexpr double kDefaultA0 = 0.1;               // characteristic acceleration [DU/TU^2]
inline constexpr double kSsoPitchDeg = -35.26;          // SSO steering: n_SSF = [cos a, 0, sin a]
inline constexpr double kMinEarthAltitudeKm = 3000.0;   // Eq. 43
inline constexpr double kMinMoonAltitudeKm = 6952.0;    // Eq. 44 (four Moon radii)
inline constexpr double kMaxSailRateDegPerDay = 20.0;   // Eq. 45
inline constexpr double kHeoPerigeeAltitudeKm = 250.0;  // Sec. 3.2
inline constexpr double kHeoArgPerigeeDeg = 178.0;
inline constexpr double kHeoInclinationDeg = 6.0;

// --- Sun-Earth CR3BP of the hybrid pole-sitter (Ceriotti & McInnes 2011) ----------------
// The paper prints mu, Isp, g0 and the obliquity; its unit of length is the Sun-Earth distance
// and its unit of time 1/omega (omega = 1, one year = 2 pi), without values. sailtraj takes
// 1 LU = 1 AU and omega = sqrt((GM_sun + GM_E + GM_M) / AU^3) (docs/DECISIONS.md D76).
inline constexpr double kMuSunEarth = 3.0404e-6;     // paper Sec. I, m_EMB / (m_S + m_EMB)
inline constexpr double kAuKm = 149597870.7;         // 1 LU = 1 AU (IAU 2012) [km]
inline constexpr double kMuMoonKm3S2 = 4902.800066;  // GM of the Moon (DE430) [km^3/s^2]
inline constexpr double kMuEarthMoonBarycentreKm3S2 = kMuEarthStandardKm3S2 + kMuMoonKm3S2;
// omega = sqrt((kMuSunKm3S2 + kMuEarthMoonBarycentreKm3S2) / kAuKm^3) [rad/s]; its value
// (std::sqrt is not constexpr; tests/lib/hybrid_dynamics_test.cc checks it): 1 TU = 58.13 d.
inline constexpr double kSunEarthOmegaRadS = 1.9909834006873727e-07;
inline constexpr double kSunEarthTimeUnitS = 1.0 / kSunEarthOmegaRadS;  // 1 TU [s]
inline constexpr double kSunEarthYearDays =                             // 2 pi TU = 365.257 d
    2.0 * std::numbers::pi * kSunEarthTimeUnitS / kSecondsPerDay;
inline constexpr double kSunEarthVelocityUnitMS = kAuKm * 1e3 * kSunEarthOmegaRadS;  // 29.78 km/s
inline constexpr double kSunEarthAccelerationUnitMS2 =  // 1 LU/TU^2 = 5.930 mm/s^2
    kAuKm * 1e3 * kSunEarthOmegaRadS * kSunEarthOmegaRadS;
inline constexpr double kPoleSitterStandardGravityMS2 = 9.81;  // g0 of the paper's nomenclature
inline constexpr double kPoleSitterIspS = 3200.0;              // SEP specific impulse (Sec. I.B)
inline constexpr double kPoleSitterObliquityDeg = 23.5;        // delta_eq (Sec. II; not 23.44)

// Standard gravity, the g0 of a specific impulse (exact, CGPM 1901) [m/s^2].
inline constexpr double kStandardGravityMS2 = 9.80665;
// The Julian year: the thesis's lifetimes in years and its seasonal year [days].
inline constexpr double kJulianYearDays = 365.25;

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Unit helpers.
inline constexpr double KmToDu(double km) { return km / kLengthUnitKm; }
inline constexpr double DaysToTu(double days) { return days / kTimeUnitDays; }
inline constexpr double TuToDays(double tu) { return tu * kTimeUnitDays; }
// Angular rate [deg/day] -> [rad/TU].
inline constexpr double DegPerDayToRadPerTu(double deg_per_day) {
  return deg_per_day * kDegToRad * kTimeUnitDays;
}

}  // namespace sailtraj
