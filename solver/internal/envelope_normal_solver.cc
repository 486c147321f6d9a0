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

// Dot(a[r], b, n) for R rows a[r] at once, each summed exactly as Dot sums it (the same
// partial sums in the same order, so the same bits): the R sums are independent chains that
// share the loads of b.
template <int R>
inline void DotRows(const double* const* a, const double* b, int n, double* out) {
  double s[R][4] = {};
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    for (int r = 0; r < R; ++r) {
      s[r][0] += a[r][k] * b[k];
      s[r][1] += a[r][k + 1] * b[k + 1];
      s[r][2] += a[r][k + 2] * b[k + 2];
      s[r][3] += a[r][k + 3] * b[k + 3];
    }
  }
  for (; k < n; ++k)
    for (int r = 0; r < R; ++r) s[r][0] += a[r][k] * b[k];
  for (int r = 0; r < R; ++r) out[r] = (s[r][0] + s[r][1]) + (s[r][2] + s[r][3]);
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
  // Groups: runs of consecutive rows with the same first(i) (a segment's defects).
  group_begin_.clear();
  for (int i = 0; i < rows_; ++i)
    if (i == 0 || first_[i] != first_[i - 1]) group_begin_.push_back(i);
  group_begin_.push_back(rows_);
  // Each column's runs of consecutive rows (1.75 a column on the benchmark problems).
  run_begin_.assign(cols + 1, 0);
  runs_.clear();
  for (int c = 0; c < cols; ++c) {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
      if (p == outer[c] || inner[p] != inner[p - 1] + 1) runs_.push_back(p);
    run_begin_[c + 1] = static_cast<int>(runs_.size());
  }
  runs_.push_back(outer[cols]);  // the end of the last run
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
  // adds J_ac J_bc to (J J^T)_ab, a <= b (a column's rows are sorted). The entries a of a run
  // of consecutive rows go to consecutive entries of row b.
  std::fill(factor_.begin(), factor_.end(), 0.0);
  const int cols = static_cast<int>(jacobian_.cols());
  const int* outer = jacobian_.outerIndexPtr();
  const int* inner = jacobian_.innerIndexPtr();
  const double* values = jacobian_.valuePtr();
  double* a = factor_.data();
  for (int c = 0; c < cols; ++c) {
    const int* run = runs_.data() + run_begin_[c];
    const int num_runs = run_begin_[c + 1] - run_begin_[c];
    for (int pb = outer[c]; pb < outer[c + 1]; ++pb) {
      const int rb = inner[pb];
      const double vb = values[pb];
      double* row = a + start_[rb] - first_[rb];  // row[j] = A(rb, j)
      for (int q = 0; q < num_runs && run[q] <= pb; ++q) {
        const int p0 = run[q];
        const int n = std::min(run[q + 1], pb + 1) - p0;  // the run's entries up to pb
        double* dst = row + inner[p0];
        const double* src = values + p0;
        for (int t = 0; t < n; ++t) dst[t] += vb * src[t];
      }
    }
  }
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  // Cholesky in the envelope: L(i, j) = (A(i, j) - L(i, :) L(j, :)^T) / L(j, j) over the
  // common part of the two rows' envelopes; the fill stays inside the envelope. The rows of a
  // group (consecutive rows with the same first(i): a segment's defects) go column by column
  // together: for a column j, L(i, j) of every row i of the group below j needs only rows j
  // and i up to column j - 1, so those entries are independent and computed R at a time.
  // Each entry is the same expression as in a row-by-row order, so the factor is too.
  double min_pivot = HUGE_VAL, max_pivot = 0.0;
  double* rows[kRowBlock];
  double sums[kRowBlock];
  for (size_t g = 0; g + 1 < group_begin_.size(); ++g) {
    const int b0 = group_begin_[g], b1 = group_begin_[g + 1], f = first_[b0];
    for (int j = f; j < b1; ++j) {
      double* lj = a + start_[j] - first_[j];  // lj[k] = L(j, k)
      int i = b0;
      if (j >= b0) {  // row j is in the group: its pivot
        const double d = lj[j] - Dot(lj + f, lj + f, j - f);
        if (!(d > kMinPivot)) {
          if (!std::isfinite(d)) {
            if (message != nullptr) *message = "envelope Cholesky: non-finite pivot";
            return LinearSolverStatus::kNonFinite;
          }
          return FallBack(message);  // J close to rank deficient
        }
        lj[j] = std::sqrt(d);
        min_pivot = std::min(min_pivot, d);
        max_pivot = std::max(max_pivot, d);
        i = j + 1;
      }
      const int k0 = std::max(f, first_[j]);
      const double* bj = lj + k0;
      const double ljj = lj[j];
      for (; i < b1; i += kRowBlock) {
        const int n = std::min(kRowBlock, b1 - i);
        for (int r = 0; r < n; ++r) rows[r] = a + start_[i + r] - f + k0;
        if (n == kRowBlock) {
          DotRows<kRowBlock>(rows, bj, j - k0, sums);
        } else {
          for (int r = 0; r < n; ++r) sums[r] = Dot(rows[r], bj, j - k0);
        }
        for (int r = 0; r < n; ++r) {
          double& lij = rows[r][j - k0];
          lij = (lij - sums[r]) / ljj;
        }
      }
    }
  }
  if (min_pivot < options_.min_reciprocal_condition * max_pivot) return FallBack(message);
  return LinearSolverStatus::kSuccess;
}

void EnvelopeNormalSolver::SolveInPlace(Eigen::VectorXd* b) const {
  const double* a = factor_.data();
  double* x = b->data();
  // L w = b, row by row. (Summing the terms before a row's group for two rows at once, as
  // the factorization does, measured slower: 0.64 against 0.60 ms a step on batch-141.)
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
  if (y.norm() <= options_.refinement_tolerance * f.norm()) return LinearSolverStatus::kSuccess;
  SolveInPlace(&y);
  Eigen::VectorXd correction;
  ApplyMinusTranspose(y, &correction);
  *dx += correction;
  return LinearSolverStatus::kSuccess;
}

}  // namespace sailtraj
