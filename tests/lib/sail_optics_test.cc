// Tests of lib/sail_optics.h: the three models' coefficients against the closed-form forces
// at cone 0 and at a cone angle, their names, and the ideal limits.
#include "sailtraj/lib/sail_optics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sailtraj {
namespace {

TEST(SailOptics, NamesRoundTrip) {
  for (SailOpticsModel m :
       {SailOpticsModel::kIdeal, SailOpticsModel::kOptical, SailOpticsModel::kParametric}) {
    SailOpticsModel back = SailOpticsModel::kIdeal;
    ASSERT_TRUE(FromString(ToString(m), &back)) << ToString(m);
    EXPECT_EQ(back, m);
  }
  SailOpticsModel m = SailOpticsModel::kOptical;
  EXPECT_FALSE(FromString("Ideal", &m));
  EXPECT_FALSE(FromString("mcinnes", &m));
  EXPECT_EQ(m, SailOpticsModel::kOptical);                 // untouched
  EXPECT_EQ(SailOptics().model, SailOpticsModel::kIdeal);  // the default
}

TEST(SailOptics, ForceAtConeZeroIsTheClosedForm) {
  const Vec3d u(1, 0, 0), n(1, 0, 0);
  SailOptics o;
  EXPECT_EQ(SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u), Vec3d(1, 0, 0));
  // Parametric (McInnes 1999, Eq. 2.38 at alpha = 0): the normal force per ideal force is
  // [(1 + r s) + B_f (1 - s) r + (1 - r)(eps_f B_f - eps_b B_b) / (eps_f + eps_b)] / 2.
  o.model = SailOpticsModel::kParametric;
  const double r = 0.88, s = 0.94, ef = 0.05, eb = 0.55, bf = 0.79, bb = 0.55;
  const double expected =
      0.5 * ((1 + r * s) + bf * (1 - s) * r + (1 - r) * (ef * bf - eb * bb) / (ef + eb));
  EXPECT_NEAR(expected, 0.908156, 1e-6);  // 1.8272 + 0.041712 - 0.0526, halved
  const Vec3d ap = SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u);
  EXPECT_NEAR(ap(0), expected, 1e-15);
  EXPECT_EQ(ap(1), 0.0);
  EXPECT_EQ(ap(2), 0.0);
  // Optical (Ceriotti & McInnes Eq. 2 at alpha = 0): k g along the Sun line; k = a0' / 2.
  o.model = SailOpticsModel::kOptical;
  const SailForceCoefficients gh = ForceCoefficients(o.optical);
  EXPECT_NEAR(SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u)(0), gh.g / 2, 1e-15);
  EXPECT_NEAR(gh.g / 2, 0.9375, 1e-15);
}

TEST(SailOptics, AtAConeAngleNormalAndTransverseForcesAreMcInnes) {
  // F_n = [(1 + r s) cos^2 a + B_f (1 - s) r cos a + (1 - r)(...) cos a] / 2 along n and
  // F_t = (1 - r s) cos a sin a / 2 along t (in the sail plane, away from the Sun's side).
  const double al = 0.6;
  const Vec3d n(std::cos(al), std::sin(al), 0);               // u = x: n . u = cos(al)
  const Vec3d u(1, 0, 0), t(std::sin(al), -std::cos(al), 0);  // t . n = 0, t . u = sin(al)
  SailOptics o;
  o.model = SailOpticsModel::kParametric;
  const ParametricSailOptics& p = o.parametric;
  const double r = p.reflectivity, s = p.specular_fraction, c = std::cos(al);
  const double fn = 0.5 * ((1 + r * s) * c * c + p.front_non_lambertian * (1 - s) * r * c +
                           (1 - r) *
                               (p.front_emissivity * p.front_non_lambertian -
                                p.back_emissivity * p.back_non_lambertian) /
                               (p.front_emissivity + p.back_emissivity) * c);
  const double ft = 0.5 * (1 - r * s) * c * std::sin(al);
  const Vec3d a = SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u);
  EXPECT_NEAR(a.dot(n), fn, 1e-15);
  EXPECT_NEAR(a.dot(t), ft, 1e-15);
  // Ideal limit of the parametric model: r = s = 1, no emission term (eps_f B_f = eps_b B_b).
  o.parametric.reflectivity = o.parametric.specular_fraction = 1.0;
  const Vec3d ai = SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u);
  EXPECT_LT((ai - c * c * n).norm(), 1e-15);
  // The optical model agrees with lib/nonideal_sail.h's formula (k = 1/2).
  o.model = SailOpticsModel::kOptical;
  const Vec3d ao = SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u);
  const Vec3d ref = NonIdealSailAcceleration<double>(ForceCoefficients(o.optical), 0.5, n, u);
  EXPECT_LT((ao - ref).norm(), 1e-15);
  // Its ideal limit: reflectivity 1.
  o.optical.sail_reflectivity = o.optical.film_reflectivity = 1.0;
  EXPECT_LT((SailOpticsAcceleration<double>(OpticsCoefficients(o), n, u) - c * c * n).norm(),
            1e-15);
}

TEST(SailOptics, ValidateNamesTheField) {
  SailOptics o;
  o.model = SailOpticsModel::kParametric;
  std::string why;
  EXPECT_TRUE(o.Validate(&why));
  o.parametric.back_non_lambertian = -0.1;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why,
            "ParametricSailOptics.back_non_lambertian = -0.10000000000000001 must be in "
            "[0, 1]");
  o.parametric.back_non_lambertian = 0.5;
  o.parametric.front_emissivity = o.parametric.back_emissivity = 0.0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("front_emissivity + back_emissivity"), std::string::npos);
}

}  // namespace
}  // namespace sailtraj
