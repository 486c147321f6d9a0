#include "sailtraj/mesh/mesh_refiner.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/validation.h"
#include "sailtraj/mesh/gauss_lobatto7.h"

namespace sailtraj {

bool MeshRefinerOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (num_segments < 0)
    os << "num_segments = " << num_segments << " must be >= 0";
  else if (num_segments == 0 && !(tolerance > 0 && std::isfinite(tolerance)))
    os << "tolerance = " << tolerance << " must be finite and positive";
  else if (max_segments < 1)
    os << "max_segments = " << max_segments << " must be >= 1";
  else if (min_segments_per_phase < 1)
    os << "min_segments_per_phase = " << min_segments_per_phase << " must be >= 1";
  else if (!(relative_density_floor > 0 && relative_density_floor <= 1))
    os << "relative_density_floor = " << relative_density_floor << " must be in (0, 1]";
  return ValidIfEmpty(os.str(), message);
}

double SegmentErrorEstimate::MaxError() const {
  return error.empty() ? 0.0 : *std::max_element(error.begin(), error.end());
}

std::vector<SegmentErrorEstimate> EstimateSegmentErrors(const Transcription& tr,
                                                        const Eigen::VectorXd& X) {
  const auto& g = GaussLobatto7Constants();
  std::vector<SegmentErrorEstimate> out(tr.NumPhases());
  for (int p = 0; p < tr.NumPhases(); ++p) {
    SegmentErrorEstimate& est = out[p];
    const int ns = tr.NumSegments(p);
    est.seventh_derivative.resize(ns);
    for (int i = 0; i < ns; ++i) {
      std::array<State6d, 4> v, s;
      tr.SegmentData(X, p, i, &v, &s);
      State6d a7 = State6d::Zero();  // tau^7 coefficient: data . (8th column of B^-1)
      for (int j = 0; j < 4; ++j) a7 += g.seventh[2 * j] * v[j] + g.seventh[2 * j + 1] * s[j];
      est.seventh_derivative[i] = 5040.0 * a7 / std::pow(tr.time_step(p, i), 7);  // Eq. 60
    }
    est.theta8.assign(ns, 0.0);
    est.error.assign(ns, 0.0);
    if (ns < 2) continue;  // no neighbour: no estimate (uniform refinement)
    // Difference quotients between neighbouring segments, per component.
    std::vector<State6d> q(ns - 1);
    for (int i = 0; i + 1 < ns; ++i)
      q[i] = (est.seventh_derivative[i] - est.seventh_derivative[i + 1]).cwiseAbs() /
             (tr.time_step(p, i) + tr.time_step(p, i + 1));
    for (int i = 0; i < ns; ++i) {
      State6d th;
      if (i == 0)
        th = 2.0 * q[0];  // Eq. 57
      else if (i == ns - 1)
        th = 2.0 * q[ns - 2];  // Eq. 59
      else
        th = q[i - 1] + q[i];  // Eq. 58 (neighbours of segment i)
      est.theta8[i] = th.maxCoeff();
      est.error[i] = GaussLobatto7::kErrorConstant * std::pow(tr.time_step(p, i), 8) *
                     est.theta8[i];  // Eq. 56
    }
  }
  return out;
}

namespace {

// Nodes t_0..t_N with equal steps of I(t) = int rho dt, rho piecewise constant (Eqs. 61-62).
std::vector<double> Equidistribute(const std::vector<double>& t, const std::vector<double>& rho,
                                   int n_new) {
  const int ns = static_cast<int>(rho.size());
  std::vector<double> cum(ns + 1, 0.0);
  for (int i = 0; i < ns; ++i) cum[i + 1] = cum[i] + rho[i] * (t[i + 1] - t[i]);
  std::vector<double> out(n_new + 1);
  out[0] = t.front();
  out[n_new] = t.back();
  int seg = 0;
  for (int k = 1; k < n_new; ++k) {
    const double target = cum[ns] * k / n_new;
    while (seg < ns - 1 && cum[seg + 1] < target) ++seg;
    const double frac = (target - cum[seg]) / (cum[seg + 1] - cum[seg]);
    out[k] = t[seg] + std::clamp(frac, 0.0, 1.0) * (t[seg + 1] - t[seg]);
  }
  // Guard against coincident nodes from rounding.
  for (int k = 1; k <= n_new; ++k)
    if (!(out[k] > out[k - 1]))
      throw std::runtime_error("mesh refinement produced coincident nodes");
  return out;
}

}  // namespace

RefinedMesh RefineMesh(const Transcription& tr, const Eigen::VectorXd& X,
                       const MeshRefinerOptions& options) {
  if (std::string why; !options.Validate(&why))
    throw std::invalid_argument("MeshRefinerOptions: " + why);
  RefinedMesh out;
  out.before = EstimateSegmentErrors(tr, X);
  const int np = tr.NumPhases();
  // Density rho = theta8^(1/8) per segment, floored; I_p per phase.
  std::vector<std::vector<double>> rho(np);
  std::vector<double> integral(np, 0.0);
  for (int p = 0; p < np; ++p) {
    const int ns = tr.NumSegments(p);
    out.max_error_before = std::max(out.max_error_before, out.before[p].MaxError());
    rho[p].resize(ns);
    double rmax = 0;
    for (int i = 0; i < ns; ++i) {
      rho[p][i] = std::pow(out.before[p].theta8[i], 1.0 / 8.0);
      rmax = std::max(rmax, rho[p][i]);
    }
    if (rmax == 0)
      std::fill(rho[p].begin(), rho[p].end(), 1.0);  // uniform
    else
      for (double& r : rho[p]) r = std::max(r, options.relative_density_floor * rmax);
    for (int i = 0; i < ns; ++i) integral[p] += rho[p][i] * tr.time_step(p, i);
  }
  // Segments per phase.
  std::vector<int> n(np);
  const double c8 = std::pow(GaussLobatto7::kErrorConstant, 1.0 / 8.0);
  if (options.num_segments > 0) {
    const double total = std::accumulate(integral.begin(), integral.end(), 0.0);
    for (int p = 0; p < np; ++p)
      n[p] = std::max(options.min_segments_per_phase,
                      static_cast<int>(std::lround(options.num_segments * integral[p] / total)));
  } else {
    for (int p = 0; p < np; ++p) {
      const bool estimated = tr.NumSegments(p) >= 2 && out.before[p].MaxError() > 0;
      // Without an estimate keep the phase's current count.
      n[p] = estimated ? static_cast<int>(
                             std::ceil(integral[p] * c8 / std::pow(options.tolerance, 1.0 / 8.0)))
                       : tr.NumSegments(p);
      n[p] = std::max(n[p], options.min_segments_per_phase);
    }
  }
  const int total = std::accumulate(n.begin(), n.end(), 0);
  if (total > options.max_segments) {
    for (int p = 0; p < np; ++p)
      n[p] = std::max(options.min_segments_per_phase,
                      static_cast<int>(std::floor(double(n[p]) * options.max_segments / total)));
  }
  out.segments_per_phase = n;

  // New spec: same model, constraints, phase settings; new node times.
  TranscriptionSpec spec = tr.spec();
  for (int p = 0; p < np; ++p) {
    const double scale = integral[p] / n[p];
    out.predicted_error =
        std::max(out.predicted_error, GaussLobatto7::kErrorConstant * std::pow(scale, 8));
    if (tr.NumSegments(p) >= 2 || n[p] != tr.NumSegments(p))
      spec.phases[p].t = Equidistribute(tr.spec().phases[p].t, rho[p], n[p]);
    if (p > 0) spec.phases[p].t.front() = spec.phases[p - 1].t.back();  // boundary node
  }
  // Interior point constraints move to the new node nearest to their old time; first and
  // last nodes (and references from the end) keep their meaning.
  for (PointConstraintSpec& pc : spec.point_constraints) {
    const int old_node = tr.ResolveNode(pc.where);
    const int p = pc.where.phase;
    if (pc.where.node == 0 || pc.where.node < 0) continue;
    if (old_node == tr.NumNodes(p) - 1) {
      pc.where.node = -1;
      continue;
    }
    const double t_old = tr.time(p, old_node);
    const auto& tn = spec.phases[p].t;
    int best = 0;
    for (int k = 1; k < static_cast<int>(tn.size()); ++k)
      if (std::abs(tn[k] - t_old) < std::abs(tn[best] - t_old)) best = k;
    pc.where.node = best;
  }
  out.transcription = std::make_unique<Transcription>(spec);
  const Transcription& nt = *out.transcription;

  out.guess = ResampleSolution(tr, X, nt);
  return out;
}

Eigen::VectorXd ResampleSolution(const Transcription& tr, const Eigen::VectorXd& X,
                                 const Transcription& nt) {
  const int np = tr.NumPhases();
  if (nt.NumPhases() != np)
    throw std::invalid_argument("ResampleSolution: " + std::to_string(np) + " phases onto " +
                                std::to_string(nt.NumPhases()));
  for (int p = 0; p < np; ++p)
    if (nt.spec().phases[p].control != tr.spec().phases[p].control)
      throw std::invalid_argument("ResampleSolution: phase " + std::to_string(p) +
                                  " has another control mode");
  // Re-interpolated values (Eq. 28 for the states; Eq. 31 for the controls).
  const auto& g = GaussLobatto7Constants();
  std::vector<PhaseValues> values(np);
  for (int p = 0; p < np; ++p) {
    PhaseValues& v = values[p];
    const int nn = nt.NumNodes(p);
    v.t = nt.spec().phases[p].t;
    v.control = nt.spec().phases[p].control;
    for (int i = 0; i < nn; ++i) {
      const double t = v.t[i];
      v.x.push_back(tr.InterpolateState(X, p, t));
      if (nt.HasControlVariables(p))
        v.u.push_back(i == nn - 1 ? tr.control(X, p, tr.NumNodes(p) - 1)
                                  : tr.InterpolateControl(X, p, t));
      if (i == nn - 1) break;
      const double dt = v.t[i + 1] - t;
      v.x_internal.push_back({tr.InterpolateState(X, p, t + g.tau[2] * dt),
                              tr.InterpolateState(X, p, t + g.tau[4] * dt)});
    }
    if (nt.HasControlVariables(p))
      for (int i = 0; i + 1 < nn; ++i)
        v.udot.push_back((v.u[i + 1] - v.u[i]) / (v.t[i + 1] - v.t[i]));
  }
  return nt.Pack(values);  // slacks empty: recomputed (eta = sqrt(max(0, margin)))
}

}  // namespace sailtraj
