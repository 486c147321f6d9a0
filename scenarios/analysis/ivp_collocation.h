// The collocate scenario: an initial-value problem of the sail CR3BP (paper Eqs. 2-13) solved
// as a collocation problem (12th-order Gauss-Lobatto, Secs. 5.1-5.2) with the initial state
// fixed by point constraints and the sail normal fixed to a steering law, by Gauss-Newton
// (Sec. 5.5), optionally followed by mesh refinements (Sec. 6), each re-solved.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

struct IvpCollocationOptions {
  SailModel model;               // mu, a0, omega_s, theta_s0
  State6d x0 = State6d::Zero();  // initial synodic state [DU, DU/TU]
  double t0 = 0.0;               // initial time [TU]
  double tf = 0.0;               // final time [TU], > t0
  // "off" (ballistic) or "cone-clock:ALPHA_DEG,DELTA_DEG" (fixed SSF normal); LOSL depends on
  // the state and so cannot be a fixed control.
  std::string steering = "off";
  int segments = 40;          // equal segments of the first mesh (>= 1)
  int refine = 0;             // refinement passes (equidistribution, same segment count)
  double guess_rtol = 1e-6;   // DOP853 tolerance of the initial-guess propagation
  GaussNewtonOptions solver;  // every solve uses these
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// Status kOk when every solve converged, kNotConverged when one did not, kFailed when the
// initial-guess propagation failed; message says why not ok (empty when ok); wall_s the time of
// the whole call.
struct IvpCollocationResult : Outcome {
  std::unique_ptr<Transcription> transcription;  // the last mesh
  Eigen::VectorXd X;                             // its solution (last iterate when !ok())
  std::vector<GaussNewtonSummary> solves;        // first solve, then one per refinement
  double max_segment_error = -1;                 // Eq. 56 estimate on the last mesh
  Solution solution;                             // ready to write (summary: totals over the solves)
  State6d FinalState() const;
};

// Throws std::invalid_argument (naming the field and value) on invalid options; numerical
// failures are reported in the result.
IvpCollocationResult CollocateIvp(const IvpCollocationOptions& options);

}  // namespace sailtraj
