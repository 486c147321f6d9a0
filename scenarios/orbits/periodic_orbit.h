// Symmetric periodic orbits of the sail CR3BP (paper Sec. 3.1, dynamics Eqs. 2-13) with a
// fixed SSF steering law, found by multiple shooting over half a period on the symmetry
// (x, y, z, vx, vy, vz, t) -> (x, -y, z, -vx, vy, -vz, -t) and solved by Gauss-Newton.
//
// Formulation (docs/DECISIONS.md, "Symmetric multiple shooting for periodic orbits"): t = 0 at
// the northern lobe tip [x0, 0, z0, 0, vy0, 0]; unknowns are the tip's x0, z0, vy0 (x0, vy0 and
// the period T when the period is free) and the interior shooting nodes on [0, T/2]; the
// constraints are the continuity of the arcs and y = vx = vz = 0 at t = T/2. With the Sun on
// the x-axis at t = 0 (theta_s0 = 0 or pi) and n_y,SSF = 0, an orbit satisfying them is periodic.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "sailtraj/lib/libration_points.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// What orbit is sought.
struct SymmetricOrbitProblem {
  SailModel model;           // mu, a0 [DU/TU^2], omega_s [rad/TU], theta_s0 (0 or pi if a0 > 0)
  double cone = 0.0;         // steering n_SSF = ConeClockToSsf(cone, clock) [rad]
  double clock = 0.0;        // [rad]; sin(cone) sin(clock) must vanish (n_y,SSF = 0)
  double period = 0.0;       // full period T [TU]; the initial guess when free_period is set
  int revolutions = 1;       // revolutions about L2 per period (sets the number of arcs)
  bool free_period = false;  // a0 = 0 only: T is an unknown and the tip height z0 is fixed
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  // With a0 > 0 the period must be a whole number of synodic Sun periods 2 pi / omega_s (else
  // no symmetric orbit).
  bool Validate(std::string* message) const;
};

// How the shooting problem is discretised and solved.
struct ShootingOptions {
  int arcs_per_revolution = 8;  // shooting arcs per revolution; half a period gets
                                // max(2, ceil(arcs_per_revolution * revolutions / 2))
  double tolerance = 1e-11;     // converged when max|F| <= tolerance [DU, DU/TU]
  int max_iterations = 25;      // Gauss-Newton iterations per correction
  PropagatorOptions propagator = [] {
    PropagatorOptions p;
    p.rtol = 1e-13;
    p.atol = 1e-13;
    p.record_steps = false;
    return p;
  }();  // arcs and STMs are integrated with these settings
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// A (candidate or converged) symmetric orbit: shooting nodes on [0, T/2).
struct PeriodicOrbit {
  SymmetricOrbitProblem problem;   // problem.period is the (solved) period T [TU]
  std::vector<double> node_times;  // t_k = k T / (2 N), k = 0..N-1 [TU]
  std::vector<State6d> nodes;      // states at node_times; nodes[0] is the northern tip
  const State6d& tip() const { return nodes.front(); }
};

// Number of arcs on [0, T/2] for a problem.
int HalfPeriodArcs(const SymmetricOrbitProblem& problem, const ShootingOptions& options);

// Steering law of a problem (cone/clock in SSF).
ConeClockSteering ProblemSteering(const SymmetricOrbitProblem& problem);

// The mirror M = diag(1, -1, 1, -1, 1, -1) of the symmetry: x(-t) = M x(t).
State6d MirrorState(const State6d& x);

// Propagates the tip state over [0, T/2] and samples the shooting nodes (initial guess).
// Returns false (with *message) if the propagation fails.
bool OrbitGuessFromTip(const SymmetricOrbitProblem& problem, const State6d& tip,
                       const ShootingOptions& options, PeriodicOrbit* orbit, std::string* message);

// Linear start of a natural (a0 = 0) vertical Lyapunov family at a collinear point: tip
// [x_L, 0, z0, 0, 0, 0] and the free period 2 pi / omega_z, omega_z^2 = (1 - mu)/r1^3 + mu/r2^3
// (the linearised vertical frequency at the point), with `mu` and one revolution.
bool VerticalLyapunovGuess(double mu, CollinearPoint point, double z0,
                           const ShootingOptions& options, PeriodicOrbit* orbit,
                           std::string* message);

// The shooting equations as a NonlinearSystem (solver/gauss_newton.h solves it).
class SymmetricShootingSystem final : public NonlinearSystem {
 public:
  // `guess` fixes the arc count and, when the period is free, the tip height z0.
  SymmetricShootingSystem(const PeriodicOrbit& guess, const ShootingOptions& options);
  int NumVariables() const override { return num_variables_; }
  int NumConstraints() const override { return num_variables_; }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const override;
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                        SparseMatrixd* jacobian) const override;
  // Packing between an orbit and the unknown vector.
  Eigen::VectorXd Pack(const PeriodicOrbit& orbit) const;
  PeriodicOrbit Unpack(const Eigen::VectorXd& x) const;

 private:
  bool Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                Eigen::MatrixXd* dense_jacobian) const;
  SymmetricOrbitProblem problem_;
  ShootingOptions options_;
  int arcs_ = 0;
  double z0_fixed_ = 0.0;
  int num_variables_ = 0;
  SparseMatrixd pattern_;
};

enum class CorrectionStatus { kConverged, kNotConverged, kEvaluationFailed, kInvalidInput };
std::string ToString(CorrectionStatus s);

// The result shape of lib/outcome.h with the correction's own, finer status.
struct CorrectionSummary {
  CorrectionStatus status = CorrectionStatus::kNotConverged;
  std::string message;
  double wall_s = 0.0;           // wall time of the correction [s]
  int iterations = -1;           // Gauss-Newton iterations taken
  double initial_residual = -1;  // max|F| of the guess
  double final_residual = -1;    // max|F| at the returned orbit
  bool ok() const { return status == CorrectionStatus::kConverged; }
  // The same as ok(), for the continuation (orbit_continuation.cc) that calls it by this name.
  bool converged() const { return ok(); }
};

// Corrects *orbit in place (it is left unchanged unless the correction converges).
CorrectionSummary CorrectSymmetricOrbit(const ShootingOptions& options, PeriodicOrbit* orbit);

// Full-period results of a converged orbit. Status kOk, or kFailed when a propagation failed
// (message says which); wall_s the time of the analysis and tabulation.
struct OrbitAnalysis : Outcome {
  Eigen::Matrix<double, 6, 6> monodromy;          // Phi(T, 0)
  std::vector<std::complex<double>> eigenvalues;  // sorted by decreasing modulus
  // Stability indices nu_k = (lambda_k + lambda_{7-k}) / 2, pairing the k-th largest with the
  // k-th smallest eigenvalue (reciprocal pairs of the symplectic monodromy).
  std::vector<double> stability_indices;
  double periodicity_error = -1;  // max|x(T) - x(0)| propagated once round from the tip
  double continuity_error = -1;   // max mismatch between consecutive full-period arcs
  double min_moon_distance = -1;  // closest approach over the period (sampled minima refined
                                  // by golden-section search) [DU]
};
// Tabulates the orbit over [0, T] with `samples` + 1 states (re-starting from the mirrored
// shooting nodes so that every state is accurate) and analyses it. t and x receive the table.
OrbitAnalysis AnalyzeOrbit(const PeriodicOrbit& orbit, const ShootingOptions& options, int samples,
                           std::vector<double>* t, std::vector<State6d>* x);

}  // namespace sailtraj
