// The conical shadows (lib/eclipse.h) with the ERFA Sun and Moon (lib/ephemeris.h) at eclipses
// of record: the Moon's centre in the Earth's umbra at the greatest total lunar eclipse, the
// Moon's umbra on the Earth's surface at the greatest total solar eclipse, its antumbra there
// at an annular one (greatest eclipse times UT to the minute and gamma, the shadow axis'
// least distance from the Earth's centre in Earth radii, from the eclipse canons). gamma to
// 0.015: ERFA's worst 32 km (0.005 R_E), the canons' apparent Sun (light time and aberration,
// 20 arcsec: 37 km at the Moon, 0.006 R_E); the minute of greatest eclipse is at gamma's
// minimum, so its rounding enters at second order.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/eclipse.h"
#include "sailtraj/lib/ephemeris.h"

namespace sailtraj {
namespace {

// The point where the shadow axis (from the Sun through the Moon) meets the Earth's surface,
// 1 km above it; the axis passes gamma Earth radii from the Earth's centre.
Vec3d SubShadowPoint(const SunMoonState& s, double* gamma) {
  const Vec3d d = (s.moon_r_km - s.sun_r_km).normalized();
  const double along = -s.moon_r_km.dot(d);  // the axis' closest approach to the Earth's centre
  const Vec3d closest = s.moon_r_km + along * d;
  *gamma = closest.norm() / kEarthRadiusKm;
  const double back =
      std::sqrt(std::max(0.0, std::pow(kEarthRadiusKm + 1.0, 2) - closest.squaredNorm()));
  return closest - back * d;  // on the Moon's side of the Earth
}

double MoonShadowAt(const Vec3d& p, const SunMoonState& s) {
  return LitFractionBehind<double>(
      ShadowGeometryOf<double>(p, s.sun_r_km, s.moon_r_km, kMoonRadiusKm));
}

TEST(EclipseDates, TotalLunarEclipsesPutTheMoonInTheEarthsUmbra) {
  // 2022-11-08 (umbral magnitude 1.36, gamma 0.2570) and 2025-03-14 (1.18, gamma 0.3485),
  // greatest eclipse; gamma here is the Moon's distance from the anti-Sun axis.
  const struct {
    const char* utc;
    double gamma;
  } rows[] = {{"2022-11-08T10:59:00", 0.2570}, {"2025-03-14T06:59:00", 0.3485}};
  for (const auto& [utc, gamma] : rows) {
    const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch(utc));
    const Vec3d axis = -s.sun_r_km.normalized();
    const Vec3d off = s.moon_r_km - s.moon_r_km.dot(axis) * axis;
    EXPECT_NEAR(off.norm() / kEarthRadiusKm, gamma, 0.015) << utc;
    const double lit = LitFractionBehind<double>(
        ShadowGeometryOf<double>(s.moon_r_km, s.sun_r_km, Vec3d::Zero(), kEarthRadiusKm));
    EXPECT_EQ(lit, 0.0) << utc;
  }
  // A month later the full Moon misses the shadow (2025-04-13, a full Moon without eclipse).
  const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch("2025-04-13T00:22:00"));
  EXPECT_EQ(LitFractionBehind<double>(
                ShadowGeometryOf<double>(s.moon_r_km, s.sun_r_km, Vec3d::Zero(), kEarthRadiusKm)),
            1.0);
}

TEST(EclipseDates, SolarEclipsesPutTheMoonsShadowOnTheEarth) {
  // Total: 2024-04-08 18:17 UT (gamma 0.3431), 2027-08-02 10:07 UT (gamma 0.1421).
  const struct {
    const char* utc;
    double gamma;
  } rows[] = {{"2024-04-08T18:17:00", 0.3431}, {"2027-08-02T10:07:00", 0.1421}};
  for (const auto& [utc, published] : rows) {
    const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch(utc));
    double gamma = 0;
    const Vec3d p = SubShadowPoint(s, &gamma);
    EXPECT_NEAR(gamma, published, 0.015) << utc;
    EXPECT_EQ(MoonShadowAt(p, s), 0.0) << utc;
  }
  // Annular: 2023-10-14 17:59 UT, gamma 0.3753, magnitude 0.952: the Sun's visible fraction at
  // greatest eclipse is 1 - 0.952^2 = 0.094 (flat discs), the magnitude changing by ~0.001
  // over the path's width and with the observer's height: +-0.01.
  const SunMoonState s = SunMoonEphemeris(ParseIsoEpoch("2023-10-14T17:59:00"));
  double gamma = 0;
  const Vec3d p = SubShadowPoint(s, &gamma);
  EXPECT_NEAR(gamma, 0.3753, 0.015);
  EXPECT_NEAR(MoonShadowAt(p, s), 1 - 0.952 * 0.952, 0.01);
}

}  // namespace
}  // namespace sailtraj
