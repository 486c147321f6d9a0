// The minimum-norm Gauss-Newton step DX = -J^T (J J^T)^{-1} F (paper Eq. 54) behind one
// interface: Analyze (symbolic, cached per Jacobian pattern), Factorize (numeric), Solve.
// Backends: UMFPACK LU of J J^T (the paper's choice), CHOLMOD LLT of J J^T, SPQR QR of J^T, dense.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// Which factorization computes the step.
enum class LinearSolverType {
  kUmfpack,  // UMFPACK LU of J J^T (paper Sec. 5.5); symbolic analysis once per pattern
  kCholmod,  // CHOLMOD supernodal LLT of J J^T; cholmod_analyze once per pattern
  kSpqr,     // SuiteSparseQR of J^T; DX = -Q R^{-T} F (no normal matrix, better conditioned)
  kDense,    // Eigen dense LLT of J J^T; small problems and tests only
  // Cholesky of J J^T in J's row order, stored by its envelope (a collocation Jacobian's rows
  // couple only with neighbouring segments' rows), the step from the corrected semi-normal
  // equations; SPQR where a pivot is too small or the envelope too wide (D91).
  kEnvelope,
};
std::string ToString(LinearSolverType type);
// Parses "umfpack", "cholmod", "spqr", "dense", "envelope" (case-insensitive); false if unknown.
bool FromString(std::string_view text, LinearSolverType* type);

// The one status every backend's codes are translated to (in linear_solver_status.cc).
enum class LinearSolverStatus {
  kSuccess,
  kSingular,      // J J^T singular / not positive definite, or rank(J) < rows, or rcond too small
  kNonFinite,     // NaN/Inf in the input or the solution
  kInvalidInput,  // wrong dimensions, pattern mismatch, rows > columns, call order
  kOutOfMemory,
  kFailure,  // any other backend error (message says which)
};
std::string ToString(LinearSolverStatus status);
bool FromString(std::string_view text, LinearSolverStatus* status);

struct LinearSolverOptions {
  // Factorize reports kSingular when the backend's reciprocal condition estimate of J J^T
  // (UMFPACK Info[UMFPACK_RCOND], cholmod_rcond, Eigen LLT::rcond) is below this. SPQR
  // instead uses its own rank detection (default tolerance) on J^T.
  double min_reciprocal_condition = 1e-15;
  // Scale each row of J (and entry of F) to unit 2-norm before factorizing. The minimum-norm
  // step is invariant under row scaling, so this only improves the conditioning of J J^T and
  // makes the rcond test and SPQR's rank tolerance independent of the constraints' units.
  // A zero row of J is then reported as kSingular naming the row.
  bool equilibrate_rows = true;
  // UMFPACK only: force UMFPACK_STRATEGY_SYMMETRIC (false = UMFPACK_STRATEGY_AUTO).
  bool umfpack_symmetric_strategy = false;
  // SPQR only: the step from R alone, DX = -J^T E R^-1 R^-T E^T F plus one step of iterative
  // refinement (corrected semi-normal equations), instead of applying Q (DX = -Q R^-T E^T F).
  // The default since D68: 0.73x the time of applying Q on the benchmark problems, the same
  // iterations on 15 of 16; false applies Q (the step of sailtraj before D68).
  bool spqr_semi_normal = true;
  // The envelope's and SPQR's semi-normal steps: the refinement step is skipped when the first
  // step already leaves ||J DX + F||_2 <= refinement_tolerance ||F||_2 (rows equilibrated).
  // Each refinement costs two triangular solves and two products with J; a Newton step needs
  // no more than 1e-8 (D105: 23% of the linear-solve time of the study, the same iterations
  // on the benchmark problems). 0: always refine (the step before D105).
  double refinement_tolerance = 1e-8;
  // Returns false and names the field and value in *message when a field is out of range.
  bool Validate(std::string* message) const;
};

// Work counters and wall-clock timings [s] accumulated since construction.
struct LinearSolverStatistics {
  int num_analyses = 0;        // symbolic analyses actually performed (cache misses)
  int num_factorizations = 0;  // numeric factorizations
  int num_solves = 0;
  double time_normal_matrix = 0.0;  // forming J J^T values (or J^T for SPQR) [s]
  double time_symbolic = 0.0;       // pattern of J J^T + backend symbolic analysis [s]
  double time_numeric = 0.0;        // backend numeric factorization [s]
  double time_solve = 0.0;          // triangular solves and the product with J^T [s]
  int num_fallbacks = 0;  // kEnvelope: factorizations that SPQR took over (near rank deficiency)
};

// Minimum-norm solver for an underdetermined (rows <= columns) sparse J of full row rank.
class MinNormLinearSolver {
 public:
  virtual ~MinNormLinearSolver() = default;
  virtual LinearSolverType type() const = 0;

  // Symbolic analysis of J's pattern (values ignored). A no-op when the pattern equals the
  // one analysed last (compared entry by entry), so callers may call it every iteration.
  virtual LinearSolverStatus Analyze(const SparseMatrixd& jacobian_pattern,
                                     std::string* message) = 0;
  // Numeric factorization with J's values. J must have the analysed pattern; if it does
  // not (or Analyze was never called) Factorize analyses it first.
  virtual LinearSolverStatus Factorize(const SparseMatrixd& jacobian, std::string* message) = 0;
  // dx = -J^T (J J^T)^{-1} f (Eq. 54): the minimum-norm solution of J dx = -f, using the
  // last successful Factorize. *dx is resized to J's column count.
  virtual LinearSolverStatus Solve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                   std::string* message) = 0;

  virtual const LinearSolverStatistics& statistics() const = 0;
};

// Never returns null for a valid type; options must Validate().
std::unique_ptr<MinNormLinearSolver> CreateMinNormLinearSolver(
    LinearSolverType type, const LinearSolverOptions& options = LinearSolverOptions());

}  // namespace sailtraj
