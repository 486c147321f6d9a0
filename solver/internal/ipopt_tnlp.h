// sailtraj's one IPOPT problem adapter (Ipopt::TNLP): a NonlinearSystem F as the constraints
// f_lower <= F(X) <= f_upper with its exact sparse Jacobian, an NlpObjective phi, and bounds on
// X. SolveNlp (solver/nlp_solver.h) runs it with its options; the IPOPT peer of the benchmarks
// (bench/peers/ipopt_peer.cc) with its own. The caller owns the IpoptApplication and its
// options; this class only answers IPOPT's callbacks and records what it saw in an NlpSummary.
#pragma once

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <functional>
#include <memory>

#include "sailtraj/solver/nlp_solver.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// Initialises an IpoptApplication so that the same problem gives the same bits in every run
// and folder (docs/DECISIONS.md D125): MUMPS's fill-reducing ordering fixed to AMF (its
// automatic choice and METIS both gave orderings that change from run to run: `optimize` on
// guess 52 parted at IPOPT's 10th iteration between runs of one binary, three ways in eight
// runs; AMF: the same bits in 10 of 10), and no options file (IPOPT reads ./ipopt.opt by
// default). Call after setting the options, instead of
// app->Initialize().
Ipopt::ApplicationReturnStatus InitializeReproducibly(Ipopt::IpoptApplication* app);

// What the adapter tells IPOPT about the Lagrangian's Hessian. The IpoptApplication's
// hessian_approximation must agree: "limited-memory" with kNone, "exact" with the others.
enum class TnlpHessian {
  kNone,           // no entries and no values: IPOPT approximates it (L-BFGS)
  kZero,           // exact mode with H = 0 (no entries), e.g. a feasibility problem
  kByDifferences,  // finite differences of the Lagrangian's gradient (NlpHessian::kDifferences)
  // The problem's own: NonlinearSystem::EvaluateLagrangianHessian plus NlpObjective::AddHessian
  // (NlpHessian::kExact when both provide them).
  kAnalytic,
};

struct TnlpSettings {
  TnlpHessian hessian = TnlpHessian::kNone;
  double max_wall_s = 0;  // > 0: stop at the first iteration after this many seconds [s]
  // Called after every iteration; returning false stops the solve.
  std::function<bool(const NlpIterate&)> progress;
  // Not null: the dual starting point (sizes checked by the caller); IPOPT asks for it only
  // with warm_start_init_point.
  const NlpMultipliers* initial_multipliers = nullptr;
};

class HessianByDifferences;
class AnalyticHessian;

class NlpTnlp final : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  // The references must outlive the solve; x0 is copied. Evaluation counts and times are
  // added to *summary (its other fields are the caller's).
  NlpTnlp(const NonlinearSystem& system, const NlpObjective& objective, const NlpBounds& bounds,
          TnlpSettings settings, const Eigen::VectorXd& x0, NlpSummary* summary);
  ~NlpTnlp() override;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override;
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override;
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override;
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override;
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override;
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override;
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number d_norm, Number regularization_size,
                             Number alpha_du, Number alpha_pr, Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  // Records the final point and status, and (when IPOPT passes them) the unscaled dual
  // infeasibility and the scaled NLP error into the summary.
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  // After the solve: IPOPT's last point (empty if finalize_solution was not reached), its
  // status, whether max_wall_s stopped it, and the exact Hessian's colours (0 otherwise).
  const Eigen::VectorXd& x_final() const { return x_final_; }
  const NlpMultipliers& multipliers_final() const { return multipliers_final_; }
  Ipopt::SolverReturn status() const { return status_; }
  bool wall_limit_hit() const { return wall_limit_hit_; }
  int num_colours() const;

 private:
  const NonlinearSystem& system_;
  const NlpObjective& objective_;
  const NlpBounds& bounds_;
  TnlpSettings settings_;
  Eigen::VectorXd x0_;
  NlpSummary& summary_;
  SparseMatrixd jac_;
  int n_, m_;
  std::unique_ptr<HessianByDifferences> hessian_;
  std::unique_ptr<AnalyticHessian> analytic_;
  Eigen::VectorXd x_final_;
  NlpMultipliers multipliers_final_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  bool wall_limit_hit_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace sailtraj
