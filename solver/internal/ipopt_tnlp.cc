// The IPOPT adapter of solver/internal/ipopt_tnlp.h and the exact Hessian by differences
// (docs/DECISIONS.md D71).
#include "sailtraj/solver/internal/ipopt_tnlp.h"

#include <IpIpoptCalculatedQuantities.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace sailtraj {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace

Ipopt::ApplicationReturnStatus InitializeReproducibly(Ipopt::IpoptApplication* app) {
  app->Options()->SetIntegerValue("mumps_pivot_order", 2);  // AMF
  return app->Initialize(std::string());                    // "": no options file
}

// Lower-triangular Hessian pattern of the Lagrangian (structural J^T J plus the objective's
// groups), its column colouring for finite differences of the gradient, and the values.
class HessianByDifferences {
 public:
  HessianByDifferences(const SparseMatrixd& jac, const std::vector<std::vector<int>>& groups, int n)
      : n_(n) {
    // Columns coupled through a constraint row, or through an objective group.
    std::vector<std::vector<int>> rows_of(n), cols_of_row(jac.rows());
    for (int c = 0; c < jac.outerSize(); ++c)
      for (int p = jac.outerIndexPtr()[c]; p < jac.outerIndexPtr()[c + 1]; ++p)
        cols_of_row[jac.innerIndexPtr()[p]].push_back(c);
    std::vector<std::vector<int>> cliques = cols_of_row;
    cliques.insert(cliques.end(), groups.begin(), groups.end());
    std::vector<std::vector<int>> adj(n);
    for (const auto& q : cliques)
      for (int a : q)
        for (int b : q) adj[a].push_back(b);
    for (int j = 0; j < n; ++j) {
      auto& v = adj[j];
      v.push_back(j);
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    column_rows_ = adj;  // H(:, j) may be non-zero in rows adj[j] (symmetric pattern)
    // Dense columns (a free time couples with every defect): each is differenced alone, and
    // the other columns take their entries in its row from it by symmetry, so a dense column
    // does not force every other column into a colour of its own.
    const size_t dense_size = std::max<size_t>(200, n / 4);
    dense_.assign(n, 0);
    for (int j = 0; j < n; ++j) dense_[j] = adj[j].size() > dense_size;
    // Greedy colouring: columns of one colour share no (non-dense) row of H.
    colour_.assign(n, -1);
    num_colours_ = 0;
    std::vector<std::vector<char>> used;  // used[colour][row]
    for (int j = 0; j < n; ++j) {
      int c = dense_[j] ? num_colours_ : 0;
      for (; c < num_colours_; ++c) {
        if (dense_colour_[c]) continue;
        bool clash = false;
        for (int r : adj[j])
          if (!dense_[r] && used[c][r]) {
            clash = true;
            break;
          }
        if (!clash) break;
      }
      if (c == num_colours_) {
        used.emplace_back(n, 0);
        dense_colour_.push_back(dense_[j]);
        ++num_colours_;
      }
      for (int r : adj[j]) used[c][r] = 1;
      colour_[j] = c;
    }
    members_.assign(num_colours_, {});
    for (int j = 0; j < n; ++j) members_[colour_[j]].push_back(j);
    for (int j = 0; j < n; ++j)
      for (int r : adj[j])
        if (r >= j) {
          lower_rows_.push_back(r);
          lower_cols_.push_back(j);
        }
  }
  int nnz() const { return static_cast<int>(lower_rows_.size()); }
  int num_colours() const { return num_colours_; }
  void Structure(Index* iRow, Index* jCol) const {
    for (int k = 0; k < nnz(); ++k) iRow[k] = lower_rows_[k], jCol[k] = lower_cols_[k];
  }
  // grad(x): the Lagrangian's gradient. Fills the lower triangle in Structure's order.
  template <typename Gradient>
  bool Values(const Eigen::VectorXd& x, const Gradient& grad, Number* values) const {
    Eigen::VectorXd g0, g1;
    // H(r, j) per column j, in adjacency order.
    std::vector<std::vector<double>> col(n_);
    for (int c = 0; c < num_colours_; ++c) {
      // Central differences: the gradient's entries reach ~1e6 near the Earth, so a forward
      // difference's rounding (eps |g| / h) would swamp the curvature; h = 1e-5 keeps
      // rounding and truncation (h^2 |g'''|) both near 1e-5 relative.
      Eigen::VectorXd xp = x, xm = x;
      const std::vector<int>& members = members_[c];
      std::vector<double> h(members.size());
      for (size_t k = 0; k < members.size(); ++k) {
        const int j = members[k];
        h[k] = 1e-5 * std::max(1.0, std::abs(x[j]));
        xp[j] += h[k];
        xm[j] -= h[k];
        h[k] = xp[j] - xm[j];  // the representable step, both sides
      }
      if (!grad(xp, &g1) || !grad(xm, &g0)) return false;
      for (size_t k = 0; k < members.size(); ++k) {
        const int j = members[k];
        auto& v = col[j];
        v.resize(column_rows_[j].size());
        for (size_t q = 0; q < column_rows_[j].size(); ++q)
          v[q] = (g1[column_rows_[j][q]] - g0[column_rows_[j][q]]) / h[k];
      }
    }
    auto entry = [&](int r, int j) {
      const auto& rows = column_rows_[j];
      const auto it = std::lower_bound(rows.begin(), rows.end(), r);
      return col[j][it - rows.begin()];
    };
    for (int k = 0; k < nnz(); ++k) {
      const int r = lower_rows_[k], j = lower_cols_[k];
      if (dense_[j])
        values[k] = entry(r, j);
      else if (dense_[r])
        values[k] = entry(j, r);
      else
        values[k] = r == j ? entry(r, j) : 0.5 * (entry(r, j) + entry(j, r));
    }
    return true;
  }

 private:
  int n_;
  int num_colours_ = 0;
  std::vector<int> colour_;
  std::vector<char> dense_, dense_colour_;
  std::vector<std::vector<int>> members_;  // columns of each colour
  std::vector<std::vector<int>> column_rows_;
  std::vector<int> lower_rows_, lower_cols_;
};

// The union of the constraints' Hessian pattern (lower triangle) and the objective's groups, and
// the map from each into it.
class AnalyticHessian {
 public:
  AnalyticHessian(const NonlinearSystem& system, const std::vector<std::vector<int>>& groups, int n)
      : system_pattern_(*system.LagrangianHessianPattern()) {
    std::vector<Eigen::Triplet<double>> entries;
    for (int c = 0; c < system_pattern_.outerSize(); ++c)
      for (int p = system_pattern_.outerIndexPtr()[c]; p < system_pattern_.outerIndexPtr()[c + 1];
           ++p)
        entries.emplace_back(system_pattern_.innerIndexPtr()[p], c, 1.0);
    for (const auto& g : groups)
      for (int a : g)
        for (int b : g)
          if (a >= b) entries.emplace_back(a, b, 1.0);
    all_.resize(n, n);
    all_.setFromTriplets(entries.begin(), entries.end());
    all_.makeCompressed();
    for (int c = 0; c < system_pattern_.outerSize(); ++c)
      for (int p = system_pattern_.outerIndexPtr()[c]; p < system_pattern_.outerIndexPtr()[c + 1];
           ++p)
        system_slot_.push_back(Slot(system_pattern_.innerIndexPtr()[p], c));
    system_values_ = system_pattern_;
  }
  int nnz() const { return static_cast<int>(all_.nonZeros()); }
  void Structure(Index* iRow, Index* jCol) const {
    Index k = 0;
    for (int c = 0; c < all_.outerSize(); ++c)
      for (int p = all_.outerIndexPtr()[c]; p < all_.outerIndexPtr()[c + 1]; ++p, ++k) {
        iRow[k] = all_.innerIndexPtr()[p];
        jCol[k] = c;
      }
  }
  bool Values(const NonlinearSystem& system, const NlpObjective& objective,
              const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
              Number* values) {
    std::fill(values, values + nnz(), 0.0);
    if (!system.EvaluateLagrangianHessian(x, lambda, &system_values_)) return false;
    for (size_t k = 0; k < system_slot_.size(); ++k)
      values[system_slot_[k]] += system_values_.valuePtr()[k];
    bool inside = true;
    const bool ok = objective.AddHessian(x, obj_factor, [&](int r, int c, double v) {
      const int slot = Slot(r, c);
      if (slot < 0) {
        inside = false;
        return;
      }
      values[slot] += v;
    });
    if (!ok || !inside) return false;
    for (int k = 0; k < nnz(); ++k)
      if (!std::isfinite(values[k])) return false;
    return true;
  }

 private:
  // The index of entry (r, c), r >= c, in all_'s values; -1 outside the pattern.
  int Slot(int r, int c) const {
    const int* begin = all_.innerIndexPtr() + all_.outerIndexPtr()[c];
    const int* end = all_.innerIndexPtr() + all_.outerIndexPtr()[c + 1];
    const int* it = std::lower_bound(begin, end, r);
    return it != end && *it == r ? static_cast<int>(it - all_.innerIndexPtr()) : -1;
  }
  const SparseMatrixd& system_pattern_;
  SparseMatrixd system_values_, all_;
  std::vector<int> system_slot_;
};

NlpTnlp::NlpTnlp(const NonlinearSystem& system, const NlpObjective& objective,
                 const NlpBounds& bounds, TnlpSettings settings, const Eigen::VectorXd& x0,
                 NlpSummary* summary)
    : system_(system),
      objective_(objective),
      bounds_(bounds),
      settings_(std::move(settings)),
      x0_(x0),
      summary_(*summary),
      jac_(system.JacobianPattern()),
      n_(system.NumVariables()),
      m_(system.NumConstraints()) {
  if (settings_.hessian == TnlpHessian::kByDifferences)
    hessian_ = std::make_unique<HessianByDifferences>(jac_, objective.HessianGroups(n_), n_);
  if (settings_.hessian == TnlpHessian::kAnalytic)
    analytic_ = std::make_unique<AnalyticHessian>(system, objective.HessianGroups(n_), n_);
}

NlpTnlp::~NlpTnlp() = default;

int NlpTnlp::num_colours() const { return hessian_ ? hessian_->num_colours() : 0; }

bool NlpTnlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                           IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = static_cast<Index>(jac_.nonZeros());
  nnz_h_lag = hessian_ ? hessian_->nnz() : analytic_ ? analytic_->nnz() : 0;
  index_style = C_STYLE;
  return true;
}

bool NlpTnlp::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                              Number* g_u) {
  const double inf = 2e19;  // IPOPT's default nlp_upper_bound_inf is 1e19
  auto clip = [inf](double v) { return std::isfinite(v) ? v : (v > 0 ? inf : -inf); };
  for (Index i = 0; i < n; ++i) {
    x_l[i] = bounds_.x_lower.size() ? clip(bounds_.x_lower[i]) : -inf;
    x_u[i] = bounds_.x_upper.size() ? clip(bounds_.x_upper[i]) : inf;
  }
  for (Index j = 0; j < m; ++j) {
    g_l[j] = bounds_.f_lower.size() ? clip(bounds_.f_lower[j]) : 0.0;
    g_u[j] = bounds_.f_upper.size() ? clip(bounds_.f_upper[j]) : 0.0;
  }
  return true;
}

bool NlpTnlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                 Number* z_U, Index m, bool init_lambda, Number* lambda) {
  if (init_x) std::memcpy(x, x0_.data(), sizeof(double) * n);
  const NlpMultipliers* w = settings_.initial_multipliers;
  if ((init_z || init_lambda) && !w) return false;  // IPOPT asks only when warm-starting
  if (init_z)
    for (Index i = 0; i < n; ++i) {
      z_L[i] = std::max(0.0, w->lower[i]);
      z_U[i] = std::max(0.0, w->upper[i]);
    }
  if (init_lambda) std::memcpy(lambda, w->constraints.data(), sizeof(double) * m);
  return true;
}

bool NlpTnlp::eval_f(Index n, const Number* x, bool, Number& obj_value) {
  const auto t0 = Clock::now();
  ++summary_.objective_evaluations;
  const bool ok = objective_.Evaluate(Eigen::Map<const Eigen::VectorXd>(x, n), &obj_value, nullptr);
  summary_.objective_s += Seconds(t0);
  return ok && std::isfinite(obj_value);
}

bool NlpTnlp::eval_grad_f(Index n, const Number* x, bool, Number* grad_f) {
  const auto t0 = Clock::now();
  double v;
  Eigen::VectorXd g;
  const bool ok = objective_.Evaluate(Eigen::Map<const Eigen::VectorXd>(x, n), &v, &g);
  summary_.objective_s += Seconds(t0);
  if (!ok || g.size() != n || !g.allFinite()) return false;
  std::memcpy(grad_f, g.data(), sizeof(double) * n);
  return true;
}

bool NlpTnlp::eval_g(Index n, const Number* x, bool, Index m, Number* g) {
  const auto t0 = Clock::now();
  ++summary_.constraint_evaluations;
  Eigen::VectorXd F(m);
  const bool ok = system_.EvaluateResidual(Eigen::Map<const Eigen::VectorXd>(x, n), &F);
  summary_.constraints_s += Seconds(t0);
  if (!ok) return false;
  std::memcpy(g, F.data(), sizeof(double) * m);
  return true;
}

bool NlpTnlp::eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                         Number* values) {
  if (!values) {
    Index k = 0;
    for (int c = 0; c < jac_.outerSize(); ++c)
      for (int p = jac_.outerIndexPtr()[c]; p < jac_.outerIndexPtr()[c + 1]; ++p, ++k) {
        iRow[k] = jac_.innerIndexPtr()[p];
        jCol[k] = c;
      }
    return true;
  }
  const auto t0 = Clock::now();
  ++summary_.jacobian_evaluations;
  Eigen::VectorXd F(m);
  const bool ok = system_.EvaluateJacobian(Eigen::Map<const Eigen::VectorXd>(x, n), &F, &jac_);
  summary_.constraints_s += Seconds(t0);
  if (!ok) return false;
  std::memcpy(values, jac_.valuePtr(), sizeof(double) * jac_.nonZeros());
  return true;
}

bool NlpTnlp::eval_h(Index n, const Number* x, bool, Number obj_factor, Index m,
                     const Number* lambda, bool, Index, Index* iRow, Index* jCol, Number* values) {
  // H = 0 has no entries: nothing to fill.
  if (settings_.hessian == TnlpHessian::kZero) return true;
  if (analytic_) {
    if (!values) {
      analytic_->Structure(iRow, jCol);
      return true;
    }
    const auto t0 = Clock::now();
    ++summary_.hessian_evaluations;
    // Copies: IPOPT's arrays have no alignment guarantee, and Eigen's vectorised kernels would
    // round differently on differently aligned data (the same input must give the same bits).
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
    const Eigen::VectorXd lam = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    const bool ok = analytic_->Values(system_, objective_, xv, obj_factor, lam, values);
    summary_.hessian_s += Seconds(t0);
    return ok;
  }
  if (!hessian_) return false;
  if (!values) {
    hessian_->Structure(iRow, jCol);
    return true;
  }
  const auto t0 = Clock::now();
  ++summary_.hessian_evaluations;
  const Eigen::Map<const Eigen::VectorXd> lam(lambda, m);
  SparseMatrixd jac = jac_;
  auto grad = [&](const Eigen::VectorXd& xv, Eigen::VectorXd* g) {
    Eigen::VectorXd F(m), gf;
    double v;
    if (!system_.EvaluateJacobian(xv, &F, &jac)) return false;
    if (!objective_.Evaluate(xv, &v, &gf)) return false;
    *g = obj_factor * gf + jac.transpose() * lam;
    return g->allFinite();
  };
  const bool ok = hessian_->Values(Eigen::Map<const Eigen::VectorXd>(x, n), grad, values);
  summary_.hessian_s += Seconds(t0);
  return ok;
}

bool NlpTnlp::intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value,
                                    Number inf_pr, Number inf_du, Number mu, Number,
                                    Number regularization_size, Number, Number, Index,
                                    const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  // The regularisation IPOPT reports at iteration k is the one of the step that led to it;
  // the last one seen is the final step's.
  summary_.last_regularization = regularization_size;
  if (regularization_size > 0) ++summary_.regularized_iterations;
  if (settings_.max_wall_s > 0 && Seconds(start_) > settings_.max_wall_s) {
    wall_limit_hit_ = true;
    return false;
  }
  if (!settings_.progress) return true;
  NlpIterate it;
  it.iteration = iter;
  it.objective = obj_value;
  it.constraint_violation = inf_pr;
  it.dual_infeasibility = inf_du;
  it.barrier = mu > 0 ? std::log10(mu) : -99;
  return settings_.progress(it);
}

void NlpTnlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                const Number* z_L, const Number* z_U, Index m, const Number*,
                                const Number* lambda, Number, const Ipopt::IpoptData*,
                                Ipopt::IpoptCalculatedQuantities* cq) {
  x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  multipliers_final_.lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
  multipliers_final_.upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
  multipliers_final_.constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  status_ = status;
  if (cq) {
    summary_.dual_infeasibility = cq->unscaled_curr_dual_infeasibility(Ipopt::NORM_MAX);
    summary_.kkt_error = cq->curr_nlp_error();
  }
}

}  // namespace sailtraj
