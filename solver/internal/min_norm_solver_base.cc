#include "sailtraj/solver/internal/min_norm_solver_base.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sailtraj/solver/internal/normal_matrix.h"

namespace sailtraj {

double WallTimeSeconds() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

LinearSolverStatus MinNormSolverBase::Analyze(const SparseMatrixd& jacobian_pattern,
                                              std::string* message) {
  if (analyzed_ && SamePattern(jacobian_pattern, jacobian_)) return LinearSolverStatus::kSuccess;
  analyzed_ = false;
  factorized_ = false;
  const auto rows = jacobian_pattern.rows();
  const auto cols = jacobian_pattern.cols();
  if (rows <= 0 || rows > cols) {
    if (message != nullptr) {
      *message = ToString(type()) + ": the minimum-norm step needs 0 < rows <= columns, got " +
                 std::to_string(rows) + " x " + std::to_string(cols);
    }
    return LinearSolverStatus::kInvalidInput;
  }
  if (!jacobian_pattern.isCompressed()) {
    if (message != nullptr) *message = ToString(type()) + ": Jacobian must be compressed";
    return LinearSolverStatus::kInvalidInput;
  }
  const double start = WallTimeSeconds();
  jacobian_ = jacobian_pattern;
  const LinearSolverStatus status = DoAnalyze(message);
  stats_.time_symbolic += WallTimeSeconds() - start;
  ++stats_.num_analyses;
  analyzed_ = status == LinearSolverStatus::kSuccess;
  return status;
}

LinearSolverStatus MinNormSolverBase::Factorize(const SparseMatrixd& jacobian,
                                                std::string* message) {
  factorized_ = false;
  const LinearSolverStatus analysis = Analyze(jacobian, message);
  if (analysis != LinearSolverStatus::kSuccess) return analysis;
  const double* values = jacobian.valuePtr();
  const int nnz = static_cast<int>(jacobian.nonZeros());
  for (int p = 0; p < nnz; ++p) {
    if (!std::isfinite(values[p])) {
      if (message != nullptr) *message = ToString(type()) + ": Jacobian has a non-finite entry";
      return LinearSolverStatus::kNonFinite;
    }
  }
  std::copy(values, values + nnz, jacobian_.valuePtr());
  const int rows = static_cast<int>(jacobian_.rows());
  row_scale_.setOnes(rows);
  if (options_.equilibrate_rows) {
    // D J with D = diag(1 / ||J_i||): the same minimum-norm step for D F (Eq. 54).
    Eigen::VectorXd row_norm2 = Eigen::VectorXd::Zero(rows);
    const int* inner = jacobian_.innerIndexPtr();
    double* scaled = jacobian_.valuePtr();
    for (int p = 0; p < nnz; ++p) row_norm2[inner[p]] += scaled[p] * scaled[p];
    for (int i = 0; i < rows; ++i) {
      if (!(row_norm2[i] > 0.0)) {
        if (message != nullptr) {
          *message = ToString(type()) + ": row " + std::to_string(i) +
                     " of J is zero (that constraint does not depend on X here)";
        }
        return LinearSolverStatus::kSingular;
      }
      row_scale_[i] = 1.0 / std::sqrt(row_norm2[i]);
    }
    for (int p = 0; p < nnz; ++p) scaled[p] *= row_scale_[inner[p]];
  }
  const double start = WallTimeSeconds();
  const double normal_before = stats_.time_normal_matrix;
  const LinearSolverStatus status = DoFactorize(message);
  stats_.time_numeric += (WallTimeSeconds() - start) - (stats_.time_normal_matrix - normal_before);
  ++stats_.num_factorizations;
  factorized_ = status == LinearSolverStatus::kSuccess;
  return status;
}

LinearSolverStatus MinNormSolverBase::Solve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                            std::string* message) {
  if (!factorized_) {
    if (message != nullptr) *message = ToString(type()) + ": Solve without a successful Factorize";
    return LinearSolverStatus::kInvalidInput;
  }
  if (f.size() != jacobian_.rows()) {
    if (message != nullptr) {
      *message = ToString(type()) + ": right-hand side has " + std::to_string(f.size()) +
                 " entries, J has " + std::to_string(jacobian_.rows()) + " rows";
    }
    return LinearSolverStatus::kInvalidInput;
  }
  if (!f.allFinite()) {
    if (message != nullptr) *message = ToString(type()) + ": right-hand side is not finite";
    return LinearSolverStatus::kNonFinite;
  }
  const double start = WallTimeSeconds();
  scaled_f_ = f.cwiseProduct(row_scale_);
  LinearSolverStatus status = DoSolve(scaled_f_, dx, message);
  if (status == LinearSolverStatus::kSuccess && !dx->allFinite()) {
    if (message != nullptr) *message = ToString(type()) + ": step is not finite";
    status = LinearSolverStatus::kNonFinite;
  }
  stats_.time_solve += WallTimeSeconds() - start;
  ++stats_.num_solves;
  return status;
}

void MinNormSolverBase::ApplyMinusTranspose(const Eigen::Ref<const Eigen::VectorXd>& y,
                                            Eigen::VectorXd* dx) const {
  const int cols = static_cast<int>(jacobian_.cols());
  dx->resize(cols);
  const int* outer = jacobian_.outerIndexPtr();
  const int* inner = jacobian_.innerIndexPtr();
  const double* values = jacobian_.valuePtr();
  for (int c = 0; c < cols; ++c) {
    double sum = 0.0;
    for (int p = outer[c]; p < outer[c + 1]; ++p) sum += values[p] * y[inner[p]];
    (*dx)[c] = -sum;
  }
}

}  // namespace sailtraj
