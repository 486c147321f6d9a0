#include "sailtraj/mesh/gauss_lobatto7.h"

#include <cmath>

namespace sailtraj {
namespace {

using Real = long double;

// LGL points on [0, 1] in long double. P6'(x) = (21 x / 8)(33 x^4 - 30 x^2 + 5), so the
// interior roots are 0 and +-sqrt((15 -+ 2 sqrt(15)) / 33).
std::array<Real, 7> LglPoints() {
  const Real s15 = std::sqrt(15.0L);
  const Real x_outer = std::sqrt((15.0L + 2.0L * s15) / 33.0L);
  const Real x_inner = std::sqrt((15.0L - 2.0L * s15) / 33.0L);
  return {0.0L, (1.0L - x_outer) / 2.0L, (1.0L - x_inner) / 2.0L,
          0.5L, (1.0L + x_inner) / 2.0L, (1.0L + x_outer) / 2.0L,
          1.0L};
}

// Hermite basis through the 4 state points z (value and tau-derivative data), at t.
struct HermiteBasis {
  std::array<Real, 4> z{};
  std::array<Real, 4> denom{};  // D_j = prod_{m != j} (z_j - z_m)
  std::array<Real, 4> c{};      // l_j'(z_j) = sum_{k != j} 1 / (z_j - z_k)

  explicit HermiteBasis(const std::array<Real, 4>& zz) : z(zz) {
    for (int j = 0; j < 4; ++j) {
      denom[j] = 1.0L;
      c[j] = 0.0L;
      for (int m = 0; m < 4; ++m) {
        if (m == j) continue;
        denom[j] *= z[j] - z[m];
        c[j] += 1.0L / (z[j] - z[m]);
      }
    }
  }
  // l_j(t) and l_j'(t) by products (no division by t - z_m: exact at the points).
  void Lagrange(int j, Real t, Real* l, Real* dl) const {
    Real prod = 1.0L, dprod = 0.0L;
    for (int m = 0; m < 4; ++m) {
      if (m == j) continue;
      dprod = dprod * (t - z[m]) + prod;  // product rule, one factor at a time
      prod *= t - z[m];
    }
    *l = prod / denom[j];
    *dl = dprod / denom[j];
  }
  void Eval(int j, Real t, Real* h, Real* k, Real* dh, Real* dk) const {
    Real l, dl;
    Lagrange(j, t, &l, &dl);
    const Real s = t - z[j];
    *h = (1.0L - 2.0L * c[j] * s) * l * l;
    *k = s * l * l;
    *dh = -2.0L * c[j] * l * l + (1.0L - 2.0L * c[j] * s) * 2.0L * l * dl;
    *dk = l * l + 2.0L * s * l * dl;
  }
};

HermiteBasis MakeBasis() {
  const std::array<Real, 7> p = LglPoints();
  return HermiteBasis({p[0], p[2], p[4], p[6]});
}

GaussLobatto7 Compute() {
  GaussLobatto7 g;
  const std::array<Real, 7> p = LglPoints();
  for (int k = 0; k < 7; ++k) g.tau[k] = static_cast<double>(p[k]);
  const HermiteBasis basis = MakeBasis();
  for (int d = 0; d < 3; ++d) {
    const Real t = p[GaussLobatto7::kDefectPoint[d]];
    for (int j = 0; j < 4; ++j) {
      Real h, k, dh, dk;
      basis.Eval(j, t, &h, &k, &dh, &dk);
      g.a[d][j] = static_cast<double>(h);   // Eqs. 32-34: value data
      g.v[d][j] = static_cast<double>(k);   // Eqs. 32-34: Delta_t f data
      g.b[d][j] = static_cast<double>(dh);  // Eqs. 35-37: p'(tau_d), value data
      g.w[d][j] = static_cast<double>(dk);  // Eqs. 35-37: p'(tau_d), Delta_t f data
    }
    g.w_self[d] = -1.0;  // - Delta_t f_d
  }
  // tau^7 coefficients: l_j^2 has leading coefficient 1 / D_j^2.
  for (int j = 0; j < 4; ++j) {
    const Real lead = 1.0L / (basis.denom[j] * basis.denom[j]);
    g.seventh[2 * j] = static_cast<double>(-2.0L * basis.c[j] * lead);
    g.seventh[2 * j + 1] = static_cast<double>(lead);
  }
  return g;
}

}  // namespace

void GaussLobatto7::Basis(double tau_eval, std::array<double, 4>* value,
                          std::array<double, 4>* slope, std::array<double, 4>* dvalue,
                          std::array<double, 4>* dslope) const {
  static const HermiteBasis basis = MakeBasis();
  for (int j = 0; j < 4; ++j) {
    Real h, k, dh, dk;
    basis.Eval(j, static_cast<Real>(tau_eval), &h, &k, &dh, &dk);
    (*value)[j] = static_cast<double>(h);
    (*slope)[j] = static_cast<double>(k);
    if (dvalue) (*dvalue)[j] = static_cast<double>(dh);
    if (dslope) (*dslope)[j] = static_cast<double>(dk);
  }
}

const GaussLobatto7& GaussLobatto7Constants() {
  static const GaussLobatto7 constants = Compute();
  return constants;
}

}  // namespace sailtraj
