#include "transfer_problems.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/scenarios/orbits/sso.h"
#include "sailtraj/scenarios/transfer/initial_guess.h"

namespace sailtraj::bench {
namespace {

double GuessPhase(int id) {
  return static_cast<double>(id % kGuessesPerWindow) / kGuessesPerWindow;
}
int GuessWindow(int id) { return id / kGuessesPerWindow; }

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c);
  return buf;
}

}  // namespace

const OrbitTable& DefaultSso() {
  static const OrbitTable table = [] {
    const SsoResult r = GenerateSso(SsoOptions());
    if (!r.ok()) throw std::runtime_error("SSO construction failed: " + r.message);
    return r.table;
  }();
  return table;
}

double GuessCutoffAltitudeKm(const OrbitTable& sso, int id) {
  const TransferGuess g =
      BuildTransferGuess(sso, GuessPhase(id), GuessWindow(id), TransferOptions());
  return g.ok() ? g.cutoff_distance_km - kEarthRadiusKm : std::nan("");
}

bool ReferenceTransfer(const std::string& cache_path, Solution* solution, std::string* error) {
  if (!cache_path.empty() && std::filesystem::exists(cache_path)) {
    try {
      *solution = ReadSolutionFile(cache_path);
      return true;
    } catch (const std::exception& e) {
      // A stale or damaged cache is recomputed below.
    }
  }
  const int id = kReferenceGuessId;
  // Designed by the paper's method, as before D100, so that transfer-N stays D41's problem.
  TransferOptions paper;
  paper.secant_predictor = false;
  paper.solver = TransferOptions::PaperSolverOptions();
  const TransferResult r = DesignTransfer(DefaultSso(), GuessPhase(id), GuessWindow(id), paper);
  if (!r.heo) {
    *error = "reference transfer (guess " + std::to_string(id) + ") stopped at stage " +
             ToString(r.stage) + ": " + r.message;
    return false;
  }
  *solution = *r.heo;
  if (!cache_path.empty()) {
    const std::string tmp = cache_path + ".tmp";
    std::ofstream out(tmp);
    out << SolutionToText(*solution) << "\n";
    out.close();
    if (out)
      std::filesystem::rename(tmp, cache_path);
    else
      std::filesystem::remove(tmp);
  }
  return true;
}

BenchProblem BuildTransferProblem(const Solution& ref, double cutoff_altitude_km, int nodes,
                                  const TransferProblemOptions& options) {
  BenchProblem p;
  p.name = "transfer-" + std::to_string(nodes);
  if (nodes < 3) {
    p.error = "transfer problem needs at least 3 nodes, got " + std::to_string(nodes);
    return p;
  }
  if (ref.phases.empty()) {
    p.error = "reference transfer has no phases";
    return p;
  }
  try {
    // The reference on its own mesh, without constraints: only used to interpolate it.
    TranscriptionSpec rs;
    rs.model = ref.model;
    int free_phase = -1;
    for (size_t k = 0; k < ref.phases.size(); ++k) {
      const PhaseValues& v = ref.phases[k];
      if (v.control == ControlMode::kFixed)
        throw std::invalid_argument("reference phase '" + v.name + "' has a fixed control law");
      if (v.control == ControlMode::kFree && free_phase < 0) free_phase = static_cast<int>(k);
      PhaseSpec ph;
      ph.name = v.name;
      ph.t = v.t;
      ph.control = v.control;
      ph.path = PathConstraintOptions::None();
      rs.phases.push_back(ph);
    }
    if (free_phase < 0) throw std::invalid_argument("reference transfer has no sail phase");
    const Transcription rt(rs);
    std::vector<PhaseValues> vals = ref.phases;
    for (PhaseValues& v : vals) v.slack.clear();
    const Eigen::VectorXd xr = rt.Pack(vals);
    auto phase_of = [&](double t) {
      for (int k = 0; k + 1 < rt.NumPhases(); ++k)
        if (t <= rt.time(k, rt.NumNodes(k) - 1)) return k;
      return rt.NumPhases() - 1;
    };
    auto state = [&](double t) -> State6d { return rt.InterpolateState(xr, phase_of(t), t); };
    // Before the sail deployment the single free-control phase flies the deployment normal.
    const double t_deploy = rt.time(free_phase, 0);
    auto control = [&](double t) -> Vec3d {
      const int k = phase_of(t);
      if (rt.HasControlVariables(k)) return rt.InterpolateControl(xr, k, t);
      return rt.InterpolateControl(xr, free_phase, t_deploy);
    };

    // One free-control sail phase on the union of the reference's node times.
    TranscriptionSpec s;
    s.model = ref.model;
    PhaseSpec ph;
    ph.name = "sail";
    ph.control = ControlMode::kFree;
    ph.path = PathConstraintOptions();  // all of Eqs. 38-45 with the transfer's bounds
    for (const PhaseValues& v : ref.phases)
      for (double t : v.t)
        if (ph.t.empty() || t > ph.t.back() + 1e-12) ph.t.push_back(t);
    s.phases = {ph};
    const double phi20 = ref.phi20_deg * kDegToRad;
    const KeplerElements e = DepartureElements(ref);
    auto radius = std::make_shared<EarthDistanceConstraint>(KmToDu(kGeoRadiusKm));
    auto incl = std::make_shared<InclinationConstraint>(e.i, phi20);
    auto argp = std::make_shared<ArgPerigeeConstraint>(e.argp, phi20, ArgPerigeeForm::kAtan2);
    const PhaseValues& last = ref.phases.back();
    auto arrival = std::make_shared<TargetStateControlConstraint>(last.x.back(), last.u.back());
    s.point_constraints = {{{0, 0}, radius}, {{0, 0}, incl}, {{0, 0}, argp}, {{0, -1}, arrival}};
    const Transcription fine(s);
    const Eigen::VectorXd x_fine = fine.InitialGuess(state, control);

    // N - 1 segments with the error equidistributed (paper Sec. 6).
    MeshRefinerOptions ro;
    ro.num_segments = nodes - 1;
    ro.max_segments = std::max(nodes - 1, ro.max_segments);
    ro.min_segments_per_phase = 1;
    RefinedMesh rm = RefineMesh(fine, x_fine, ro);
    p.transcription = std::move(rm.transcription);
    Eigen::VectorXd x = std::move(rm.guess);

    // Converged at the reference departure values, then one continuation step.
    GaussNewtonSolver base(options.base_solver);
    const GaussNewtonSummary bs = base.Solve(*p.transcription, &x);
    if (!bs.converged()) {
      p.error = p.name + ": the resampled problem at the reference departure did not converge (" +
                bs.BriefReport() + ")";
      return p;
    }
    const double step_km = options.radius_step_fraction * (cutoff_altitude_km - kGeoAltitudeKm);
    radius->set_distance(KmToDu(kGeoRadiusKm + step_km));
    p.x0 = x;
    p.nodes = nodes;
    p.segments = nodes - 1;
    p.description = Format(
        "guess 52 HEO transfer on one free-control phase of %.0f segments; departure radius "
        "GEO -> GEO + %.1f km (1/10 of the GEO stage), i %.4f deg held",
        nodes - 1, step_km, e.i * kRadToDeg);
  } catch (const std::exception& ex) {
    p.transcription.reset();
    p.error = p.name + ": " + ex.what();
  }
  return p;
}

BenchProblem BuildBatchProblem(const OrbitTable& sso, int id) {
  BenchProblem p;
  p.name = "batch-" + std::to_string(id);
  if (id < 0 || id >= kNumTransferWindows * kGuessesPerWindow) {
    p.error = "batch id must be in 0.." +
              std::to_string(kNumTransferWindows * kGuessesPerWindow - 1) + ", got " +
              std::to_string(id);
    return p;
  }
  try {
    TransferGuess g = BuildTransferGuess(sso, GuessPhase(id), GuessWindow(id), TransferOptions());
    if (!g.ok()) {
      p.error = p.name + ": " + g.message;
      return p;
    }
    const double d0 = g.departure_distance->distance() * kLengthUnitKm - kEarthRadiusKm;
    const double target = d0 + (kGeoAltitudeKm - d0) / TransferOptions().geo_steps;
    g.departure_distance->set_distance(KmToDu(kEarthRadiusKm + target));
    p.transcription = std::make_unique<Transcription>(g.spec);
    p.x0 = std::move(g.X);
    for (int k = 0; k < p.transcription->NumPhases(); ++k) {
      p.segments += p.transcription->NumSegments(k);
      p.nodes += p.transcription->NumNodes(k);
    }
    p.description = Format("guess %.0f (arrival phase %.3f, window %.0f): first GEO step, ", id,
                           GuessPhase(id), GuessWindow(id)) +
                    Format("departure altitude %.0f -> %.0f km", d0, target);
  } catch (const std::exception& ex) {
    p.transcription.reset();
    p.error = p.name + ": " + ex.what();
  }
  return p;
}

}  // namespace sailtraj::bench
