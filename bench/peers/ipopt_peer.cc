#include "peers/ipopt_peer.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cstring>

namespace sailtraj::peers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// min 0  s.t.  F(X) = 0, X free.
class FeasibilityNlp : public Ipopt::TNLP {
 public:
  FeasibilityNlp(const NonlinearSystem& system, const Eigen::VectorXd& x0)
      : system_(system), x0_(x0), jac_(system.JacobianPattern()) {}

  // Exact-Hessian mode with H = 0 (no entries): see ipopt_peer.h.
  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*, Index*,
              Number*) override {
    return true;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = system_.NumVariables();
    m = system_.NumConstraints();
    nnz_jac_g = static_cast<Index>(jac_.nonZeros());
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = -2e19, x_u[i] = 2e19;
    for (Index j = 0; j < m; ++j) g_l[j] = 0.0, g_u[j] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::memcpy(x, x0_.data(), sizeof(double) * n);
    return true;
  }
  bool eval_f(Index, const Number*, bool, Number& obj_value) override {
    obj_value = 0.0;
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* grad_f) override {
    std::fill(grad_f, grad_f + n, 0.0);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::VectorXd F(m);
    if (!system_.EvaluateResidual(Eigen::Map<const Eigen::VectorXd>(x, n), &F)) return false;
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
    Eigen::VectorXd F(m);
    if (!system_.EvaluateJacobian(Eigen::Map<const Eigen::VectorXd>(x, n), &F, &jac_)) return false;
    std::memcpy(values, jac_.valuePtr(), sizeof(double) * jac_.nonZeros());
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    status_ = status;
  }

  Eigen::VectorXd x_final_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;

 private:
  const NonlinearSystem& system_;
  Eigen::VectorXd x0_;
  SparseMatrixd jac_;
};

}  // namespace

PeerResult SolveWithIpopt(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const IpoptPeerOptions& options) {
  PeerResult result;
  Ipopt::SmartPtr<FeasibilityNlp> nlp = new FeasibilityNlp(system, x0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  if (options.hessian != "limited-memory" && options.hessian != "zero") {
    result.message = "unknown IPOPT Hessian mode '" + options.hessian + "'";
    return result;
  }
  app->Options()->SetStringValue("hessian_approximation",
                                 options.hessian == "zero" ? "exact" : "limited-memory");
  app->Options()->SetNumericValue("max_cpu_time", options.max_cpu_time_s);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetNumericValue("tol", 1e-8);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.message = "IPOPT failed to initialise";
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  result.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : -1;
  result.message = "IPOPT return status " + std::to_string(static_cast<int>(status));
  result.x = nlp->x_final_.size() ? nlp->x_final_ : x0;
  Eigen::VectorXd F(system.NumConstraints());
  result.max_constraint = system.EvaluateResidual(result.x, &F) ? F.lpNorm<Eigen::Infinity>() : -1;
  result.success =
      result.max_constraint >= 0 && result.max_constraint <= options.constraint_tolerance;
  return result;
}

}  // namespace sailtraj::peers
