#include "sailtraj/solver/sparse_linear_solver.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "sailtraj/solver/internal/cholmod_normal_solver.h"
#include "sailtraj/solver/internal/dense_solver.h"
#include "sailtraj/solver/internal/envelope_normal_solver.h"
#include "sailtraj/solver/internal/spqr_min_norm_solver.h"
#include "sailtraj/solver/internal/umfpack_normal_solver.h"

namespace sailtraj {
namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

std::string ToString(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kUmfpack:
      return "umfpack";
    case LinearSolverType::kCholmod:
      return "cholmod";
    case LinearSolverType::kSpqr:
      return "spqr";
    case LinearSolverType::kDense:
      return "dense";
    case LinearSolverType::kEnvelope:
      return "envelope";
  }
  return "unknown";
}

bool FromString(std::string_view text, LinearSolverType* type) {
  const std::string lower = Lower(text);
  for (LinearSolverType candidate :
       {LinearSolverType::kUmfpack, LinearSolverType::kCholmod, LinearSolverType::kSpqr,
        LinearSolverType::kDense, LinearSolverType::kEnvelope}) {
    if (lower == ToString(candidate)) {
      *type = candidate;
      return true;
    }
  }
  return false;
}

std::string ToString(LinearSolverStatus status) {
  switch (status) {
    case LinearSolverStatus::kSuccess:
      return "success";
    case LinearSolverStatus::kSingular:
      return "singular";
    case LinearSolverStatus::kNonFinite:
      return "non_finite";
    case LinearSolverStatus::kInvalidInput:
      return "invalid_input";
    case LinearSolverStatus::kOutOfMemory:
      return "out_of_memory";
    case LinearSolverStatus::kFailure:
      return "failure";
  }
  return "unknown";
}

bool FromString(std::string_view text, LinearSolverStatus* status) {
  const std::string lower = Lower(text);
  for (LinearSolverStatus candidate :
       {LinearSolverStatus::kSuccess, LinearSolverStatus::kSingular, LinearSolverStatus::kNonFinite,
        LinearSolverStatus::kInvalidInput, LinearSolverStatus::kOutOfMemory,
        LinearSolverStatus::kFailure}) {
    if (lower == ToString(candidate)) {
      *status = candidate;
      return true;
    }
  }
  return false;
}

bool LinearSolverOptions::Validate(std::string* message) const {
  if (!(min_reciprocal_condition >= 0.0 && min_reciprocal_condition < 1.0)) {
    if (message != nullptr) {
      std::ostringstream text;
      text << "LinearSolverOptions::min_reciprocal_condition must be in [0, "
              "1), got "
           << min_reciprocal_condition;
      *message = text.str();
    }
    return false;
  }
  if (!(refinement_tolerance >= 0.0 && refinement_tolerance < 1.0)) {
    if (message != nullptr) {
      std::ostringstream text;
      text << "LinearSolverOptions::refinement_tolerance must be in [0, 1), got "
           << refinement_tolerance;
      *message = text.str();
    }
    return false;
  }
  return true;
}

std::unique_ptr<MinNormLinearSolver> CreateMinNormLinearSolver(LinearSolverType type,
                                                               const LinearSolverOptions& options) {
  switch (type) {
    case LinearSolverType::kUmfpack:
      return std::make_unique<UmfpackNormalSolver>(options);
    case LinearSolverType::kCholmod:
      return std::make_unique<CholmodNormalSolver>(options);
    case LinearSolverType::kSpqr:
      return std::make_unique<SpqrMinNormSolver>(options);
    case LinearSolverType::kDense:
      return std::make_unique<DenseSolver>(options);
    case LinearSolverType::kEnvelope:
      return std::make_unique<EnvelopeNormalSolver>(options);
  }
  return nullptr;
}

}  // namespace sailtraj
