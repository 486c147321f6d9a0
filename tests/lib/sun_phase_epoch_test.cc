// Tests of lib/sun_phase_epoch.h: the synodic Sun angle is 0 at new Moon (the Sun along +x, the
// Moon's side) and pi at full Moon (published 2027 lunar phases), and the date it returns has the
// requested angle.
#include "sailtraj/lib/sun_phase_epoch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sailtraj {
namespace {

double DaysBetween(const TtJulianDate& a, const TtJulianDate& b) {
  return (b.jd1 - a.jd1) + (b.jd2 - a.jd2);
}

TEST(SunPhaseEpoch, FullAndNewMoonsOf2027) {
  // Eq. 13's Sun direction [cos a, -sin a, 0] from the barycentre: a = 0 puts the Sun on the
  // Moon's side (new Moon), a = pi behind the Earth (full Moon). Published phase tables: new
  // Moon 2027-03-08 09:29 UT, full Moon 2027-03-22 10:44 UT. The phases are defined by ecliptic
  // longitudes, this angle in the Moon's plane (inclined up to 5.1 deg to the ecliptic): the two
  // differ at second order, at most i^2 / 2 = 4.0e-3 rad, 27 min of the angle's 0.2128 rad/day
  // (measured 23 and 25 min); 40 min, which a TT/UTC mix-up (69 s) would not break but an hour's
  // error would.
  const TtJulianDate newm = FirstEpochOfSunAngle(0.0, ParseIsoEpoch("2027-03-01T00:00:00"));
  const TtJulianDate full =
      FirstEpochOfSunAngle(std::numbers::pi, ParseIsoEpoch("2027-03-10T00:00:00"));
  std::printf("angle 0 at %s, pi at %s\n", FormatUtcEpoch(newm).c_str(),
              FormatUtcEpoch(full).c_str());
  const double tolerance_days = 40.0 / 1440.0;
  EXPECT_LT(std::abs(DaysBetween(full, ParseIsoEpoch("2027-03-22T10:44:00"))), tolerance_days);
  EXPECT_LT(std::abs(DaysBetween(newm, ParseIsoEpoch("2027-03-08T09:29:00"))), tolerance_days);
}

TEST(SunPhaseEpoch, TheDateHasTheAngle) {
  const TtJulianDate after = ParseIsoEpoch("2027-03-01T00:00:00");
  for (double a : {-2.5, -0.3, 0.9, 2.0, 3.1}) {
    const TtJulianDate e = FirstEpochOfSunAngle(a, after);
    EXPECT_LT(std::abs(std::remainder(TrueSunAngleAt(e) - a, 2 * std::numbers::pi)), 1e-7);
    const double d = DaysBetween(after, e);
    EXPECT_GE(d, 0.0);
    EXPECT_LT(d, 29.6);  // one synodic month at most
  }
  EXPECT_THROW(FirstEpochOfSunAngle(0.0, ParseIsoEpoch("2099-12-31T00:00:00")),
               std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
