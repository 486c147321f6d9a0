// Mesh error estimate and refinement by equidistribution (paper Sec. 6, Eqs. 56-62):
// e_i = C dt_i^8 ||x^(8)||, the 8th derivative from differences of the segment polynomials'
// 7th derivatives between neighbouring segments, new nodes where I(t) = int theta8^(1/8) dt
// takes equal steps; states re-interpolated with the old segment polynomials (Eq. 28).
// Phases are refined separately, so phase boundaries (sail deployment) stay nodes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

struct MeshRefinerOptions {
  // > 0: total number of segments of the new mesh over all phases, distributed over the
  // phases in proportion to their integral I(t_end) (at least min_segments_per_phase each).
  // 0: as many segments as the error tolerance needs.
  int num_segments = 0;
  // With num_segments = 0: the predicted equidistributed e_i = C (I / N)^8 <= tolerance.
  double tolerance = 1e-12;
  // Upper bound on the total number of segments (a tolerance that needs more is capped).
  int max_segments = 2000;
  int min_segments_per_phase = 1;
  // theta8^(1/8) below relative_density_floor * max over the phase is raised to it, so
  // that locally polynomial stretches still get segments (longest/shortest <= 1/floor).
  double relative_density_floor = 1e-2;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// Per phase: the 7th-derivative vectors y_i (Eq. 60), ||x^(8)|| (Eqs. 57-59, maximum over
// the six components) and e_i (Eq. 56) of every segment.
struct SegmentErrorEstimate {
  std::vector<State6d> seventh_derivative;  // y_i = d^7 x / dt^7 on segment i
  std::vector<double> theta8;               // ||x^(8)|| estimate on segment i
  std::vector<double> error;                // e_i = C dt_i^8 theta8_i
  double MaxError() const;
};
std::vector<SegmentErrorEstimate> EstimateSegmentErrors(const Transcription& transcription,
                                                        const Eigen::VectorXd& X);

struct RefinedMesh {
  std::unique_ptr<Transcription> transcription;  // same model, blocks, point constraints
  Eigen::VectorXd guess;                         // re-interpolated solution, slacks recomputed
  std::vector<SegmentErrorEstimate> before;      // estimates on the old mesh
  std::vector<int> segments_per_phase;
  double max_error_before = 0.0;
  double predicted_error = 0.0;  // max over phases of C (I_p / N_p)^8
};

// The solution X of `from` re-interpolated onto the mesh of `onto` (the same phases and control
// modes; the node times may differ): states by Eq. 28, controls by Eq. 31 (the last node's
// from that node), control rates by differences, slacks recomputed. A time outside a phase's
// span evaluates the polynomial of its end segment. Throws std::invalid_argument when the
// phases do not correspond.
Eigen::VectorXd ResampleSolution(const Transcription& from, const Eigen::VectorXd& X,
                                 const Transcription& onto);

// Throws std::invalid_argument on invalid options.
RefinedMesh RefineMesh(const Transcription& transcription, const Eigen::VectorXd& X,
                       const MeshRefinerOptions& options = MeshRefinerOptions());

}  // namespace sailtraj
