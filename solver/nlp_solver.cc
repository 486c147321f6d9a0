#include "sailtraj/solver/nlp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace sailtraj {

void LinearObjective::AddTerm(int index, double coefficient) {
  terms_.emplace_back(index, coefficient);
}

bool LinearObjective::Evaluate(const Eigen::VectorXd& x, double* value,
                               Eigen::VectorXd* gradient) const {
  double v = 0;
  if (gradient) gradient->setZero(x.size());
  for (const auto& [index, c] : terms_) {
    if (index < 0 || index >= x.size()) return false;
    v += c * x[index];
    if (gradient) (*gradient)[index] += c;
  }
  *value = v;
  return std::isfinite(v);
}

std::vector<std::vector<int>> LinearObjective::HessianGroups(int) const { return {}; }

std::vector<std::vector<int>> NlpObjective::HessianGroups(int num_variables) const {
  std::vector<int> all(num_variables);
  for (int i = 0; i < num_variables; ++i) all[i] = i;
  return {all};
}

std::string ToString(NlpHessian hessian) {
  return hessian == NlpHessian::kExact ? "exact" : "limited-memory";
}

bool FromString(std::string_view text, NlpHessian* hessian) {
  if (text == "limited-memory") {
    *hessian = NlpHessian::kLimitedMemory;
    return true;
  }
  if (text == "exact") {
    *hessian = NlpHessian::kExact;
    return true;
  }
  return false;
}

std::string NlpOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    std::ostringstream s;
    s << "NlpOptions: " << field << " " << v << " " << rule;
    return s.str();
  };
  if (max_iterations < 0) return bad("max_iterations", max_iterations, "must be >= 0");
  if (!(tolerance > 0)) return bad("tolerance", tolerance, "must be > 0");
  if (!(constraint_tolerance > 0))
    return bad("constraint_tolerance", constraint_tolerance, "must be > 0");
  if (!(dual_tolerance > 0)) return bad("dual_tolerance", dual_tolerance, "must be > 0");
  if (limited_memory_history < 1)
    return bad("limited_memory_history", limited_memory_history, "must be >= 1");
  if (!(max_wall_s >= 0)) return bad("max_wall_s", max_wall_s, "must be >= 0");
  if (!(objective_scale > 0) || !std::isfinite(objective_scale))
    return bad("objective_scale", objective_scale, "must be finite and > 0");
  if (!(max_infeasibility_factor > 0) || !std::isfinite(max_infeasibility_factor))
    return bad("max_infeasibility_factor", max_infeasibility_factor, "must be finite and > 0");
  if (!(initial_barrier > 0) || !std::isfinite(initial_barrier))
    return bad("initial_barrier", initial_barrier, "must be finite and > 0");
  if (print_level < 0 || print_level > 12) return bad("print_level", print_level, "is not 0..12");
  return "";
}

std::string NlpSummary::ToString() const {
  std::ostringstream s;
  s.precision(6);
  s << "NLP (IPOPT): " << (converged ? "converged" : "NOT converged") << " (" << termination
    << ") after " << iterations << " iterations\n"
    << "  objective " << objective << ", constraint violation " << constraint_violation
    << ", dual infeasibility " << dual_infeasibility << ", KKT error " << kkt_error << "\n"
    << "  evaluations: objective " << objective_evaluations << ", constraints "
    << constraint_evaluations << ", Jacobian " << jacobian_evaluations << ", Hessian "
    << hessian_evaluations
    << (hessian_colours ? " (" + std::to_string(hessian_colours) + " gradient differences each)"
                        : std::string())
    << "\n"
    << "  time [s]: total " << total_s << " = objective " << objective_s << " + constraints "
    << constraints_s << " + Hessian " << hessian_s << " + IPOPT " << solver_s;
  return s.str();
}

namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string StatusText(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "optimal point found";
    case Ipopt::MAXITER_EXCEEDED:
      return "iteration limit";
    case Ipopt::CPUTIME_EXCEEDED:
      return "time limit";
    case Ipopt::STOP_AT_TINY_STEP:
      return "tiny step";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "acceptable point only";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "locally infeasible";
    case Ipopt::USER_REQUESTED_STOP:
      return "aborted";
    case Ipopt::DIVERGING_ITERATES:
      return "diverging iterates";
    case Ipopt::RESTORATION_FAILURE:
      return "restoration failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "non-finite values";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "too few degrees of freedom";
    case Ipopt::INTERNAL_ERROR:
      return "IPOPT internal error";
    default:
      return "IPOPT status " + std::to_string(static_cast<int>(status));
  }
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

class Nlp final : public Ipopt::TNLP {
 public:
  Nlp(const NonlinearSystem& system, const NlpObjective& objective, const NlpBounds& bounds,
      const NlpOptions& options, const Eigen::VectorXd& x0, NlpSummary* summary)
      : system_(system),
        objective_(objective),
        bounds_(bounds),
        options_(options),
        x0_(x0),
        summary_(*summary),
        jac_(system.JacobianPattern()),
        n_(system.NumVariables()),
        m_(system.NumConstraints()) {
    if (options.hessian == NlpHessian::kExact)
      hessian_ = std::make_unique<HessianByDifferences>(jac_, objective.HessianGroups(n_), n_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = static_cast<Index>(jac_.nonZeros());
    nnz_h_lag = hessian_ ? hessian_->nnz() : 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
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
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::memcpy(x, x0_.data(), sizeof(double) * n);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const auto t0 = Clock::now();
    ++summary_.objective_evaluations;
    const bool ok =
        objective_.Evaluate(Eigen::Map<const Eigen::VectorXd>(x, n), &obj_value, nullptr);
    summary_.objective_s += Seconds(t0);
    return ok && std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const auto t0 = Clock::now();
    double v;
    Eigen::VectorXd g;
    const bool ok = objective_.Evaluate(Eigen::Map<const Eigen::VectorXd>(x, n), &v, &g);
    summary_.objective_s += Seconds(t0);
    if (!ok || g.size() != n || !g.allFinite()) return false;
    std::memcpy(grad_f, g.data(), sizeof(double) * n);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const auto t0 = Clock::now();
    ++summary_.constraint_evaluations;
    Eigen::VectorXd F(m);
    const bool ok = system_.EvaluateResidual(Eigen::Map<const Eigen::VectorXd>(x, n), &F);
    summary_.constraints_s += Seconds(t0);
    if (!ok) return false;
    std::memcpy(g, F.data(), sizeof(double) * m);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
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
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* iRow, Index* jCol, Number* values) override {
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
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (options_.max_wall_s > 0 && Seconds(start_) > options_.max_wall_s) {
      wall_limit_hit_ = true;
      return false;
    }
    if (!options_.progress) return true;
    NlpIterate it;
    it.iteration = iter;
    it.objective = obj_value;
    it.constraint_violation = inf_pr;
    it.dual_infeasibility = inf_du;
    it.barrier = mu > 0 ? std::log10(mu) : -99;
    return options_.progress(it);
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities* cq) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    status_ = status;
    if (cq) {
      summary_.dual_infeasibility = cq->unscaled_curr_dual_infeasibility(Ipopt::NORM_MAX);
      summary_.kkt_error = cq->curr_nlp_error();
    }
  }

  Eigen::VectorXd x_final_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  bool wall_limit_hit_ = false;
  Clock::time_point start_ = Clock::now();
  int num_colours() const { return hessian_ ? hessian_->num_colours() : 0; }

 private:
  const NonlinearSystem& system_;
  const NlpObjective& objective_;
  const NlpBounds& bounds_;
  const NlpOptions& options_;
  Eigen::VectorXd x0_;
  NlpSummary& summary_;
  SparseMatrixd jac_;
  int n_, m_;
  std::unique_ptr<HessianByDifferences> hessian_;
};

// max violation of lo <= v <= hi (empty bounds: the default lo = hi = def or unbounded).
double Violation(const Eigen::VectorXd& v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                 bool default_equality) {
  double worst = 0;
  for (int i = 0; i < v.size(); ++i) {
    const double l = lo.size() ? lo[i] : (default_equality ? 0.0 : -INFINITY);
    const double u = hi.size() ? hi[i] : (default_equality ? 0.0 : INFINITY);
    worst = std::max({worst, l - v[i], v[i] - u});
  }
  return worst;
}

}  // namespace

NlpSummary SolveNlp(const NonlinearSystem& constraints, const NlpObjective& objective,
                    const NlpBounds& bounds, const NlpOptions& options, Eigen::VectorXd* x) {
  NlpSummary summary;
  const auto start = Clock::now();
  const int n = constraints.NumVariables(), m = constraints.NumConstraints();
  std::string why = options.Validate();
  auto size_error = [&](const char* field, Eigen::Index got, int want) {
    return std::string("NlpBounds: ") + field + " has " + std::to_string(got) + " entries, not " +
           std::to_string(want);
  };
  if (why.empty() && x->size() != n)
    why = "SolveNlp: the start has " + std::to_string(x->size()) + " entries, not " +
          std::to_string(n);
  if (why.empty() && bounds.x_lower.size() && bounds.x_lower.size() != n)
    why = size_error("x_lower", bounds.x_lower.size(), n);
  if (why.empty() && bounds.x_upper.size() && bounds.x_upper.size() != n)
    why = size_error("x_upper", bounds.x_upper.size(), n);
  if (why.empty() && bounds.f_lower.size() && bounds.f_lower.size() != m)
    why = size_error("f_lower", bounds.f_lower.size(), m);
  if (why.empty() && bounds.f_upper.size() && bounds.f_upper.size() != m)
    why = size_error("f_upper", bounds.f_upper.size(), m);
  if (!why.empty()) {
    summary.termination = "invalid input: " + why;
    return summary;
  }

  Ipopt::SmartPtr<Nlp> nlp = new Nlp(constraints, objective, bounds, options, *x, &summary);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opt = app->Options();
  opt->SetIntegerValue("print_level", options.print_level);
  opt->SetStringValue("sb", "yes");
  opt->SetStringValue("hessian_approximation",
                      options.hessian == NlpHessian::kExact ? "exact" : "limited-memory");
  opt->SetIntegerValue("limited_memory_max_history", options.limited_memory_history);
  opt->SetNumericValue("tol", options.tolerance);
  opt->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  opt->SetNumericValue("dual_inf_tol", options.dual_tolerance);
  opt->SetIntegerValue("max_iter", options.max_iterations);
  opt->SetStringValue("mu_strategy", options.adaptive_barrier ? "adaptive" : "monotone");
  opt->SetNumericValue("mu_init", options.initial_barrier);
  opt->SetNumericValue("theta_max_fact", options.max_infeasibility_factor);
  opt->SetNumericValue("obj_scaling_factor", options.objective_scale);
  // The start is feasible (a converged Gauss-Newton point): keep it close to the constraints.
  opt->SetNumericValue("bound_push", 1e-8);
  // IPOPT relaxes every bound by 1e-8 by default; the bounds here are the mission's limits.
  opt->SetNumericValue("bound_relax_factor", 0.0);
  opt->SetNumericValue("bound_frac", 1e-8);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    summary.termination = "IPOPT failed to initialise";
    return summary;
  }
  app->OptimizeTNLP(nlp);
  summary.total_s = Seconds(start);
  summary.solver_s = std::max(
      0.0, summary.total_s - summary.objective_s - summary.constraints_s - summary.hessian_s);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  summary.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  summary.hessian_colours = nlp->num_colours();
  summary.termination = nlp->wall_limit_hit_ ? std::string("time limit") : StatusText(nlp->status_);
  if (nlp->x_final_.size() != n) return summary;
  *x = nlp->x_final_;
  Eigen::VectorXd F(m);
  double phi = NAN;
  const bool evaluated =
      constraints.EvaluateResidual(*x, &F) && objective.Evaluate(*x, &phi, nullptr);
  summary.objective = phi;
  summary.constraint_violation =
      evaluated ? std::max(Violation(F, bounds.f_lower, bounds.f_upper, true),
                           Violation(*x, bounds.x_lower, bounds.x_upper, false))
                : INFINITY;
  summary.converged = evaluated && nlp->status_ == Ipopt::SUCCESS && !nlp->wall_limit_hit_ &&
                      summary.constraint_violation <= options.constraint_tolerance &&
                      summary.dual_infeasibility <= options.dual_tolerance;
  if (nlp->status_ == Ipopt::SUCCESS && !summary.converged)
    summary.termination = "IPOPT's optimum misses the unscaled tolerances";
  return summary;
}

}  // namespace sailtraj
