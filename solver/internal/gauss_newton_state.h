// The state of one GaussNewtonSolver::Solve between its steps: the iterate, its norms, the
// stall and progress counters, the watchdog's memory, the chord step's reuse of the
// factorization and the Summary being built.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/internal/gauss_newton_common.h"
#include "sailtraj/solver/nonlinear_system.h"
#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj::internal {

// The watchdog (GaussNewtonOptions::watchdog_steps, D103; its restart D106).
struct WatchdogState {
  bool enabled = false;  // watchdog_steps > 0 and the line search on
  // The reference point: the last point reached by a decrease, F there and ||F||_2.
  Eigen::VectorXd x_ref, f_ref;
  double norm_ref = kInf;
  int rising_steps = 0;  // full steps taken since the reference that raised ||F||_2
  // After a return to the reference point the steps are globalised until one of them takes
  // the full step DX (the region where Gauss-Newton's own step decreases ||F||_2).
  bool globalizing = false;
  // It gave up: X went back to the initial X, monotone (the watchdog off) from there on.
  bool abandoned = false;
  Eigen::VectorXd x_start, f_start;  // the initial X and F there, the restart's point
};

struct IterationState {
  Eigen::VectorXd* x = nullptr;  // X_k: the caller's vector, updated in place
  Eigen::VectorXd f;             // F(X_k)
  double norm = 0.0;             // ||F(X_k)||_2
  int iteration = 0;             // k
  bool done = false;             // the solve has terminated (summary complete)

  // Stall rule: the best ||F||_2 (a new best needs a relative decrease) and the steps since.
  double best_norm = 0.0;
  int since_best = 0;
  // The progress rule looks back no further than this step (the watchdog's restart).
  int monotone_from = 0;

  // The step of Eq. 54 at X_k (or the chord step's at an earlier X): J, DX, J DX and
  // ||J DX + F|| / ||F||.
  SparseMatrixd jacobian;
  Eigen::VectorXd f_jacobian;  // F from EvaluateJacobian (unused: F(X_k) is known)
  Eigen::VectorXd dx;
  Eigen::VectorXd jdx;
  double linear_residual = 0.0;
  std::string linear_message;  // the linear solver's last message
  // The next step may reuse the factorization of the last one (a chord step, D105).
  bool chord_ready = false;

  WatchdogState watchdog;

  GaussNewtonSummary summary;
  double start_time = 0.0;               // WallTimeSeconds() when Solve began
  LinearSolverStatistics linear_before;  // the linear solver's statistics before the solve
  double time_step_check = 0.0;          // ||J DX + F|| checks (added to time_solve)
};

}  // namespace sailtraj::internal
