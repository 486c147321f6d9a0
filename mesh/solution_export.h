// Sampling a solution (mesh/solution_io.h) for plotting and export (docs/solution-format.md,
// "Export"): the collocation's own state polynomial of each segment (Eq. 28: the degree-7
// Hermite interpolant through the node and internal states and their slopes) and its control
// (Eq. 31), with Earth and Moon altitudes and the sail's cone, clock and normal, in the
// synodic or the Earth-centred equatorial inertial frame. `sailtraj export` writes the rows as
// CSV; the Python module's Solution.export returns them as arrays.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/solution_io.h"

namespace sailtraj {

enum class ExportFrame {
  kSynodic,  // barycentric synodic axes (x towards the Moon, z along the angular momentum)
  kEci,      // Earth-centred equatorial inertial (lib/frames.h, Eqs. 14-18)
};
std::string ToString(ExportFrame frame);  // "synodic", "eci"
// "synodic", "eci"; false if unknown.
bool FromString(std::string_view text, ExportFrame* frame);

struct ExportOptions {
  ExportFrame frame = ExportFrame::kSynodic;
  // 0: one row per node (a phase-boundary node once); > 0: the times t_0 + k step_tu of the
  // whole solution plus every phase's first and last time [TU].
  double step_tu = 0.0;
  // With step_tu > 0: a uniform time closer than this to a phase's end point is dropped (the
  // end point is written instead) [TU].
  double merge_tu = 1e-9;
  // With step_tu > 0: more rows than this is an error (Validate cannot know the span).
  int max_rows = 10000000;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// One sampled time. Sail-off rows (the phase has no sail deployed, its stored u is zero) have
// NaN cone, clock and normal: there is no normal, not a cone angle of 90 deg.
struct ExportRow {
  double t = 0.0;  // [TU], the solution's clock (the target orbit's)
  int phase = 0;   // the phase whose [t_first, t_last) holds t; the last time: the last phase
  bool sail_on = false;
  bool node = false;                // t is a node time of the phase
  State6d x_syn = State6d::Zero();  // synodic barycentric state [DU, DU/TU]
  Vec3d r_km = Vec3d::Zero();       // position in the frame [km] (ECI: from the Earth's centre)
  Vec3d v_kms = Vec3d::Zero();      // velocity in the frame [km/s] (synodic: rotating-frame)
  double earth_altitude_km = 0.0;   // |r - r_Earth| - 6378.137 km
  double moon_altitude_km = 0.0;    // |r - r_Moon| - 1738 km
  double cone_deg = 0.0;            // acos(n_1) of the SSF normal, [0, 180] [deg]
  double clock_deg = 0.0;           // atan2(n_2, n_3) of the SSF normal, (-180, 180] [deg]
  Vec3d normal = Vec3d::Zero();     // unit sail normal in the frame [-]
};

// The state polynomial of phase `phase` at t [TU] (t is clamped to the phase's segments; the
// stored node state at a node time). Free phases use their semilinear control (Eq. 31) for
// the slopes exactly as the transcription does; fixed phases the same law through their
// stored u_i and udot_i (exact for a law constant in the Sun-sail frame, as `collocate`'s
// cone-clock law).
State6d SolutionStateAt(const Solution& solution, int phase, double t);
// The unit SSF sail normal of phase `phase` at t [TU]: (u_i + (t - t_i) udot_i) / |.| in the
// segment holding t, the stored u_i normalised at a node time; zeros for a sail-off phase.
Vec3d SolutionControlAt(const Solution& solution, int phase, double t);

// The rows of ExportOptions, t strictly increasing. Throws std::invalid_argument naming the
// option on invalid options (or too many rows) and SolutionFormatError on a malformed solution.
std::vector<ExportRow> SampleSolution(const Solution& solution, const ExportOptions& options);

}  // namespace sailtraj
