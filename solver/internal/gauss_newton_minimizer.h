// The iterations of GaussNewtonSolver::Solve, one method per kind of step: iteration zero,
// the termination checks, the chord step (D105), the Jacobian and the minimum-norm step,
// the watchdog's full step (D103), the globalised step (a GlobalizedStep strategy), the
// bookkeeping of a step taken and the watchdog's restart from the initial X (D106).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/internal/gauss_newton_state.h"
#include "sailtraj/solver/internal/globalized_step.h"
#include "sailtraj/solver/nonlinear_system.h"
#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj::internal {

class GaussNewtonMinimizer {
 public:
  // options validated and the problem's dimensions checked; summary holds what Solve filled
  // in before (what was used, the sizes), start the wall time when Solve began.
  GaussNewtonMinimizer(const GaussNewtonOptions& options, const NonlinearSystem& system,
                       MinNormLinearSolver* linear_solver, Eigen::VectorXd* x,
                       GaussNewtonSummary summary, double start);
  GaussNewtonSummary Minimize();

 private:
  // How a step method ended.
  enum class StepStatus {
    kNotTaken,    // no step: the next method of the iteration decides
    kTaken,       // X and F moved (or went back to the watchdog's reference point)
    kRestart,     // the watchdog gives up: back to the initial X
    kTerminated,  // the solve ended (Terminate was called)
  };
  // Which stall rule holds at X_k.
  enum class Stall { kNone, kNoNewBest, kNoProgress };

  // gauss_newton_minimizer.cc
  bool IterationZero();  // false: terminated
  void Iterate();
  bool CheckTermination(double max_abs);  // true: the iteration is over
  Stall StallRule() const;
  std::string StallMessage(Stall stall) const;
  bool ComputeStep();  // J(X_k), DX; false: terminated
  StepStatus GlobalizedStepFromX(IterationRecord* record);
  IterationRecord NewRecord(double max_abs, double step_norm, double linear_residual) const;
  void FinishStep(IterationRecord* record, bool restarted);
  void UpdateBest();
  void Terminate(GaussNewtonTermination termination, const std::string& message);
  void FillLinearStatistics();
  // gauss_newton_chord.cc
  bool ChordStep(double max_abs);  // true: taken and recorded
  // gauss_newton_watchdog.cc
  StepStatus WatchdogStep(IterationRecord* record);
  bool MayRestart() const;
  void RestartFromInitial(IterationRecord* record);
  void KeepBetterOfReference();

  const GaussNewtonOptions& options_;
  const NonlinearSystem& system_;
  MinNormLinearSolver& linear_solver_;
  std::unique_ptr<GlobalizedStep> globalized_step_;
  IterationState state_;
};

}  // namespace sailtraj::internal
