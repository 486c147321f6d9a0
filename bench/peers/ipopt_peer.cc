#include "peers/ipopt_peer.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <chrono>
#include <utility>

#include "sailtraj/solver/internal/ipopt_tnlp.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj::peers {

PeerResult SolveWithIpopt(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const IpoptPeerOptions& options) {
  PeerResult result;
  // min 0 s.t. F(X) = 0, X free: the library's adapter with no objective terms and empty
  // bounds; in "zero" mode it declares the exact Hessian H = 0 (no entries), see ipopt_peer.h.
  const LinearObjective zero_objective;
  const NlpBounds free_bounds;
  NlpSummary counts;  // the adapter's evaluation counts; unused here
  TnlpSettings settings;
  settings.hessian = options.hessian == "zero" ? TnlpHessian::kZero : TnlpHessian::kNone;
  settings.max_wall_s = options.max_wall_time_s;
  Ipopt::SmartPtr<NlpTnlp> nlp =
      new NlpTnlp(system, zero_objective, free_bounds, std::move(settings), x0, &counts);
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
  if (InitializeReproducibly(GetRawPtr(app)) != Ipopt::Solve_Succeeded) {
    result.message = "IPOPT failed to initialise";
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  result.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : -1;
  result.message = "IPOPT return status " + std::to_string(static_cast<int>(status));
  result.x = nlp->x_final().size() ? nlp->x_final() : x0;
  Eigen::VectorXd F(system.NumConstraints());
  result.max_constraint = system.EvaluateResidual(result.x, &F) ? F.lpNorm<Eigen::Infinity>() : -1;
  result.success =
      result.max_constraint >= 0 && result.max_constraint <= options.constraint_tolerance;
  return result;
}

}  // namespace sailtraj::peers
