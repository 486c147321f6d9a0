#include "sailtraj/mesh/ode_multipliers.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sailtraj/mesh/gauss_lobatto7.h"

namespace sailtraj {
namespace {

// Piecewise-linear interpolation of (s, v) (s increasing) at `at`, clamped at the ends.
double Interpolate(const std::vector<double>& s, const std::vector<double>& v, double at) {
  if (s.size() == 1 || at <= s.front()) return v.front();
  if (at >= s.back()) return v.back();
  const size_t i = static_cast<size_t>(std::upper_bound(s.begin(), s.end(), at) - s.begin()) - 1;
  const double w = (at - s[i]) / (s[i + 1] - s[i]);
  return (1 - w) * v[i] + w * v[i + 1];
}

// The node's share of the span: half of each adjacent segment.
double NodeWeight(const std::vector<double>& sigma, int j) {
  const int N = static_cast<int>(sigma.size()) - 1;
  return 0.5 * ((j > 0 ? sigma[j] - sigma[j - 1] : 0.0) + (j < N ? sigma[j + 1] - sigma[j] : 0.0));
}

int PathRowsPerNode(const OdeCollocation& oc) {
  int rows = 0;
  for (const OdePathConstraint& p : oc.spec().path_constraints) rows += p.size;
  return rows;
}

int BoundaryRows(const OdeCollocation& oc) {
  int rows = 0;
  for (const OdeBoundaryCondition& b : oc.spec().boundary_conditions) rows += b.size;
  return rows;
}

}  // namespace

NlpMultipliers TransferMultipliers(const OdeCollocation& from, const NlpMultipliers& multipliers,
                                   const OdeCollocation& to) {
  if (multipliers.empty()) return {};
  const int n = from.NumStates(), m = from.NumControls(), p = PathRowsPerNode(from),
            b = BoundaryRows(from);
  if (to.NumStates() != n || to.NumControls() != m || PathRowsPerNode(to) != p ||
      BoundaryRows(to) != b || (from.T0Index() < 0) != (to.T0Index() < 0) ||
      (from.TfIndex() < 0) != (to.TfIndex() < 0))
    throw std::invalid_argument(
        "TransferMultipliers: the meshes are not of one problem (states, controls, path rows, "
        "boundary rows or free times differ)");
  if (multipliers.constraints.size() != from.NumConstraints() ||
      multipliers.lower.size() != from.NumVariables() ||
      multipliers.upper.size() != from.NumVariables())
    throw std::invalid_argument("TransferMultipliers: the multipliers are not of `from` (" +
                                std::to_string(multipliers.constraints.size()) + " and " +
                                std::to_string(multipliers.lower.size()) + " entries)");
  const std::vector<double>&sa = from.node_fractions(), &sb = to.node_fractions();
  const int Na = from.NumSegments(), Nb = to.NumSegments();
  const auto& tau = GaussLobatto7Constants().tau;
  NlpMultipliers out;
  out.constraints = Eigen::VectorXd::Zero(to.NumConstraints());
  out.lower = Eigen::VectorXd::Zero(to.NumVariables());
  out.upper = Eigen::VectorXd::Zero(to.NumVariables());

  // Values per old segment at the fraction sigma_i + tau_k h_i, moved to the new segments' same
  // point; `scaled`: divided by h_i and multiplied by the new h.
  auto per_segment = [&](int k, bool scaled, auto&& old_value, auto&& assign) {
    std::vector<double> s(Na), v(Na);
    for (int i = 0; i < Na; ++i) s[i] = sa[i] + tau[k] * (sa[i + 1] - sa[i]);
    for (int i = 0; i < Na; ++i) v[i] = old_value(i) / (scaled ? sa[i + 1] - sa[i] : 1.0);
    for (int j = 0; j < Nb; ++j) {
      const double h = sb[j + 1] - sb[j];
      assign(j, Interpolate(s, v, sb[j] + tau[k] * h) * (scaled ? h : 1.0));
    }
  };
  // Values per old node, as densities (divided by the node weight), to the new nodes.
  auto per_node = [&](auto&& old_value, auto&& assign) {
    std::vector<double> v(Na + 1);
    for (int i = 0; i <= Na; ++i) v[i] = old_value(i) / NodeWeight(sa, i);
    for (int j = 0; j <= Nb; ++j) assign(j, Interpolate(sa, v, sb[j]) * NodeWeight(sb, j));
  };

  const Eigen::VectorXd& la = multipliers.constraints;
  for (int d = 0; d < 3; ++d)
    for (int r = 0; r < n; ++r)
      per_segment(
          GaussLobatto7::kDefectPoint[d], false,
          [&](int i) { return la[from.DefectRow(i) + d * n + r]; },
          [&](int j, double v) { out.constraints[to.DefectRow(j) + d * n + r] = v; });
  if (p > 0) {
    const int pa = from.PathRow(0, 0), pb = to.PathRow(0, 0);
    for (int r = 0; r < p; ++r)
      per_node([&](int i) { return la[pa + i * p + r]; },
               [&](int j, double v) { out.constraints[pb + j * p + r] = v; });
  }
  if (b > 0) out.constraints.segment(to.BoundaryRow(0), b) = la.segment(from.BoundaryRow(0), b);

  for (const auto& [zin, zout] :
       {std::pair{&multipliers.lower, &out.lower}, std::pair{&multipliers.upper, &out.upper}}) {
    const Eigen::VectorXd& za = *zin;
    Eigen::VectorXd& zb = *zout;
    for (int c = 0; c < n + m; ++c)  // x_j then u_j: contiguous at StateIndex(j)
      per_node([&](int i) { return za[from.StateIndex(i) + c]; },
               [&](int j, double v) { zb[to.StateIndex(j) + c] = v; });
    for (int k = 0; k < 2; ++k)
      for (int r = 0; r < n; ++r)
        per_segment(
            GaussLobatto7::kStatePoint[k + 1], true,
            [&](int i) { return za[from.InternalStateIndex(i, k) + r]; },
            [&](int j, double v) { zb[to.InternalStateIndex(j, k) + r] = v; });
    if (from.T0Index() >= 0) zb[to.T0Index()] = za[from.T0Index()];
    if (from.TfIndex() >= 0) zb[to.TfIndex()] = za[from.TfIndex()];
  }
  return out;
}

}  // namespace sailtraj
