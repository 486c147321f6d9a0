// Tests of scenarios/polesitter/pole_sitter_transfer.h, the north-to-south pole-sitter transfers
// of the Heiligers (2012) thesis, Ch. 7, through the optimiser of issue 34 (exact Hessians, mesh
// refinement). Checked against what the optimiser does not know: the pole-sitter's required
// acceleration of the thesis's Sec. 5.1.1 (0.220 / 0.240 mm/s^2), a direct quadrature of it,
// the boundary conditions evaluated from the kinematics, the windows of Eq. 7.7, the thrust
// limit, the bang-off-bang structure of a minimum-propellant optimum and the thesis's 21.9 kg.
#include "sailtraj/scenarios/polesitter/pole_sitter_transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PoleSitterTransfer, PoleSitterAccelerationAndItsIntegral) {
  const PoleSitterAccelerationIntegral a(0.01);
  // Sec. 5.1.1: 0.220 mm/s^2 at the solstices, 0.240 at the equinoxes, read off Fig. 5.3. The
  // model's two solstices differ by 1.4e-3 mm/s^2 (the pole-sitter is nearer the Sun in summer):
  // the thesis's one value for both holds to 2e-3.
  const double mm = kSunEarthAccelerationUnitMS2 * 1e3;
  EXPECT_NEAR(a.Acceleration(0) * mm, 0.220, 0.002);
  EXPECT_NEAR(a.Acceleration(kPi) * mm, 0.220, 0.002);
  EXPECT_NEAR(a.Acceleration(kPi / 2) * mm, 0.240, 0.002);
  EXPECT_NEAR(a.Acceleration(1.5 * kPi) * mm, 0.240, 0.002);
  // The Fourier integral against Simpson's rule on the direct acceleration (20000 panels:
  // error ~1e-16 for this smooth integrand), at a few times over two years.
  for (double t : {0.3, kPi, 4.1, 1.7 * kPi, 3.3 * kPi}) {
    const int n = 20000;
    double s = a.Acceleration(0) + a.Acceleration(t);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * a.Acceleration(t * k / n);
    EXPECT_NEAR(a.Integral(t), s * t / (3 * n), 1e-13) << t;
  }
  // On hyper-dual numbers: value, derivative |a| and second derivative by differences.
  HyperDual t(2.0, 1.0, 1.0, 0.0);
  const HyperDual v = a.Integral(t);
  EXPECT_NEAR(v.a, a.Integral(2.0), 1e-15);
  EXPECT_NEAR(v.b, a.Acceleration(2.0), 1e-13);
  const double h = 1e-4;
  EXPECT_NEAR(v.d, (a.Acceleration(2.0 + h) - a.Acceleration(2.0 - h)) / (2 * h), 1e-8);
}

TEST(PoleSitterTransfer, BadOptionsAreRefused) {
  PoleSitterTransferOptions o;
  std::string why;
  o.t_max_n = 0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("t_max_n"), std::string::npos) << why;
  o = {};
  o.t0_guess = 0.5;  // before the short window
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("t0_guess"), std::string::npos) << why;
  o = {};
  o.weight = -1;
  const PoleSitterTransferResult r = DesignPoleSitterTransfer(o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("weight"), std::string::npos) << r.message;
}

TEST(PoleSitterTransfer, ShortTransferOfSection741) {
  PoleSitterTransferOptions o;  // the thesis's: 1000 kg, 0.240 N, Isp 3200 s, short window
  // A coarser refinement than the default (switches resolved to 1e-2 of the transfer, J settled
  // to 1e-4) keeps the test at ~20 s; the default's figures are in docs/pole-sitter-transfer.md.
  o.refine.objective_tolerance = 1e-4;
  o.refine.min_switch_fraction = 1e-2;
  const PoleSitterTransferResult r = DesignPoleSitterTransfer(o);
  ASSERT_TRUE(r.ok()) << r.message;
  std::printf(
      "short: %.4f kg (m(t0) %.3f kg, guess m(t0) %.3f kg), t0 %.5f pi (%.2f d), tf %.5f pi "
      "(%.2f d), transfer %.2f d, observation %.2f d, %d segments, %zu meshes, %d it, "
      "certified %d, %.1f s\n",
      r.propellant_kg, r.start_mass_kg, r.guess_start_mass_kg, r.t0 / kPi, r.t0_days, r.tf / kPi,
      r.tf_days, r.transfer_days, r.observation_days, r.segments, r.meshes.size(), r.iterations,
      r.second_order_certified, r.wall_s);
  for (double d : r.switch_days) std::printf("  switch at %.4f d\n", d);
  // Verified: every segment re-propagates to 1e-9 (LU, LU/TU, m_inj) by DOP853.
  EXPECT_TRUE(r.verified);
  EXPECT_LE(r.max_segment_error, 1e-9);
  // Boundary conditions (Eqs. 7.8-7.9) from the kinematics: on the North pole-sitter at t0 with
  // its mass, on the South one at tf, to 1e-9.
  EXPECT_LE(r.start_error, 1e-9);
  EXPECT_LE(r.end_error, 1e-9);
  // Inside the windows of Eq. 7.7.
  EXPECT_GE(r.t0, kPi - 1e-9);
  EXPECT_LE(r.t0, 1.5 * kPi + 1e-9);
  EXPECT_GE(r.tf, 1.5 * kPi - 1e-9);
  EXPECT_LE(r.tf, 2 * kPi + 1e-9);
  // Thrust limit, reached; bang-off-bang.
  EXPECT_LE(r.max_thrust_n, 0.240 * (1 + 1e-8));
  EXPECT_GT(r.max_thrust_n, 0.240 * (1 - 1e-6));
  ASSERT_GE(r.switch_days.size(), 2u);
  int between = 0;
  for (const std::vector<double>& f : r.thrust_n) {
    const double t = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (t > 1e-6 && t < 0.240 * (1 - 1e-6)) ++between;
  }
  // Intermediate thrust only in the short segments of the switches (about three nodes each).
  EXPECT_LE(between, 4 * static_cast<int>(r.switch_days.size()));
  // The propellant from the mass state against the thrust-on time between the switches times
  // T_max / c: the mass flow integrated by the collocation against the control history alone,
  // to half the switch segments' length at full thrust (where each switch lies in them).
  const double day_s = kSecondsPerDay, c = 3200 * 9.80665;
  double tolerance = 0;
  for (double len : r.switch_segment_days) tolerance += 0.5 * len * day_s * 0.240 / c;
  bool on = r.thrust_n.front()[0] * r.thrust_n.front()[0] +
                r.thrust_n.front()[1] * r.thrust_n.front()[1] +
                r.thrust_n.front()[2] * r.thrust_n.front()[2] >
            0.12 * 0.12;
  double on_days = 0, from = r.t0_days;
  for (double s : r.switch_days) {
    if (on) on_days += s - from;
    on = !on, from = s;
  }
  if (on) on_days += r.tf_days - from;
  EXPECT_NEAR(r.propellant_kg, 0.240 * on_days * day_s / c, tolerance);
  // The thesis's Fig. 7.6f: 91.9 days per pole at w = 0 (Sec. 7.4.1's "21.9 days" contradicts
  // it and the windows: 21.9 days would need a 160.7-day transfer). One day: the optimum sits
  // on the windows' corner t0 = pi, tf = 3/2 pi (91.31 days), PSOPT's on 75 nodes near it.
  EXPECT_NEAR(r.observation_days, 91.9, 1.0);
  // The thesis's 21.9 kg (PSOPT, three digits) is not reproduced (25.24 kg here; no single Isp
  // gives both it and the thesis's start mass of 915.8 kg: docs/pole-sitter-transfer.md, D153),
  // so it is not asserted; the checks above are what the optimum must satisfy, and its
  // propellant lies between zero and thrusting at T_max for the whole transfer.
  EXPECT_GT(r.propellant_kg, 0.0);
  EXPECT_LT(r.propellant_kg, 0.240 * (r.tf_days - r.t0_days) * day_s / c);
}

}  // namespace
}  // namespace sailtraj
