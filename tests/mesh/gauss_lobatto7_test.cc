// Tests of mesh/gauss_lobatto7.h against things not derived from the same code: the paper's
// Table 3, the Legendre polynomial P6', mirror symmetry of the segment, and exactness on
// degree-7 polynomials (the interpolant is unique, so any polynomial of degree <= 7 must be
// reproduced to rounding).
#include "sailtraj/mesh/gauss_lobatto7.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace sailtraj {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(GaussLobatto7, NodesMatchPaperTable3) {
  const auto& g = GaussLobatto7Constants();
  // Table 3 prints 15 significant digits: rounding error <= 5e-16 absolute.
  const double table3[7] = {0.0,
                            8.48880518607166e-2,
                            2.65575603264643e-1,
                            5.000000000000000e-1,
                            7.34424396735357e-1,
                            9.15111948139283e-1,
                            1.0};
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(g.tau[k], table3[k], 1e-15) << "point " << k;
}

TEST(GaussLobatto7, InteriorNodesAreRootsOfP6Prime) {
  const auto& g = GaussLobatto7Constants();
  for (int k = 1; k < 6; ++k) {
    const double x = 2.0 * g.tau[k] - 1.0;
    // P6'(x) = (1386 x^5 - 1260 x^3 + 210 x) / 16; terms are O(100), so rounding of the
    // evaluation is ~100 * eps * 16 / 16 = 2e-14; a node error of 1e-16 would move it by
    // |P6''| * 1e-16 ~ 1e-15.
    const double dp6 = (1386 * std::pow(x, 5) - 1260 * std::pow(x, 3) + 210 * x) / 16.0;
    EXPECT_NEAR(dp6, 0.0, 5e-14) << "point " << k;
  }
}

TEST(GaussLobatto7, MirrorSymmetry) {
  const auto& g = GaussLobatto7Constants();
  // tau -> 1 - tau maps state point j to 3 - j and defect point 0 (tau_i1) to 2 (tau_i4);
  // values are even, tau-derivatives odd: a and w are mirrored, v and b change sign.
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(g.tau[k] + g.tau[6 - k], 1.0, 2 * kEps);
  for (int d = 0; d < 3; ++d) {
    const int dm = 2 - d;
    for (int j = 0; j < 4; ++j) {
      const int jm = 3 - j;
      // Constants are O(1..30); both sides come from independent long-double evaluations
      // rounded to double: allow a few ulps of the magnitude.
      const double tol = 4 * kEps * std::max(1.0, std::abs(g.b[d][j]));
      EXPECT_NEAR(g.a[d][j], g.a[dm][jm], tol) << d << "," << j;
      EXPECT_NEAR(g.v[d][j], -g.v[dm][jm], tol) << d << "," << j;
      EXPECT_NEAR(g.b[d][j], -g.b[dm][jm], tol) << d << "," << j;
      EXPECT_NEAR(g.w[d][j], g.w[dm][jm], tol) << d << "," << j;
    }
    EXPECT_EQ(g.w_self[d], -1.0);
  }
  // The tau^7 coefficient is odd under the mirror for values, even for slopes
  // (tau^7 -> -tau^7 + lower order).
  for (int j = 0; j < 4; ++j) {
    const double tol = 8 * kEps * std::abs(g.seventh[2 * j]);
    EXPECT_NEAR(g.seventh[2 * j], -g.seventh[2 * (3 - j)], tol);
    EXPECT_NEAR(g.seventh[2 * j + 1], g.seventh[2 * (3 - j) + 1], tol);
  }
}

TEST(GaussLobatto7, ConsistencySums) {
  const auto& g = GaussLobatto7Constants();
  // Constants are reproduced: sum a = 1 and sum b = 0 (derivative of a constant).
  for (int d = 0; d < 3; ++d) {
    double sa = 0, sb = 0;
    for (int j = 0; j < 4; ++j) sa += g.a[d][j], sb += g.b[d][j];
    EXPECT_NEAR(sa, 1.0, 8 * kEps);
    EXPECT_NEAR(sb, 0.0, 64 * kEps);  // b entries are O(10): a few ulps each
  }
}

// Random polynomial of degree 7 in tau and its derivative.
struct Poly7 {
  double c[8];
  double Value(double t) const {
    double r = 0;
    for (int k = 7; k >= 0; --k) r = r * t + c[k];
    return r;
  }
  double Slope(double t) const {
    double r = 0;
    for (int k = 7; k >= 1; --k) r = r * t + k * c[k];
    return r;
  }
};

TEST(GaussLobatto7, ExactOnDegreeSevenPolynomials) {
  const auto& g = GaussLobatto7Constants();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Poly7 p;
    for (double& c : p.c) c = U(rng);
    double xs[4], dxs[4];
    for (int j = 0; j < 4; ++j) {
      const double t = g.tau[GaussLobatto7::kStatePoint[j]];
      xs[j] = p.Value(t);
      dxs[j] = p.Slope(t);
    }
    // Coefficients O(1), values O(8): a reproduction error of ~100 eps is rounding.
    for (int d = 0; d < 3; ++d) {
      const double t = g.tau[GaussLobatto7::kDefectPoint[d]];
      double x = 0, dx = 0;
      for (int j = 0; j < 4; ++j) {
        x += g.a[d][j] * xs[j] + g.v[d][j] * dxs[j];
        dx += g.b[d][j] * xs[j] + g.w[d][j] * dxs[j];
      }
      EXPECT_NEAR(x, p.Value(t), 100 * kEps);
      EXPECT_NEAR(dx, p.Slope(t), 1000 * kEps);
    }
    double c7 = 0;
    for (int j = 0; j < 4; ++j) c7 += g.seventh[2 * j] * xs[j] + g.seventh[2 * j + 1] * dxs[j];
    // seventh[] entries reach ~1e4 (1/D_j^2): rounding ~1e4 * 8 * eps.
    EXPECT_NEAR(c7, p.c[7], 1e5 * kEps);
    for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      std::array<double, 4> hv, hs, dhv, dhs;
      g.Basis(t, &hv, &hs, &dhv, &dhs);
      double x = 0, dx = 0;
      for (int j = 0; j < 4; ++j) {
        x += hv[j] * xs[j] + hs[j] * dxs[j];
        dx += dhv[j] * xs[j] + dhs[j] * dxs[j];
      }
      EXPECT_NEAR(x, p.Value(t), 100 * kEps);
      EXPECT_NEAR(dx, p.Slope(t), 1000 * kEps);
    }
  }
}

TEST(GaussLobatto7, DefectOfExactDegreeSevenSolutionIsZero) {
  // x(t) = q(t) of degree 7 solves dx/dt = f(t) = q'(t). On a segment [t0, t0 + dt] the
  // defects zeta_d = sum b x_j + dt (sum w f_j - f_d) must vanish to rounding.
  const auto& g = GaussLobatto7Constants();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double t0 = 0.3, dt = 0.7;
  for (int trial = 0; trial < 20; ++trial) {
    Poly7 q;
    for (double& c : q.c) c = U(rng);
    auto x = [&](double t) { return q.Value(t); };
    auto f = [&](double t) { return q.Slope(t); };
    for (int d = 0; d < 3; ++d) {
      double zeta = 0;
      for (int j = 0; j < 4; ++j) {
        const double tj = t0 + dt * g.tau[GaussLobatto7::kStatePoint[j]];
        zeta += g.b[d][j] * x(tj) + dt * g.w[d][j] * f(tj);
      }
      zeta += dt * g.w_self[d] * f(t0 + dt * g.tau[GaussLobatto7::kDefectPoint[d]]);
      // Values O(10) times b O(10): rounding ~ 1e3 eps.
      EXPECT_NEAR(zeta, 0.0, 2000 * kEps) << "defect " << d;
    }
  }
}

}  // namespace
}  // namespace sailtraj
