#include "sailtraj/solver/internal/backend_status.h"

#include <cholmod.h>
#include <umfpack.h>

#include <cmath>
#include <sstream>

namespace sailtraj {
namespace {

LinearSolverStatus Fail(LinearSolverStatus status, const char* what, const std::string& text,
                        std::string* message) {
  if (message != nullptr) *message = std::string(what) + ": " + text;
  return status;
}

}  // namespace

LinearSolverStatus TranslateUmfpackStatus(int status, const char* what, std::string* message) {
  switch (status) {
    case UMFPACK_OK:
    case UMFPACK_WARNING_determinant_underflow:  // det only; the factors are fine
    case UMFPACK_WARNING_determinant_overflow:
      return LinearSolverStatus::kSuccess;
    case UMFPACK_WARNING_singular_matrix:
      return Fail(LinearSolverStatus::kSingular, what,
                  "UMFPACK_WARNING_singular_matrix (J J^T is singular: J rank deficient)", message);
    case UMFPACK_ERROR_out_of_memory:
      return Fail(LinearSolverStatus::kOutOfMemory, what, "UMFPACK_ERROR_out_of_memory", message);
    case UMFPACK_ERROR_invalid_matrix:
    case UMFPACK_ERROR_n_nonpositive:
    case UMFPACK_ERROR_different_pattern:
    case UMFPACK_ERROR_argument_missing:
    case UMFPACK_ERROR_invalid_Symbolic_object:
    case UMFPACK_ERROR_invalid_Numeric_object:
      return Fail(LinearSolverStatus::kInvalidInput, what,
                  "UMFPACK error " + std::to_string(status), message);
    default:
      return Fail(LinearSolverStatus::kFailure, what, "UMFPACK status " + std::to_string(status),
                  message);
  }
}

LinearSolverStatus TranslateCholmodStatus(int status, const char* what, std::string* message) {
  switch (status) {
    case CHOLMOD_OK:
    case CHOLMOD_DSMALL:  // tiny diagonal: caught by the rcond check, not here
      return LinearSolverStatus::kSuccess;
    case CHOLMOD_NOT_POSDEF:
      return Fail(LinearSolverStatus::kSingular, what,
                  "CHOLMOD_NOT_POSDEF (J J^T not positive definite: J rank deficient)", message);
    case CHOLMOD_OUT_OF_MEMORY:
      return Fail(LinearSolverStatus::kOutOfMemory, what, "CHOLMOD_OUT_OF_MEMORY", message);
    case CHOLMOD_TOO_LARGE:
      return Fail(LinearSolverStatus::kOutOfMemory, what, "CHOLMOD_TOO_LARGE", message);
    case CHOLMOD_INVALID:
      return Fail(LinearSolverStatus::kInvalidInput, what, "CHOLMOD_INVALID", message);
    default:
      return Fail(LinearSolverStatus::kFailure, what, "CHOLMOD status " + std::to_string(status),
                  message);
  }
}

LinearSolverStatus TranslateEigenStatus(Eigen::ComputationInfo info, const char* what,
                                        std::string* message) {
  switch (info) {
    case Eigen::Success:
      return LinearSolverStatus::kSuccess;
    case Eigen::NumericalIssue:
      return Fail(LinearSolverStatus::kSingular, what,
                  "Eigen::NumericalIssue (J J^T not positive definite)", message);
    case Eigen::InvalidInput:
      return Fail(LinearSolverStatus::kInvalidInput, what, "Eigen::InvalidInput", message);
    default:
      return Fail(LinearSolverStatus::kFailure, what, "Eigen::NoConvergence", message);
  }
}

LinearSolverStatus CheckReciprocalCondition(double rcond, double min_rcond, const char* what,
                                            std::string* message) {
  if (std::isfinite(rcond) && rcond >= min_rcond) return LinearSolverStatus::kSuccess;
  std::ostringstream text;
  text << "reciprocal condition estimate " << rcond << " below min_reciprocal_condition "
       << min_rcond;
  return Fail(LinearSolverStatus::kSingular, what, text.str(), message);
}

LinearSolverStatus NullResultStatus(int status, const char* what, std::string* message) {
  const LinearSolverStatus translated = TranslateCholmodStatus(status, what, message);
  return translated == LinearSolverStatus::kSuccess ? LinearSolverStatus::kFailure : translated;
}

}  // namespace sailtraj
