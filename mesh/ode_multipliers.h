// The multipliers of an OdeCollocation optimum moved to another mesh of the same problem, to
// warm-start IPOPT's dual point there (SolveNlp with NlpMultipliers, docs/DECISIONS.md D160).
//
// How each kind scales with the mesh (h_i: segment i's length as a fraction of the span):
//   - defect rows: zeta_d = p'(tau_d) - Delta_t f_d has the units of the state and is
//     Delta_t (x' - f)(t_d), so sum_i,d lambda_id zeta_id is the quadrature of
//     int lambda(t) (x' - f) dt with weights proportional to Delta_t: lambda_id = c_d lambda(t_id),
//     a costate times a constant of the rule, independent of the segment's length. A halved
//     segment's defect multipliers are the costate at its own defect points, not half.
//     Moved: per defect point d and component, linear in sigma through the old segments' values
//     at their point d.
//   - path rows at node j and the bounds of the node's states and controls: a pointwise
//     constraint's multiplier is the density of the continuous multiplier times the node's
//     share of the span, w_j = (h_j-1 + h_j) / 2 (h_0 / 2 and h_N-1 / 2 at the ends). Moved:
//     the density lambda_j / w_j, linear in sigma, times the new node's w.
//   - bounds of the segment-internal states x_i2, x_i3: the same with w = h_i at their points.
//   - boundary conditions and the free times' bounds: one of each on every mesh; copied.
// Interpolation is clamped at the ends (sigma outside the samples takes the nearest value).
#pragma once

#include "sailtraj/mesh/ode_collocation.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

// `from` and `to` must be transcriptions of one problem (the same states, controls, path
// constraints and boundary conditions, and the same free times); throws std::invalid_argument
// naming what differs. Empty multipliers give empty ones.
NlpMultipliers TransferMultipliers(const OdeCollocation& from, const NlpMultipliers& multipliers,
                                   const OdeCollocation& to);

}  // namespace sailtraj
