// Tests of lib/libration_points.h: the collinear points are zeros of dU/dx on the x-axis
// (U of paper Eq. 3) and match the published values for mu = 0.01215.
#include "sailtraj/lib/libration_points.h"

#include <gtest/gtest.h>

#include <complex>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {
namespace {

// dU/dx on the x-axis by complex step on EffectivePotential (independent of the closed
// form that CollinearPointX iterates on).
double DUdx(double mu, double x) {
  using Cd = std::complex<double>;
  const Vec3<Cd> r(Cd(x, 1e-30), Cd(0), Cd(0));
  return EffectivePotential<Cd>(mu, r).imag() / 1e-30;
}

TEST(CollinearPoints, ZerosOfPotentialGradient) {
  const double mu = kMuEarthMoon;
  for (CollinearPoint p : {CollinearPoint::kL1, CollinearPoint::kL2, CollinearPoint::kL3}) {
    const double x = CollinearPointX(mu, p);
    // |dU/dx| at a double-precision root: |d2U/dx2| ~ 10 times the spacing of doubles
    // near 1 (2.2e-16) plus rounding of terms of size ~1: below 1e-14.
    EXPECT_LT(std::abs(DUdx(mu, x)), 1e-14);
  }
}

TEST(CollinearPoints, PublishedValues) {
  const double mu = kMuEarthMoon;
  const double l1 = CollinearPointX(mu, CollinearPoint::kL1);
  const double l2 = CollinearPointX(mu, CollinearPoint::kL2);
  const double l3 = CollinearPointX(mu, CollinearPoint::kL3);
  // Published five-decimal values for mu = 0.01215 (Earth-Moon CR3BP literature).
  EXPECT_NEAR(l1, 0.83692, 5e-6);
  EXPECT_NEAR(l2, 1.15568, 5e-6);
  EXPECT_NEAR(l3, -1.00506, 5e-6);
  // Ordering: L3 < Earth < L1 < Moon < L2.
  EXPECT_LT(l3, -mu);
  EXPECT_LT(-mu, l1);
  EXPECT_LT(l1, 1 - mu);
  EXPECT_LT(1 - mu, l2);
}

TEST(CollinearPoints, SmallMuApproachesHill) {
  // Hill's limit: |x_L1,2 - (1 - mu)| -> (mu / 3)^(1/3) with relative correction ~ r_H / 3.
  const double mu = 1e-7;
  const double rh = std::cbrt(mu / 3);
  EXPECT_NEAR((1 - mu) - CollinearPointX(mu, CollinearPoint::kL1), rh, rh * rh);
  EXPECT_NEAR(CollinearPointX(mu, CollinearPoint::kL2) - (1 - mu), rh, rh * rh);
}

}  // namespace
}  // namespace sailtraj
