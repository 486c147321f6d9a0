// Tests of lib/nonideal_sail.h against the paper's formulas written out here independently
// (Ceriotti & McInnes 2011, Eqs. 2-9): the coefficients of Eq. 3 with the paper's optics, the
// tangent form of Eq. 2 against the singularity-free form, the force angle and magnitude of
// Eqs. 5-6, the limits alpha = 0 (the largest acceleration) and 90 deg (none), the ideal
// reflector (the cos^2 law of McInnes 1999) and the black sail, and the largest force angle by
// calculus.
#include "sailtraj/lib/nonideal_sail.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "support/validation_message.h"

namespace sailtraj {
namespace {

using testing::ValidationMessage;

constexpr double kPi = std::numbers::pi;
const Vec3d kE1 = Vec3d::UnitX();  // r1_hat in the Sun-line frame

TEST(ForceCoefficients, ThePapersOpticsGiveG1875AndH0125) {
  // Eq. 3 by hand: g = 1 + 0.9 + 0.05 (0.4 - 0.9) = 1.875, h = 1 - 0.9 - 0.05 (0.4 - 0.9) = 0.125.
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  EXPECT_NEAR(c.g, 1.875, 1e-15);
  EXPECT_NEAR(c.h, 0.125, 1e-15);
  // Without the TFSC the film alone: g = 1 + r_s, h = 1 - r_s.
  NonIdealSailOptics film;
  film.film_area_fraction = 0.0;
  EXPECT_NEAR(ForceCoefficients(film).g, 1.9, 1e-15);
  EXPECT_NEAR(ForceCoefficients(film).h, 0.1, 1e-15);
}

TEST(NonIdealSail, SingularityFreeFormIsEquation2WithTheTangent) {
  // Eq. 2: k [g cos(a) n + h sin(a) t] cos(a), t the unit vector in the sail plane and in the
  // plane of r1_hat and n, pointing away from the Sun line's side: t = (r1_hat - cos(a) n)/sin(a).
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  const double k = 0.037;
  for (double alpha : {0.05, 0.4, 0.9, 1.3, 1.56}) {
    for (double delta : {-2.8, -0.3, 0.0, 1.1, 3.0}) {
      const Vec3d n = ConeClockToSsf(alpha, delta);
      const Vec3d t = (kE1 - std::cos(alpha) * n) / std::sin(alpha);
      // Rounding of e1 - cos(a) n, amplified by 1 / sin(a) <= 20.
      EXPECT_NEAR(t.norm(), 1.0, 1e-14);
      EXPECT_NEAR(t.dot(n), 0.0, 1e-14);
      const Vec3d eq2 =
          k * (c.g * std::cos(alpha) * n + c.h * std::sin(alpha) * t) * std::cos(alpha);
      EXPECT_LT((NonIdealSailAcceleration<double>(c, k, n, kE1) - eq2).norm(), 1e-16);
    }
  }
}

TEST(NonIdealSail, ForceAngleAndMagnitudeAreEquations5And6) {
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  for (double alpha : {0.0, 0.2, 0.7, 1.0, 1.4, 1.57}) {
    const double delta = 0.9;
    const Vec3d a = NonIdealSailAcceleration<double>(c, 1.0, ConeClockToSsf(alpha, delta), kE1);
    // Eq. 5: |a| / k = sqrt(g^2 cos^2 + h^2 sin^2) cos.
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    EXPECT_NEAR(a.norm(), std::sqrt(c.g * c.g * ca * ca + c.h * c.h * sa * sa) * ca, 1e-15);
    EXPECT_NEAR(SailForceMagnitudeFactor<double>(c, alpha), a.norm(), 1e-15);
    // Eq. 6 in its printed tan form (alpha < pi/2).
    const double theta =
        std::atan((c.g - c.h) * std::tan(alpha) / (c.g + c.h * std::tan(alpha) * std::tan(alpha)));
    EXPECT_NEAR(SailForceAngle<double>(c, alpha), theta, 1e-14);
    // Eq. 9: m_hat has the normal's clock and the cone theta; theta <= alpha.
    if (alpha > 0) {
      EXPECT_LT((a.normalized() - SailForceDirection<double>(c, alpha, delta)).norm(), 1e-14);
    }
    EXPECT_LE(SailForceAngle<double>(c, alpha), alpha + 1e-15);
  }
}

TEST(NonIdealSail, SunFacingSailGivesThePapersLargestAcceleration) {
  // alpha = 0: a_s = 1/2 beta0 (m0/m) (1 - mu)/r1^2 g along r1_hat (Eq. 2 with n = t-free),
  // and no other cone gives more (|a_s|/k = sqrt(g^2 c^2 + h^2 s^2) c <= g for g >= h).
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  const double beta0 = 0.05, mu = 3.0404e-6, r1 = 0.99;
  const double k = SailAccelerationScale<double>(beta0, 1.0, mu, 1.0, r1);
  EXPECT_NEAR(k, 0.5 * beta0 * (1 - mu) / (r1 * r1), 1e-17);
  const Vec3d a0 = NonIdealSailAcceleration<double>(c, k, kE1, kE1);
  EXPECT_LT((a0 - 0.5 * beta0 * (1 - mu) / (r1 * r1) * 1.875 * kE1).norm(), 1e-17);
  for (int i = 1; i <= 900; ++i)
    EXPECT_LT(SailForceMagnitudeFactor<double>(c, i * kPi / 1800), c.g) << i;
  // The m0/m factor: at 80 % of m0 the acceleration is 1/0.8 as large.
  EXPECT_NEAR(SailAccelerationScale<double>(beta0, 1.0, mu, 0.8, r1), k / 0.8, 1e-17);
}

TEST(NonIdealSail, EdgeOnSailGivesNoForce) {
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  for (double delta : {0.0, 1.0, -2.5}) {
    const Vec3d n(0.0, std::sin(delta), std::cos(delta));  // exactly in the Sun line's normal plane
    EXPECT_EQ(NonIdealSailAcceleration<double>(c, 0.05, n, kE1).norm(), 0.0);
  }
  EXPECT_LT(SailForceMagnitudeFactor<double>(c, kPi / 2), 1e-16);
}

TEST(NonIdealSail, IdealReflectorIsTheCosineSquaredLaw) {
  // Reflectivity 1 everywhere: g = 2, h = 0, a = beta0 (m0/m)(1 - mu)/r1^2 cos^2(alpha) n,
  // the ideal sail (McInnes 1999, Eq. 2.29 with the lightness number), and theta = alpha.
  NonIdealSailOptics ideal;
  ideal.sail_reflectivity = ideal.film_reflectivity = 1.0;
  const SailForceCoefficients c = ForceCoefficients(ideal);
  EXPECT_EQ(c.g, 2.0);
  EXPECT_EQ(c.h, 0.0);
  const double beta0 = 0.1, mu = 3.0404e-6, m = 0.9, r1 = 1.01;
  const double k = SailAccelerationScale<double>(beta0, 1.0, mu, m, r1);
  for (double alpha : {0.0, 0.3, 0.8, 1.2}) {
    const Vec3d n = ConeClockToSsf(alpha, -1.3);
    const Vec3d expected = beta0 / m * (1 - mu) / (r1 * r1) * std::pow(std::cos(alpha), 2) * n;
    EXPECT_LT((NonIdealSailAcceleration<double>(c, k, n, kE1) - expected).norm(), 1e-16);
    EXPECT_NEAR(SailForceAngle<double>(c, alpha), alpha, 1e-15);
  }
}

TEST(NonIdealSail, BlackSailPushesAlongTheSunlight) {
  // Reflectivity 0: g = h = 1, a = k cos(alpha) r1_hat: absorption of the intercepted flux,
  // proportional to the projected area, along the incoming light; theta = 0.
  NonIdealSailOptics black;
  black.sail_reflectivity = black.film_reflectivity = 0.0;
  const SailForceCoefficients c = ForceCoefficients(black);
  for (double alpha : {0.0, 0.5, 1.1}) {
    const Vec3d a = NonIdealSailAcceleration<double>(c, 0.02, ConeClockToSsf(alpha, 0.4), kE1);
    EXPECT_LT((a - 0.02 * std::cos(alpha) * kE1).norm(), 1e-17);
    EXPECT_NEAR(SailForceAngle<double>(c, alpha), 0.0, 1e-16);
  }
}

TEST(NonIdealSail, LargestForceAngleIsAtTanAlphaSqrtGOverH) {
  // d/dx [(g - h) x / (g + h x^2)] = 0 at x^2 = g/h, so tan(theta_max) = (g - h) / (2 sqrt(g h)):
  // 61.04 deg at alpha = 75.52 deg for the paper's sail. A 0.001-deg scan must find it.
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  const double theta_max = std::atan((c.g - c.h) / (2 * std::sqrt(c.g * c.h)));
  const double alpha_max = std::atan(std::sqrt(c.g / c.h));
  double best = 0, best_alpha = 0;
  for (int i = 0; i <= 90000; ++i) {
    const double alpha = i * kPi / 180000;
    if (SailForceAngle<double>(c, alpha) > best)
      best = SailForceAngle<double>(c, alpha), best_alpha = alpha;
  }
  // theta is flat at its maximum: a scan with cells of 1.7e-5 rad misses it by at most
  // |theta''| (cell/2)^2 / 2 ~ 4 x 7.6e-11 = 3e-10.
  EXPECT_NEAR(best, theta_max, 1e-9);
  EXPECT_NEAR(best_alpha, alpha_max, kPi / 180000);
  EXPECT_NEAR(theta_max * 180 / kPi, 61.04, 0.005);
}

TEST(NonIdealSail, ComplexStepOfTheForceAngleMatchesCentralDifferences) {
  const SailForceCoefficients c = ForceCoefficients(NonIdealSailOptics{});
  using Cd = std::complex<double>;
  for (double alpha : {0.1, 0.8, 1.4}) {
    const double cs = SailForceAngle<Cd>(c, Cd(alpha, 1e-30)).imag() / 1e-30;
    const double h = 1e-6;
    const double cd =
        (SailForceAngle<double>(c, alpha + h) - SailForceAngle<double>(c, alpha - h)) / (2 * h);
    EXPECT_NEAR(cs, cd, 1e-8);  // truncation h^2 |theta'''| / 6 ~ 1e-12, rounding eps / h ~ 1e-10
  }
}

TEST(NonIdealSailOptics, ValidateNamesTheField) {
  NonIdealSailOptics o;
  EXPECT_EQ(ValidationMessage(o), "");
  o.film_reflectivity = 1.5;
  EXPECT_NE(ValidationMessage(o).find("film_reflectivity = 1.5"), std::string::npos)
      << ValidationMessage(o);
}

}  // namespace
}  // namespace sailtraj
