// The second spacecraft of the constellation (paper Sec. 7.4): from a converged spacecraft-1
// transfer, mirror it in the Earth-Moon plane, append a phase of length pi / Omega_S along the
// target orbit half a period ahead in which the sail normal turns from [cos a, 0, -sin a] to
// [cos a, 0, sin a] (the mirror image of the orbit's attitude to the attitude itself), and solve
// for a transfer with spacecraft 1's departure state (same launch) arriving half an orbit
// period away from spacecraft 1.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {

// What "the same departure" means for spacecraft 2.
enum class PairDeparture {
  // The HEO point constraints of spacecraft 1's HEO stage (paper Secs. 7.3-7.4): departure at
  // GEO radius on an osculating orbit with spacecraft 1's perigee altitude, inclination and
  // argument of perigee, at spacecraft 1's phi_2,0 (same launch epoch). Apogee and RAAN are
  // free; PairResult reports how far they are from spacecraft 1's.
  kSameHeo,
  // Spacecraft 1's six departure states at the same time (both leave the parking orbit at
  // the same point together).
  kSameState,
};
std::string ToString(PairDeparture departure);  // "same-heo", "same-state"

struct PairOptions {
  int turn_nodes = 50;  // nodes of the appended phase (paper: 50)
  PairDeparture departure = PairDeparture::kSameHeo;
  int departure_steps = 10;  // departure targets: mirrored -> spacecraft 1's, in steps
  TransferOptions transfer;  // path constraints, solver, refinement, altitude back-off
                             // as for spacecraft 1
};

// Outcome (lib/outcome.h): kOk with the solution (message "completed", with a note when the
// refined solve or the altitude back-off did not converge and the solution before it is kept),
// else why not: kInvalidInput (spacecraft 1 is not a two-phase transfer), kNotConverged (the
// departure continuation), kFailed (the target state, the guess, a refinement), kAborted.
struct PairResult : Outcome {
  std::vector<TransferStepRecord> steps;
  Solution solution;  // valid when ok() (3 phases), or when partial
  // Stopped by the caller (kAborted) after a converged departure step: `solution` is that
  // step's (the departure part of the way to spacecraft 1's), a partial result.
  bool partial = false;
  double transfer_days = 0;  // spacecraft 2, departure to the end of the turn phase
  // Osculating departure elements (ECI, spacecraft 1's phi_2,0) of both spacecraft; with
  // kSameHeo they share perigee, inclination and argument of perigee, not apogee or RAAN.
  KeplerElements sc1_departure, sc2_departure;
};

// Mirror image of a state in the Earth-Moon plane: (x, y, -z, vx, vy, -vz). The SSF frame's
// third axis is +z, so an SSF sail normal mirrors as (nx, ny, -nz).
State6d MirrorInEarthMoonPlane(const State6d& x);
Vec3d MirrorControlInEarthMoonPlane(const Vec3d& u);

PairResult DesignPair(const OrbitTable& sso, const Solution& sc1, const PairOptions& options,
                      const TransferProgress& progress = {});

}  // namespace sailtraj
