// Tests of lib/losl_steering.h: the closed-form locally optimal steering law (paper
// Eqs. 19-26) against a brute-force maximisation of a.v = a0 n_x^2 (n . v) over the
// hemisphere n_x >= 0, and the inertial velocity in the SSF frame (Eq. 19).
#include "sailtraj/lib/losl_steering.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "sailtraj/lib/steering_law.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;

// Grid search over cone in [0, pi/2] and clock in [-pi, pi], then a local refinement by
// shrinking pattern search around the best grid point.
double BruteForceMax(const Vec3d& v, Vec3d* best_n) {
  double best = -1e300, bc = 0, bk = 0;
  const int nc = 90, nk = 180;
  for (int i = 0; i <= nc; ++i) {
    for (int j = 0; j < nk; ++j) {
      const double cone = 0.5 * kPi * i / nc, clock = -kPi + 2 * kPi * j / nk;
      const double obj = LoslObjective(ConeClockToSsf(cone, clock), v);
      if (obj > best) {
        best = obj;
        bc = cone;
        bk = clock;
      }
    }
  }
  for (double step = 0.5 * kPi / nc; step > 1e-10; step *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (auto [dc, dk] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const double cone = std::clamp(bc + dc * step, 0.0, 0.5 * kPi);
        const double clock = bk + dk * step;
        const double obj = LoslObjective(ConeClockToSsf(cone, clock), v);
        if (obj > best) {
          best = obj;
          bc = cone;
          bk = clock;
          improved = true;
        }
      }
    }
  }
  *best_n = ConeClockToSsf(bc, bk);
  return best;
}

TEST(Losl, ClosedFormAtLeastAsGoodAsBruteForce) {
  std::mt19937 rng(20180101);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> speed(0.1, 3.0);
  for (int k = 0; k < 200; ++k) {
    Vec3d v(gauss(rng), gauss(rng), gauss(rng));
    v *= speed(rng) / v.norm();
    const Vec3d n = LoslNormalSsf(v);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_GE(n(0), 0.0);
    Vec3d nb;
    const double brute = BruteForceMax(v, &nb);
    const double closed = LoslObjective(n, v);
    // The pattern search converges to ~1e-10 rad, i.e. the objective to ~1e-20 near the
    // optimum; the closed form must not be worse than brute force beyond rounding
    // (1e-15 |v|) and must be close to it (brute force reaches the optimum too).
    EXPECT_GE(closed, brute - 1e-15 * v.norm()) << v.transpose();
    EXPECT_LE(closed, brute + 1e-12 * v.norm()) << v.transpose();
    // The optimum lies in the plane of the Sun line and v.
    EXPECT_NEAR(n.cross(Vec3d::UnitX()).dot(v), 0.0, 1e-14 * v.norm());
  }
}

TEST(Losl, DegenerateVelocities) {
  // v along +Sun line: face the Sun. v against it: edge-on (a.v = 0 beats any a.v < 0).
  EXPECT_EQ(LoslNormalSsf(Vec3d(2.0, 0, 0)), Vec3d::UnitX());
  const Vec3d back = LoslNormalSsf(Vec3d(-2.0, 0, 0));
  EXPECT_EQ(back(0), 0.0);
  EXPECT_NEAR(back.norm(), 1.0, 1e-15);
  // Purely lateral v (v_x = 0): k^2 = 1/2 from 2 v_l k^2 - v_l = 0, tan(cone) = 1/sqrt 2.
  const Vec3d lat = LoslNormalSsf(Vec3d(0, 0, 1.0));
  EXPECT_NEAR(std::atan2(lat(2), lat(0)), std::atan(1 / std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(lat(1), 0.0, 1e-16);
  // v_y = 0 where the paper's Eqs. 21-25 divide by zero.
  Vec3d nb;
  const Vec3d v(0.3, 0.0, -0.8);
  EXPECT_GE(LoslObjective(LoslNormalSsf(v), v), BruteForceMax(v, &nb) - 1e-15);
}

TEST(Losl, InertialVelocityInSsf) {
  SailModel m;
  m.theta_s0 = 1.1;
  State6d x;
  x << 0.9, -0.2, 0.1, 0.05, 0.3, -0.1;
  const double t = 2.3;
  const Vec3d v_ssf = InertialVelocitySsf(m, t, x);
  // v_inertial = v + w x r with w = +z (Eq. 19), expressed on the SSF axes.
  const Vec3d v_in = x.tail<3>() + Vec3d::UnitZ().cross(Vec3d(x.head<3>()));
  const Mat3d R = SunSailFrame<double>(m, t);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v_ssf(i), R.col(i).dot(v_in), 1e-15);
  // The steering law object returns the same normal.
  EXPECT_LT((LoslSteering().NormalSsf(m, t, x) - LoslNormalSsf(v_ssf)).norm(), 1e-16);
}

}  // namespace
}  // namespace sailtraj
