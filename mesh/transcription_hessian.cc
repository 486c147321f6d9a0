// Exact second derivatives of the sail transcription's constraints (issue 34, D131):
// sum_i lambda_i d^2 F_i / dX^2, block by block.
//
// A defect block goes through the chain rule of mesh/internal/lobatto_hessian.h. The inputs of
// point k are p = (x, u_i, udot_i, time variables) in a free-control phase and (x, time
// variables) otherwise; f(p) = g(x) + s(u_i, udot_i, T), the CR3BP's gravity and Coriolis terms
// plus the sail's a0 (n_x)^2 R(t_k) n with n the semilinear control of Eq. 31 at
// s = tau_k Delta_t and t_k = t_i + s, both affine in the time variables T. The two parts share
// no input, so f's Hessian at a point is two small blocks, each by hyper-dual pairs: 21 pairs of
// the 6 states and 21-36 of the control and time inputs, instead of pairs over the segment's
// 30-32 columns. Control continuity (Eqs. 40-42) is bilinear in udot_i and Delta_t: closed form.
// The phase links are linear. The path and point blocks are small: hyper-dual pairs over their
// columns, with the node time on hyper-dual numbers when it moves with free times.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/internal/lobatto_hessian.h"
#include "sailtraj/mesh/transcription.h"

namespace sailtraj {
namespace {

using internal::ForEachPair;
using internal::ForEachPairOf;

// Eq. 31 on hyper-dual numbers (as transcription.cc's Semilinear).
Vec3<HyperDual> SemilinearHd(const Vec3<HyperDual>& u, const Vec3<HyperDual>& udot,
                             const HyperDual& s) {
  const Vec3<HyperDual> w = u + s * udot;
  return w / sqrt(w(0) * w(0) + w(1) * w(1) + w(2) * w(2));
}

bool LinearBlock(const BlockInfo& b) {
  return b.kind == BlockKind::kPhaseLink || (b.kind == BlockKind::kContinuity && !b.time_cols);
}

}  // namespace

const SparseMatrixd* Transcription::LagrangianHessianPattern() const {
  if (!hessian_built_) BuildHessianPattern();
  return &hessian_pattern_;
}

void Transcription::BuildHessianPattern() const {
  hessian_built_ = true;
  std::vector<const std::vector<int>*> cols;
  for (const BlockInfo& b : blocks_) cols.push_back(LinearBlock(b) ? nullptr : &b.cols);
  internal::BlockHessianPattern(num_variables_, cols, &hessian_pattern_, &hessian_slots_);
}

HyperDual Transcription::NodeTimeHd(const BlockInfo& b, int node, const HyperDual* in) const {
  HyperDual t(spec_.phases[b.phase].t[node]);
  const int nc = static_cast<int>(b.cols.size());
  const std::array<double, 2> s = TimeSensitivity(b.phase, node);
  for (int w = 0; w < b.time_cols; ++w) {
    const int c = nc - b.time_cols + w;
    const double slope = s[b.cols[c] == start_time_index_ ? 0 : 1];
    t += slope * (in[c] - HyperDual(in[c].a));  // the seeds only: the value is the node's
  }
  return t;
}

Eigen::MatrixXd Transcription::DefectHessian(const BlockInfo& b, const double* in,
                                             const double* w) const {
  const auto& g = GaussLobatto7Constants();
  const PhaseSpec& ph = spec_.phases[b.phase];
  const PhaseLayout& L = layout_[b.phase];
  const int seg = b.index, k = static_cast<int>(b.cols.size()), nt = b.time_cols;
  const int nctl = L.free ? 6 : 0;
  const int q = 6 + nctl + nt;  // a point's inputs: x, (u_i, udot_i), (time variables)
  const std::array<int, 4> state_col =
      L.free ? std::array<int, 4>{0, 12, 18, 24} : std::array<int, 4>{0, 6, 12, 18};
  const double ta = ph.t[seg], dt = ph.t[seg + 1] - ta;
  const std::array<double, 2> sa = TimeSensitivity(b.phase, seg);
  const std::array<double, 2> sb = TimeSensitivity(b.phase, seg + 1);
  auto which = [&](int w) { return b.cols[k - nt + w] == start_time_index_ ? 0 : 1; };
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(k);  // d Delta_t / d z
  for (int w = 0; w < nt; ++w) delta[k - nt + w] = sb[which(w)] - sa[which(w)];

  // The rows after the state: the control and the time variables, each a column of z.
  auto set_rows = [&](int, internal::LobattoPoint* pt) {
    for (int r = 0; r < nctl; ++r) {
      pt->p[6 + r] = in[6 + r];
      pt->P(6 + r, 6 + r) = 1.0;
    }
    for (int v = 0; v < nt; ++v) {
      pt->p[6 + nctl + v] = in[k - nt + v];
      pt->P(6 + nctl + v, k - nt + v) = 1.0;
    }
  };
  const bool sail = ph.sail_on() && spec_.model.a0 != 0.0;
  std::vector<HyperDual> xin(6), sin_(nctl + nt);
  std::vector<int> sail_inputs(nctl + nt);
  for (int i = 0; i < nctl + nt; ++i) sail_inputs[i] = i;
  auto evaluate = [&](int kp, internal::LobattoPoint* pt) {
    pt->f.setZero(6);
    pt->J.setZero(6, q);
    pt->D.assign(6, Eigen::MatrixXd::Zero(q, q));
    const double tk = ta + g.tau[kp] * dt;
    // Gravity and Coriolis: pairs over the 6 states.
    for (int c = 0; c < 6; ++c) xin[c] = HyperDual(pt->p[c]);
    State<HyperDual> x;
    ForEachPair(&xin, [&](int a, int c) {
      for (int r = 0; r < 6; ++r) x(r) = xin[r];
      const State<HyperDual> f =
          SailDynamics<HyperDual>(spec_.model, HyperDual(tk), x, Vec3<HyperDual>::Zero(), false);
      for (int r = 0; r < 6; ++r) {
        pt->D[r](a, c) = pt->D[r](c, a) = f(r).d;
        if (a == c) pt->J(r, a) = f(r).b;
        pt->f[r] = f(r).a;
      }
    });
    if (!sail) return;
    if (!L.free) {  // a fixed law at fixed times: a constant acceleration
      const Vec3d& n = L.fixed_u[seg][kp];
      pt->f.tail<3>() += (spec_.model.a0 * n(0) * n(0)) * (L.frames[seg][kp] * n);
      return;
    }
    // The sail term: pairs over (u_i, udot_i, time variables).
    for (int i = 0; i < nctl + nt; ++i) sin_[i] = HyperDual(pt->p[6 + i]);
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    ForEachPairOf(&sin_, sail_inputs, [&](int a, int c) {
      const Vec3<HyperDual> u(sin_[0], sin_[1], sin_[2]), udot(sin_[3], sin_[4], sin_[5]);
      HyperDual t_a(ta), t_b(ta + dt);
      for (int v = 0; v < nt; ++v) {
        const HyperDual seed = sin_[nctl + v] - HyperDual(sin_[nctl + v].a);
        t_a += sa[which(v)] * seed;
        t_b += sb[which(v)] * seed;
      }
      const HyperDual s = g.tau[kp] * (t_b - t_a);
      const Vec3<HyperDual> n = SemilinearHd(u, udot, s);
      Vec3<HyperDual> n_syn;
      if (nt > 0)
        n_syn = SunSailFrame<HyperDual>(spec_.model, t_a + s) * n;
      else
        n_syn = L.frames[seg][kp] * n;
      const Vec3<HyperDual> a_sail = (HyperDual(spec_.model.a0) * n(0) * n(0)) * n_syn;
      for (int r = 0; r < 3; ++r) {
        pt->D[3 + r](6 + a, 6 + c) = pt->D[3 + r](6 + c, 6 + a) = a_sail(r).d;
        if (a == c) pt->J(3 + r, 6 + a) = a_sail(r).b;
        acc(r) = a_sail(r).a;
      }
    });
    pt->f.tail<3>() += acc;
  };
  return internal::LobattoDefectHessian(6, q, k, in, state_col, dt, delta, w, set_rows, evaluate);
}

Eigen::MatrixXd Transcription::ContinuityHessian(const BlockInfo& b, const double* w) const {
  // u_i + udot_i Delta_t - u_i+1 (columns u_i, udot_i, u_i+1, time variables): the only second
  // derivatives are d^2 / d udot_c d T = d Delta_t / d T.
  const int k = static_cast<int>(b.cols.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(k, k);
  const std::array<double, 2> sa = TimeSensitivity(b.phase, b.index);
  const std::array<double, 2> sb = TimeSensitivity(b.phase, b.index + 1);
  for (int v = 0; v < b.time_cols; ++v) {
    const int col = k - b.time_cols + v;
    const int which = b.cols[col] == start_time_index_ ? 0 : 1;
    for (int c = 0; c < 3; ++c) h(col, 3 + c) = h(3 + c, col) = w[c] * (sb[which] - sa[which]);
  }
  return h;
}

Eigen::MatrixXd Transcription::BlockHessianByPairs(const BlockInfo& b, const double* in,
                                                   const double* w) const {
  const int k = static_cast<int>(b.cols.size());
  std::vector<HyperDual> hin(in, in + k), out(b.rows);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(k, k);
  const PointConstraint* pc =
      b.kind == BlockKind::kPoint ? spec_.point_constraints[b.point].constraint.get() : nullptr;
  ForEachPair(&hin, [&](int a, int c) {
    if (pc) {  // as EvalBlock, with the node time on hyper-dual numbers
      State<HyperDual> x;
      for (int r = 0; r < 6; ++r) x(r) = hin[r];
      Vec3<HyperDual> u;
      if (pc->UsesControl())
        u << hin[6], hin[7], hin[8];
      else
        u = NodeControlConstant(b.phase, b.index).cast<HyperDual>();
      pc->Evaluate(spec_.model, NodeTimeHd(b, b.index, hin.data()), x, u, out.data());
    } else {
      EvalBlock<HyperDual>(b, hin.data(), out.data());
    }
    double sum = 0.0;
    for (int r = 0; r < b.rows; ++r) sum += w[r] * out[r].d;
    h(a, c) = h(c, a) = sum;
  });
  return h;
}

bool Transcription::EvaluateLagrangianHessian(const Eigen::VectorXd& x,
                                              const Eigen::VectorXd& lambda,
                                              SparseMatrixd* hessian) const {
  if (lambda.size() != num_constraints_ || !SyncTimes(x)) return false;
  if (!hessian_built_) BuildHessianPattern();
  if (hessian->nonZeros() != hessian_pattern_.nonZeros()) return false;  // not our pattern
  double* values = hessian->valuePtr();
  std::fill(values, values + hessian->nonZeros(), 0.0);
  std::vector<double> in;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const BlockInfo& b = blocks_[i];
    if (hessian_slots_[i].empty()) continue;
    const double* w = lambda.data() + b.row0;
    if (std::all_of(w, w + b.rows, [](double v) { return v == 0.0; })) continue;
    const int k = static_cast<int>(b.cols.size());
    in.resize(k);
    for (int c = 0; c < k; ++c) in[c] = x[b.cols[c]];
    const Eigen::MatrixXd h = b.kind == BlockKind::kDefect ? DefectHessian(b, in.data(), w)
                              : b.kind == BlockKind::kContinuity
                                  ? ContinuityHessian(b, w)
                                  : BlockHessianByPairs(b, in.data(), w);
    internal::ScatterBlockHessian(h, hessian_slots_[i], values);
  }
  return internal::AllFinite(values, static_cast<int>(hessian->nonZeros()));
}

}  // namespace sailtraj
