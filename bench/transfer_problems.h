// Benchmark problems taken from the transfer design process (paper Secs. 5.5, 7.1-7.3): the
// paper-sized single-phase transfer NLP at a continuation step (transfer-N, N nodes) and the
// first GEO continuation step of batch-study guesses (batch-<id>). Built through the public
// scenario and mesh APIs; every problem is a Transcription with its starting point X0.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj::bench {

// One problem F(X) = 0 and the point every solver starts from.
struct BenchProblem {
  std::string name;         // "transfer-50", "batch-52"
  std::string description;  // what the problem is (one line)
  int nodes = 0;            // mesh nodes over all phases
  int segments = 0;         // mesh segments over all phases
  std::unique_ptr<Transcription> transcription;
  Eigen::VectorXd x0;  // initial guess of the continuation step
  std::string error;   // empty when built; else why no problem exists
  bool ok() const { return error.empty() && transcription != nullptr; }
};

// The design case of the transfer-N family: guess 52 (arrival phase 0.3, window 1, rate limit).
inline constexpr int kReferenceGuessId = 52;
inline constexpr int kGuessesPerWindow = 40;

// The SSO of the design process (GenerateSso with default options, theta_s0 = pi), built once
// per process. Throws std::runtime_error if the construction fails.
const OrbitTable& DefaultSso();

// The reference transfer: DesignTransfer(guess 52, TransferOptions()) and its HEO-stage
// solution. With a non-empty cache_path the solution is read from that file when it exists,
// else computed and written there. Returns false and sets *error when the design does not
// reach the HEO stage.
bool ReferenceTransfer(const std::string& cache_path, Solution* solution, std::string* error);

struct TransferProblemOptions {
  // Outward move of the departure radius for the continuation step, as a fraction of the
  // reference guess's GEO stage (cut-off altitude - GEO altitude); 0.1 = one GEO step.
  double radius_step_fraction = 0.1;
  // The resampled problem at the reference departure values is solved with this first.
  GaussNewtonOptions base_solver = TransferOptions::PaperSolverOptions();
};

// transfer-N: the reference transfer resampled onto ONE free-control sail phase of N - 1
// segments (error-equidistributed, paper Sec. 6), all path constraints, departure at node 0
// (EarthDistanceConstraint, InclinationConstraint, ArgPerigeeConstraint atan2: 3 rows) and
// the arrival TargetStateControlConstraint (9 rows): 28 (N - 1) + 9 variables and
// 26 (N - 1) + 12 constraints (N = 50: the paper's 1381 / 1286). The resampled problem is
// solved at the reference departure values (GEO radius, i, argp), then the departure radius
// is moved outward by radius_step_fraction of the GEO stage; x0 = the base solution.
// cutoff_altitude_km: the reference guess's cut-off altitude (its GEO stage start).
BenchProblem BuildTransferProblem(const Solution& reference, double cutoff_altitude_km, int nodes,
                                  const TransferProblemOptions& options = {});

// batch-<id>: BuildTransferGuess(sso, phase (id mod 40) / 40, window id div 40,
// TransferOptions()) with the departure distance set to the GEO stage's first target
// d0 + (35786 km - d0) / 10 (d0 the cut-off altitude); x0 = the guess's X.
BenchProblem BuildBatchProblem(const OrbitTable& sso, int id);

// Cut-off altitude [km] of a guess (its GEO stage start); NaN when the guess does not exist.
double GuessCutoffAltitudeKm(const OrbitTable& sso, int id);

}  // namespace sailtraj::bench
