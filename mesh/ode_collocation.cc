#include "sailtraj/mesh/ode_collocation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "sailtraj/mesh/gauss_lobatto7.h"

namespace sailtraj {
namespace {

std::string Num(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

void Require(bool ok, const std::string& who, const std::string& field, double value,
             const std::string& what) {
  if (!ok) throw std::invalid_argument(who + ": " + field + " " + Num(value) + " " + what);
}

template <typename F>
void RequireSet(const F& function, const std::string& who, const std::string& field) {
  if (!function) throw std::invalid_argument(who + ": " + field + " is empty; it must be set");
}

}  // namespace

OdeCollocation::OdeCollocation(OdeCollocationSpec spec) : spec_(std::move(spec)) {
  const std::string who = "OdeCollocation";
  Require(spec_.num_states >= 1, who, "num_states", spec_.num_states, "must be >= 1");
  Require(spec_.num_controls >= 0, who, "num_controls", spec_.num_controls, "must be >= 0");
  RequireSet(spec_.dynamics, who, "dynamics");
  Require(std::isfinite(spec_.t0), who, "t0", spec_.t0, "must be finite");
  Require(std::isfinite(spec_.tf) && spec_.tf > spec_.t0, who, "tf", spec_.tf,
          "must be finite and > t0 " + Num(spec_.t0));
  n_ = spec_.num_states;
  m_ = spec_.num_controls;
  sigma_ = spec_.node_fractions;
  if (sigma_.empty()) {
    Require(spec_.num_segments >= 1, who, "num_segments", spec_.num_segments,
            "must be >= 1 when node_fractions is empty");
    const int N = spec_.num_segments;
    for (int i = 0; i <= N; ++i) sigma_.push_back(static_cast<double>(i) / N);
  } else {
    const int N = static_cast<int>(sigma_.size()) - 1;
    Require(N >= 1, who, "node_fractions.size()", sigma_.size(), "must be >= 2");
    Require(spec_.num_segments == 0 || spec_.num_segments == N, who, "num_segments",
            spec_.num_segments, "must be 0 or node_fractions.size() - 1 = " + Num(N));
    Require(sigma_.front() == 0.0, who, "node_fractions[0]", sigma_.front(), "must be 0");
    Require(sigma_.back() == 1.0, who, "node_fractions.back()", sigma_.back(), "must be 1");
    for (int i = 1; i <= N; ++i)
      Require(sigma_[i] > sigma_[i - 1], who, "node_fractions[" + std::to_string(i) + "]",
              sigma_[i], "must be > node_fractions[i-1] " + Num(sigma_[i - 1]));
  }
  auto check = [&](const auto& list, const std::string& name) {
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string field = name + "[" + std::to_string(k) + "]";
      Require(list[k].size >= 1, who, field + ".size", list[k].size, "must be >= 1");
      RequireSet(list[k].evaluate, who, field + ".evaluate");
    }
  };
  check(spec_.path_constraints, "path_constraints");
  check(spec_.boundary_conditions, "boundary_conditions");

  // Layout (header): per segment x_i, u_i, x_i2, x_i3; then x_N, u_N, (t0), (tf).
  const int N = NumSegments();
  stride_ = 3 * n_ + m_;
  num_variables_ = N * stride_ + n_ + m_;
  if (spec_.free_t0) t0_index_ = num_variables_++;
  if (spec_.free_tf) tf_index_ = num_variables_++;
  auto add_times = [&](Columns* c) {
    if (t0_index_ >= 0) {
      c->t0_pos = static_cast<int>(c->cols.size());
      c->cols.push_back(t0_index_);
    }
    if (tf_index_ >= 0) {
      c->tf_pos = static_cast<int>(c->cols.size());
      c->cols.push_back(tf_index_);
    }
  };
  segment_cols_.resize(N);
  for (int i = 0; i < N; ++i) {
    for (int c = 0; c < 4 * n_ + 2 * m_; ++c) segment_cols_[i].cols.push_back(StateIndex(i) + c);
    add_times(&segment_cols_[i]);
  }
  node_cols_.resize(N + 1);
  for (int i = 0; i <= N; ++i) {
    for (int c = 0; c < n_ + m_; ++c) node_cols_[i].cols.push_back(StateIndex(i) + c);
    add_times(&node_cols_[i]);
  }
  for (int c = 0; c < n_; ++c) endpoint_cols_.cols.push_back(StateIndex(0) + c);
  for (int c = 0; c < n_; ++c) endpoint_cols_.cols.push_back(StateIndex(N) + c);
  add_times(&endpoint_cols_);

  // Blocks: defects, path constraints, boundary conditions; each dense in its columns.
  int row = 0;
  auto add_block = [&](Kind kind, int index, int which, int rows) {
    blocks_.push_back({kind, index, which, row, rows, {}});
    row += rows;
  };
  for (int i = 0; i < N; ++i) add_block(Kind::kDefect, i, 0, 3 * n_);
  path_row0_ = row;
  for (const OdePathConstraint& pc : spec_.path_constraints) {
    path_offset_.push_back(path_rows_);
    path_rows_ += pc.size;
  }
  for (int i = 0; i <= N; ++i)
    for (size_t k = 0; k < spec_.path_constraints.size(); ++k)
      add_block(Kind::kPath, i, static_cast<int>(k), spec_.path_constraints[k].size);
  for (size_t k = 0; k < spec_.boundary_conditions.size(); ++k) {
    boundary_row0_.push_back(row);
    add_block(Kind::kBoundary, 0, static_cast<int>(k), spec_.boundary_conditions[k].size);
  }
  num_constraints_ = row;
  std::vector<Eigen::Triplet<double>> triplets;
  for (const Block& b : blocks_)
    for (int r = 0; r < b.rows; ++r)
      for (int col : ColumnsOf(b).cols) triplets.emplace_back(b.row0 + r, col, 1.0);
  pattern_.resize(num_constraints_, num_variables_);
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  for (Block& b : blocks_) {
    const std::vector<int>& cols = ColumnsOf(b).cols;
    for (int r = 0; r < b.rows; ++r)
      for (int col : cols) {
        const int* it = std::lower_bound(inner + outer[col], inner + outer[col + 1], b.row0 + r);
        b.slots.push_back(static_cast<int>(it - inner));
      }
  }
  BuildHessianPattern();
}

template <typename T>
void OdeCollocation::EvalSegment(int segment, const T* in, bool defect_f,
                                 SegmentPoints<T>* p) const {
  const auto& g = GaussLobatto7Constants();
  const Columns& c = segment_cols_[segment];
  const T t0 = StartTime(c, in), span = EndTime(c, in) - t0;
  const double s0 = sigma_[segment], ds = sigma_[segment + 1] - s0;
  p->dt = ds * span;
  p->x.assign(7 * n_, T());
  p->u.assign(7 * m_, T());
  p->f.assign(7 * n_, T());
  // Inputs: x_i [0, n), u_i [n, n+m), x_i2, x_i3, x_i+1, u_i+1.
  const int x_off[4] = {0, n_ + m_, 2 * n_ + m_, 3 * n_ + m_};
  const T* u0 = in + n_;
  const T* u1 = in + 4 * n_ + m_;
  for (int k = 0; k < 7; ++k) {
    p->t[k] = t0 + (s0 + g.tau[k] * ds) * span;
    for (int j = 0; j < m_; ++j) p->u[k * m_ + j] = (1.0 - g.tau[k]) * u0[j] + g.tau[k] * u1[j];
  }
  auto f_at = [&](int k) {
    const T* u = m_ > 0 ? &p->u[k * m_] : nullptr;
    if constexpr (std::is_same_v<T, Complex>)
      spec_.dynamics(p->t[k], &p->x[k * n_], u, &p->f[k * n_]);
    else
      spec_.dynamics_hd(p->t[k], &p->x[k * n_], u, &p->f[k * n_]);
  };
  for (int j = 0; j < 4; ++j) {
    const int k = GaussLobatto7::kStatePoint[j];
    std::copy(in + x_off[j], in + x_off[j] + n_, p->x.begin() + k * n_);
    f_at(k);
  }
  for (int d = 0; d < 3; ++d) {  // Eqs. 32-34
    const int k = GaussLobatto7::kDefectPoint[d];
    for (int r = 0; r < n_; ++r) {
      T xd = 0.0, fsum = 0.0;
      for (int j = 0; j < 4; ++j) {
        const int kj = GaussLobatto7::kStatePoint[j];
        xd += g.a[d][j] * p->x[kj * n_ + r];
        fsum += g.v[d][j] * p->f[kj * n_ + r];
      }
      p->x[k * n_ + r] = xd + p->dt * fsum;
    }
    if (defect_f) f_at(k);
  }
}

template <typename T>
void OdeCollocation::EvalBlock(const Block& b, const T* in, T* out) const {
  const Columns& c = ColumnsOf(b);
  constexpr bool kComplex = std::is_same_v<T, Complex>;
  if (b.kind == Kind::kBoundary) {
    const OdeBoundaryCondition& bc = spec_.boundary_conditions[b.which];
    if constexpr (kComplex)
      bc.evaluate(StartTime(c, in), in, EndTime(c, in), in + n_, out);
    else
      bc.evaluate_hd(StartTime(c, in), in, EndTime(c, in), in + n_, out);
    return;
  }
  if (b.kind == Kind::kPath) {
    const T t0 = StartTime(c, in), t = t0 + sigma_[b.index] * (EndTime(c, in) - t0);
    const OdePathConstraint& pc = spec_.path_constraints[b.which];
    if constexpr (kComplex)
      pc.evaluate(t, in, m_ > 0 ? in + n_ : nullptr, out);
    else
      pc.evaluate_hd(t, in, m_ > 0 ? in + n_ : nullptr, out);
    return;
  }
  const auto& g = GaussLobatto7Constants();
  SegmentPoints<T> p;
  EvalSegment(b.index, in, true, &p);
  for (int d = 0; d < 3; ++d) {  // Eqs. 35-37
    const int kd = GaussLobatto7::kDefectPoint[d];
    for (int r = 0; r < n_; ++r) {
      T zeta = 0.0, wsum = g.w_self[d] * p.f[kd * n_ + r];
      for (int j = 0; j < 4; ++j) {
        const int kj = GaussLobatto7::kStatePoint[j];
        zeta += g.b[d][j] * p.x[kj * n_ + r];
        wsum += g.w[d][j] * p.f[kj * n_ + r];
      }
      out[d * n_ + r] = zeta + p.dt * wsum;
    }
  }
}

bool OdeCollocation::EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const {
  residual->resize(num_constraints_);
  std::vector<Complex> out;
  for (const Block& b : blocks_) {
    const std::vector<Complex> in = Gather<Complex>(ColumnsOf(b), x);
    out.resize(b.rows);
    EvalBlock(b, in.data(), out.data());
    for (int r = 0; r < b.rows; ++r) (*residual)[b.row0 + r] = out[r].real();
  }
  return residual->allFinite();
}

bool OdeCollocation::EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                                      SparseMatrixd* jacobian) const {
  residual->resize(num_constraints_);
  double* values = jacobian->valuePtr();
  const double h = kComplexStep;
  bool finite = true;
  std::vector<Complex> out;
  for (const Block& b : blocks_) {
    std::vector<Complex> in = Gather<Complex>(ColumnsOf(b), x);
    const int nc = static_cast<int>(in.size());
    out.resize(b.rows);
    EvalBlock(b, in.data(), out.data());
    for (int r = 0; r < b.rows; ++r) (*residual)[b.row0 + r] = out[r].real();
    for (int c = 0; c < nc; ++c) {
      const double v = in[c].real();
      in[c] = Complex(v, h);
      EvalBlock(b, in.data(), out.data());
      in[c] = Complex(v, 0.0);
      for (int r = 0; r < b.rows; ++r) {
        const double d = out[r].imag() / h;
        values[b.slots[r * nc + c]] = d;
        if (!std::isfinite(d)) finite = false;
      }
    }
  }
  return finite && residual->allFinite();
}

Eigen::VectorXd OdeCollocation::state(const Eigen::VectorXd& X, int node) const {
  return X.segment(StateIndex(node), n_);
}

Eigen::VectorXd OdeCollocation::control(const Eigen::VectorXd& X, int node) const {
  return m_ > 0 ? Eigen::VectorXd(X.segment(ControlIndex(node), m_)) : Eigen::VectorXd();
}

Eigen::VectorXd OdeCollocation::internal_state(const Eigen::VectorXd& X, int segment, int k) const {
  return X.segment(InternalStateIndex(segment, k), n_);
}

double OdeCollocation::t0(const Eigen::VectorXd& X) const {
  return t0_index_ >= 0 ? X[t0_index_] : spec_.t0;
}

double OdeCollocation::tf(const Eigen::VectorXd& X) const {
  return tf_index_ >= 0 ? X[tf_index_] : spec_.tf;
}

std::vector<double> OdeCollocation::NodeTimes(const Eigen::VectorXd& X) const {
  const double a = t0(X), span = tf(X) - a;
  std::vector<double> t(sigma_.size());
  for (size_t i = 0; i < sigma_.size(); ++i) t[i] = a + sigma_[i] * span;
  return t;
}

int OdeCollocation::Locate(const Eigen::VectorXd& X, double t, double* tau) const {
  const std::vector<double> nodes = NodeTimes(X);
  const auto it = std::upper_bound(nodes.begin() + 1, nodes.end() - 1, t);
  const int i = static_cast<int>(it - nodes.begin()) - 1;
  *tau = std::clamp((t - nodes[i]) / (nodes[i + 1] - nodes[i]), 0.0, 1.0);
  return i;
}

Eigen::VectorXd OdeCollocation::StateAt(const Eigen::VectorXd& X, double t) const {
  double tau;
  const int i = Locate(X, t, &tau);
  const std::vector<Complex> in = Gather<Complex>(segment_cols_[i], X);
  SegmentPoints<Complex> p;
  EvalSegment(i, in.data(), false, &p);
  std::array<double, 4> value, slope;
  GaussLobatto7Constants().Basis(tau, &value, &slope);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
  for (int j = 0; j < 4; ++j) {
    const int k = GaussLobatto7::kStatePoint[j];
    for (int r = 0; r < n_; ++r)
      x[r] += value[j] * p.x[k * n_ + r].real() + slope[j] * (p.dt * p.f[k * n_ + r]).real();
  }
  return x;
}

Eigen::VectorXd OdeCollocation::ControlAt(const Eigen::VectorXd& X, double t) const {
  double tau;
  const int i = Locate(X, t, &tau);
  if (m_ == 0) return Eigen::VectorXd();
  return (1.0 - tau) * control(X, i) + tau * control(X, i + 1);
}

Eigen::VectorXd OdeCollocation::InitialGuess(
    const std::function<Eigen::VectorXd(double)>& state_of_t,
    const std::function<Eigen::VectorXd(double)>& control_of_t) const {
  const auto& g = GaussLobatto7Constants();
  Eigen::VectorXd X = Eigen::VectorXd::Zero(num_variables_);
  const double a = spec_.t0, span = spec_.tf - spec_.t0;
  auto put = [&](int index, const Eigen::VectorXd& v, int size, const char* what) {
    Require(v.size() == size, "OdeCollocation::InitialGuess", std::string(what) + " size", v.size(),
            "must be " + Num(size));
    X.segment(index, size) = v;
  };
  for (int i = 0; i < NumNodes(); ++i) {
    const double t = a + sigma_[i] * span;
    put(StateIndex(i), state_of_t(t), n_, "state_of_t");
    if (m_ > 0 && control_of_t) put(ControlIndex(i), control_of_t(t), m_, "control_of_t");
    if (i == NumSegments()) break;
    const double ds = sigma_[i + 1] - sigma_[i];
    for (int k = 0; k < 2; ++k) {
      const double tau = g.tau[GaussLobatto7::kStatePoint[k + 1]];
      put(InternalStateIndex(i, k), state_of_t(a + (sigma_[i] + tau * ds) * span), n_,
          "state_of_t");
    }
  }
  if (t0_index_ >= 0) X[t0_index_] = spec_.t0;
  if (tf_index_ >= 0) X[tf_index_] = spec_.tf;
  return X;
}

// --- Objective ---------------------------------------------------------------------------

OdeObjective::OdeObjective(const OdeCollocation& collocation, OdeMayer mayer, OdeLagrange lagrange)
    : OdeObjective(collocation, std::move(mayer), std::move(lagrange), {}, {}) {}

OdeObjective::OdeObjective(const OdeCollocation& collocation, OdeMayer mayer, OdeLagrange lagrange,
                           OdeMayerOf<HyperDual> mayer_hd, OdeLagrangeOf<HyperDual> lagrange_hd)
    : collocation_(collocation),
      mayer_(std::move(mayer)),
      lagrange_(std::move(lagrange)),
      mayer_hd_(std::move(mayer_hd)),
      lagrange_hd_(std::move(lagrange_hd)) {
  if (!mayer_ && !lagrange_)
    throw std::invalid_argument("OdeObjective: mayer and lagrange are both empty");
}

const std::array<double, 7>& OdeObjective::QuadratureWeights() {
  static const std::array<double, 7> weights = [] {
    std::array<double, 7> w{};
    const auto& g = GaussLobatto7Constants();
    for (int k = 0; k < 7; ++k) {
      // P6 is stationary at the interior points (roots of P6'), so the rounding of tau to
      // double does not enter to first order.
      const long double x = 2.0L * g.tau[k] - 1.0L, x2 = x * x;
      const long double p6 = (((231.0L * x2 - 315.0L) * x2 + 105.0L) * x2 - 5.0L) / 16.0L;
      w[k] = static_cast<double>(1.0L / (42.0L * p6 * p6));
    }
    return w;
  }();
  return weights;
}

std::vector<std::vector<int>> OdeObjective::HessianGroups(int num_variables) const {
  std::vector<std::vector<int>> groups;
  if (mayer_) groups.push_back(collocation_.endpoint_cols_.cols);
  if (lagrange_)
    for (const OdeCollocation::Columns& c : collocation_.segment_cols_) groups.push_back(c.cols);
  return groups;
}

bool OdeObjective::Evaluate(const Eigen::VectorXd& x, double* value,
                            Eigen::VectorXd* gradient) const {
  const OdeCollocation& oc = collocation_;
  const int n = oc.n_, m = oc.m_;
  const double h = OdeCollocation::kComplexStep;
  *value = 0.0;
  if (gradient) gradient->setZero(oc.NumVariables());
  // Adds term(in) of a column set to the value and its complex-step derivatives to the gradient.
  auto accumulate = [&](const OdeCollocation::Columns& cols, const auto& term) {
    std::vector<Complex> in = OdeCollocation::Gather<Complex>(cols, x);
    *value += term(in.data()).real();
    if (!gradient) return;
    for (size_t c = 0; c < in.size(); ++c) {
      const double v = in[c].real();
      in[c] = Complex(v, h);
      (*gradient)[cols.cols[c]] += term(in.data()).imag() / h;
      in[c] = Complex(v, 0.0);
    }
  };
  if (mayer_) {
    const OdeCollocation::Columns& c = oc.endpoint_cols_;
    accumulate(c, [&](const Complex* in) {
      return mayer_(oc.StartTime(c, in), in, oc.EndTime(c, in), in + n);
    });
  }
  if (lagrange_) {
    const std::array<double, 7>& W = QuadratureWeights();
    OdeCollocation::SegmentPoints<Complex> p;
    for (int i = 0; i < oc.NumSegments(); ++i) {
      accumulate(oc.segment_cols_[i], [&](const Complex* in) {
        oc.EvalSegment(i, in, false, &p);
        Complex sum = 0.0;
        for (int k = 0; k < 7; ++k)
          sum += W[k] * lagrange_(p.t[k], &p.x[k * n], m > 0 ? &p.u[k * m] : nullptr);
        return p.dt * sum;
      });
    }
  }
  return std::isfinite(*value) && (!gradient || gradient->allFinite());
}

template void OdeCollocation::EvalSegment<HyperDual>(int, const HyperDual*, bool,
                                                     SegmentPoints<HyperDual>*) const;
template void OdeCollocation::EvalBlock<HyperDual>(const Block&, const HyperDual*,
                                                   HyperDual*) const;

}  // namespace sailtraj
