#include "sailtraj/solver/internal/envelope_normal_solver.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sailtraj {
namespace {

// sum_k a[k] b[k], k < n, with four partial sums (the compiler keeps a reduction of doubles in
// order, so one accumulator would wait on each addition).
inline double Dot(const double* a, const double* b, int n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

EnvelopeNormalSolver::EnvelopeNormalSolver(const LinearSolverOptions& options)
    : MinNormSolverBase(options) {}

EnvelopeNormalSolver::~EnvelopeNormalSolver() = default;

LinearSolverStatus EnvelopeNormalSolver::DoAnalyze(std::string* message) {
  rows_ = static_cast<int>(jacobian_.rows());
  const int cols = static_cast<int>(jacobian_.cols());
  const int* outer = jacobian_.outerIndexPtr();
  const int* inner = jacobian_.innerIndexPtr();
  // first(i) = min over the columns c of row i of the first row of column c.
  first_.assign(rows_, rows_);
  bool sorted = true;
  for (int c = 0; c < cols; ++c) {
    if (outer[c] == outer[c + 1]) continue;
    const int top = inner[outer[c]];
    for (int p = outer[c]; p < outer[c + 1]; ++p) {
      if (p > outer[c] && inner[p] <= inner[p - 1]) sorted = false;
      first_[inner[p]] = std::min(first_[inner[p]], top);
    }
  }
  start_.assign(rows_ + 1, 0);
  for (int i = 0; i < rows_; ++i) {
    if (first_[i] > i) first_[i] = i;  // a zero row (Factorize reports it)
    start_[i + 1] = start_[i] + (i - first_[i] + 1);
  }
  // Unsorted columns (not what Eigen's compressed storage gives) go to SPQR too.
  too_wide_ = !sorted || start_[rows_] > static_cast<long>(kMaxMeanWidth) * rows_;
  factor_.clear();
  if (!too_wide_) factor_.assign(start_[rows_], 0.0);
  fallback_.reset();  // its kind of step follows too_wide_
  (void)message;
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus EnvelopeNormalSolver::FallBack(std::string* message) {
  use_fallback_ = true;
  ++stats_.num_fallbacks;
  if (!fallback_) {
    // A wide pattern gets SPQR's default step (from R alone); near rank deficiency the step
    // by Q, since there the semi-normal equations lose cond^2 eps even with QR's R (cond 1e9:
    // no digit left) and applying Q loses cond eps.
    LinearSolverOptions spqr = options_;
    spqr.spqr_semi_normal = too_wide_;
    fallback_ = CreateMinNormLinearSolver(LinearSolverType::kSpqr, spqr);
  }
  return fallback_->Factorize(jacobian_, message);
}

LinearSolverStatus EnvelopeNormalSolver::DoFactorize(std::string* message) {
  use_fallback_ = false;
  if (too_wide_) return FallBack(message);
  const double start = WallTimeSeconds();
  // The envelope of J J^T, column by column of J: every pair of entries (a, b) of a column
  // adds J_ac J_bc to (J J^T)_ab, a <= b (a column's rows are sorted).
  std::fill(factor_.begin(), factor_.end(), 0.0);
  const int cols = static_cast<int>(jacobian_.cols());
  const int* outer = jacobian_.outerIndexPtr();
  const int* inner = jacobian_.innerIndexPtr();
  const double* values = jacobian_.valuePtr();
  double* a = factor_.data();
  for (int c = 0; c < cols; ++c) {
    for (int pb = outer[c]; pb < outer[c + 1]; ++pb) {
      const int rb = inner[pb];
      const double vb = values[pb];
      double* row = a + start_[rb] - first_[rb];  // row[j] = A(rb, j)
      for (int pa = outer[c]; pa <= pb; ++pa) row[inner[pa]] += vb * values[pa];
    }
  }
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  // Row-by-row Cholesky in the envelope: L(i, j) = (A(i, j) - L(i, :) L(j, :)^T) / L(j, j)
  // over the common part of the two rows' envelopes; the fill stays inside the envelope.
  double min_pivot = HUGE_VAL, max_pivot = 0.0;
  for (int i = 0; i < rows_; ++i) {
    const int fi = first_[i];
    double* li = a + start_[i] - fi;  // li[j] = L(i, j), j in [fi, i]
    for (int j = fi; j < i; ++j) {
      const int fj = first_[j];
      const double* lj = a + start_[j] - fj;
      const int k0 = std::max(fi, fj);
      li[j] = (li[j] - Dot(li + k0, lj + k0, j - k0)) / lj[j];
    }
    const double d = li[i] - Dot(li + fi, li + fi, i - fi);
    if (!(d > kMinPivot)) {
      if (!std::isfinite(d)) {
        if (message != nullptr) *message = "envelope Cholesky: non-finite pivot";
        return LinearSolverStatus::kNonFinite;
      }
      return FallBack(message);  // J close to rank deficient
    }
    li[i] = std::sqrt(d);
    min_pivot = std::min(min_pivot, d);
    max_pivot = std::max(max_pivot, d);
  }
  if (min_pivot < options_.min_reciprocal_condition * max_pivot) return FallBack(message);
  return LinearSolverStatus::kSuccess;
}

void EnvelopeNormalSolver::SolveInPlace(Eigen::VectorXd* b) const {
  const double* a = factor_.data();
  double* x = b->data();
  // L w = b, row by row.
  for (int i = 0; i < rows_; ++i) {
    const int fi = first_[i];
    const double* li = a + start_[i] - fi;
    x[i] = (x[i] - Dot(li + fi, x + fi, i - fi)) / li[i];
  }
  // L^T y = w, column by column of L^T (row i of L scatters into the entries before i).
  for (int i = rows_ - 1; i >= 0; --i) {
    const int fi = first_[i];
    const double* li = a + start_[i] - fi;
    x[i] /= li[i];
    const double xi = x[i];
    for (int j = fi; j < i; ++j) x[j] -= li[j] * xi;
  }
}

LinearSolverStatus EnvelopeNormalSolver::DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                                 std::string* message) {
  if (use_fallback_) return fallback_->Solve(f, dx, message);
  // Corrected semi-normal equations: the first solve loses cond(J)^2 eps, the correction
  // from the residual brings it back to cond(J) eps (as for SPQR's step from R alone).
  Eigen::VectorXd y = f;
  SolveInPlace(&y);
  ApplyMinusTranspose(y, dx);
  y = f + jacobian_ * *dx;
  SolveInPlace(&y);
  Eigen::VectorXd correction;
  ApplyMinusTranspose(y, &correction);
  *dx += correction;
  return LinearSolverStatus::kSuccess;
}

}  // namespace sailtraj
