// The one place where backend status codes (UMFPACK, CHOLMOD/SPQR, Eigen)
// become a LinearSolverStatus with a message naming the backend code.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj {

// status: an UMFPACK return value (UMFPACK_OK, UMFPACK_WARNING_*,
// UMFPACK_ERROR_*). what: the call, e.g. "umfpack_di_numeric". Warnings other
// than singularity are success.
LinearSolverStatus TranslateUmfpackStatus(int status, const char* what, std::string* message);
// status: cholmod_common::status after a CHOLMOD or SuiteSparseQR call.
LinearSolverStatus TranslateCholmodStatus(int status, const char* what, std::string* message);
LinearSolverStatus TranslateEigenStatus(Eigen::ComputationInfo info, const char* what,
                                        std::string* message);
// A CHOLMOD or SuiteSparseQR call that returned no result: its translated status, or
// kFailure when the status says success.
LinearSolverStatus NullResultStatus(int status, const char* what, std::string* message);
// kSingular when rcond is below the threshold or not a number, else kSuccess.
LinearSolverStatus CheckReciprocalCondition(double rcond, double min_rcond, const char* what,
                                            std::string* message);

}  // namespace sailtraj
