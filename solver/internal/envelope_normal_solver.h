// Minimum-norm step by a Cholesky factorization of J J^T in J's own row order, stored by its
// envelope (variable band): row i of J J^T and of its factor L spans the columns
// [first(i), i], where first(i) is the first row that shares a column of J with row i. A
// collocation Jacobian has its rows in trajectory order, so every row couples only with the
// rows of its own and the neighbouring segments and the envelope is narrow (30-50 entries a
// row): the factorization costs O(rows x width^2) without a fill-reducing ordering, a symbolic
// analysis or a sparse assembly. The step is the one of the corrected semi-normal equations
// (LinearSolverOptions::spqr_semi_normal): y = (J J^T)^-1 f, DX = -J^T y, then once more on
// the residual f + J DX.
// The rows of a group (consecutive rows with the same first(i): the defects of a segment)
// are factorized together, two at a time, column by column; every entry of L is the same
// expression as in a row-by-row factorization, so the factor is the same to the bit (D93).
//
// Cholesky of J J^T squares J's condition number, where SPQR's QR of J^T does not. So when a
// pivot of L falls below a threshold (J close to rank deficient: the continuation's folds),
// or when the envelope is too wide for the band to pay (a dense column of J, such as a free
// time), the step comes from SPQR's QR of J^T instead, for that factorization (by applying Q:
// near rank deficiency the semi-normal equations lose every digit even with QR's R) or for
// that pattern (SPQR's default step from R alone).
// LinearSolverStatistics::num_fallbacks counts the factorizations that fell back.
#pragma once

#include <memory>
#include <vector>

#include "sailtraj/solver/internal/min_norm_solver_base.h"

namespace sailtraj {

class EnvelopeNormalSolver final : public MinNormSolverBase {
 public:
  explicit EnvelopeNormalSolver(const LinearSolverOptions& options);
  ~EnvelopeNormalSolver() override;
  LinearSolverType type() const override { return LinearSolverType::kEnvelope; }

  // Envelope entries per row above which a pattern goes to SPQR whole.
  static constexpr int kMaxMeanWidth = 96;
  // A pivot d_i of L (the squared distance of row i of the equilibrated J from the span of
  // the rows before it) below this is treated as rank deficiency: cond(J) above ~1e7, where
  // the semi-normal equations lose every digit (cond^2 eps > 1), so SPQR takes the step.
  static constexpr double kMinPivot = 1e-14;
  // Rows of a group factorized together (DoFactorize); 2 measured faster than 3 and 4 (D93).
  static constexpr int kRowBlock = 2;

 private:
  LinearSolverStatus DoAnalyze(std::string* message) override;
  LinearSolverStatus DoFactorize(std::string* message) override;
  LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                             std::string* message) override;
  // b <- (L L^T)^-1 b.
  void SolveInPlace(Eigen::VectorXd* b) const;
  LinearSolverStatus FallBack(std::string* message);

  int rows_ = 0;
  std::vector<int> first_;   // first(i): the envelope of row i is [first(i), i]
  std::vector<long> start_;  // row i's entries at factor_[start_[i] .. start_[i] + i - first(i)]
  std::vector<int> group_begin_;  // groups of rows with the same first(i), and rows_ at the end
  std::vector<int> run_begin_;    // column c's runs of consecutive rows: runs_[run_begin_[c]..]
  std::vector<int> runs_;         // a run's first entry of J (the next run's first ends it)
  std::vector<double> factor_;
  bool too_wide_ = false;                          // this pattern always goes to SPQR
  bool use_fallback_ = false;                      // the last Factorize went to SPQR
  std::unique_ptr<MinNormLinearSolver> fallback_;  // SPQR on the equilibrated J
};

}  // namespace sailtraj
