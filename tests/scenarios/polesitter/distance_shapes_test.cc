// Tests of scenarios/polesitter/distance_shapes.h: the flat orbit and the tilted orbit of
// Ceriotti & McInnes (2011), Eq. 21 (d0 at the winter solstice, d1 at the summer solstice,
// stationary at both, one-year periodic), with derivatives checked by complex step.
#include "sailtraj/scenarios/polesitter/distance_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace sailtraj {
namespace {

using Cd = std::complex<double>;
constexpr double kCs = 1e-30;
constexpr double kPi = std::numbers::pi;

TEST(TiltedShape, SolsticeDistancesAndEquation21) {
  const TiltedShape s{0.01, 0.018};  // the paper's Fig. 9 orbit [AU]
  EXPECT_NEAR(s.At(0.0).d, 0.01, 1e-18);
  EXPECT_NEAR(s.At(kPi).d, 0.018, 1e-17);
  EXPECT_NEAR(s.At(2 * kPi).d, 0.01, 1e-17);
  EXPECT_NEAR(s.At(0.0).d_dot, 0.0, 1e-18);
  EXPECT_NEAR(s.At(kPi).d_dot, 0.0, 1e-18);
  for (double t : {0.3, 1.7, 3.0, 5.2}) {
    // Eq. 21 as printed.
    EXPECT_NEAR(s.At(t).d, 0.01 + 0.008 * (1 - std::cos(t)) / 2, 1e-17);  // a few ulps of 0.018
    const DistanceSample<double> ds = s.At(t);
    const DistanceSample<Cd> dc = s.At(Cd(t, kCs));
    EXPECT_NEAR(dc.d.imag() / kCs, ds.d_dot, 1e-18);
    EXPECT_NEAR(dc.d_dot.imag() / kCs, ds.d_ddot, 1e-18);
    EXPECT_NEAR(s.Law()(t).d, ds.d, 0.0);
  }
}

TEST(FlatShape, ConstantDistance) {
  const FlatShape s{0.0174};
  for (double t : {0.0, 2.0, 6.0}) {
    const DistanceSample<double> d = s.Law()(t);
    EXPECT_EQ(d.d, 0.0174);
    EXPECT_EQ(d.d_dot, 0.0);
    EXPECT_EQ(d.d_ddot, 0.0);
  }
}

}  // namespace
}  // namespace sailtraj
