// Solver comparison harness (D41-D43, docs/benchmarks.md): sailtraj's minimum-norm Gauss-Newton
// (paper Sec. 5.5, Eqs. 54-55) with each linear backend against Ceres (Levenberg-Marquardt) and
// IPOPT (feasibility NLP) on the same transfer problems, residual and Jacobian code, starting point
// and tolerance max|F| <= 1e-10; plus the cost floor of one iteration and the scaling of the
// per-iteration time with the mesh size. Writes JSON and a markdown table; progress on stderr.
//
//   solver_comparison [--problems LIST] [--solvers LIST] [--repeats N] [--quick]
//                     [--out-json FILE] [--out-md FILE] [--machine NAME] [--commit TEXT]
//                     [--cache-dir DIR] [--ipopt-max-cpu-s S]
// Exit codes: 0 done (whatever the solvers' outcomes), 1 a problem could not be built or an
// output not written, 2 bad options. docs/benchmarks.md describes problems and fields.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "peers/ceres_peer.h"
#include "peers/ipopt_peer.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/sparse_linear_solver.h"
#include "transfer_problems.h"

namespace sailtraj::bench {
namespace {

using Json = nlohmann::ordered_json;

// The harness's own flag handling (the CLI's helpers belong to the application, not to the
// libraries a harness links): bad flags exit 2, failed runs 1.
constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number in [lo, hi] spelled by the whole of `text` (integral when `integer`).
double FlagValue(const std::string& flag, const std::string& text, double lo, double hi,
                 bool integer = false) {
  size_t used = 0;
  double v = std::numeric_limits<double>::quiet_NaN();
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || !(v >= lo && v <= hi) || (integer && v != std::floor(v))) {
    std::ostringstream os;
    os << flag << ": '" << text << "' must be " << (integer ? "an integer" : "a number") << " in ["
       << lo << ", " << hi << "]";
    throw InputError(os.str());
  }
  return v;
}

// Batch-study guesses of the default run: the first GEO step of ids spread over the four
// windows (docs/benchmarks.md lists why these; most converge for Gauss-Newton).
const std::vector<int> kDefaultBatchIds = {12, 26, 31, 52, 57, 70, 82, 93, 114, 122, 134, 141};
const std::vector<int> kTransferNodes = {50, 100, 200, 400};
const std::vector<std::string> kAllSolvers = {"gn-umfpack",
                                              "gn-cholmod",
                                              "gn-spqr",
                                              "gn-envelope",
                                              "gn-spqr-full-step",
                                              "ceres-sparse-normal-cholesky",
                                              "ceres-lm-identity",
                                              "ceres-dogleg-identity",
                                              "ipopt",
                                              "ipopt-zero-hessian"};
const std::vector<std::string> kKnownSolvers = {"gn-umfpack",
                                                "gn-cholmod",
                                                "gn-spqr",
                                                "gn-envelope",
                                                "gn-spqr-full-step",
                                                "gn-spqr-armijo",
                                                "gn-spqr-dogleg",
                                                "gn-envelope-dogleg",
                                                "gn-envelope-watchdog",
                                                "gn-envelope-dogleg-watchdog",
                                                "gn-envelope-chord",
                                                "gn-envelope-dogleg-chord",
                                                "gn-envelope-watchdog-chord",
                                                "gn-envelope-dogleg-watchdog-chord",
                                                "gn-spqr-apply-q",
                                                "ceres-sparse-normal-cholesky",
                                                "ceres-sparse-normal-cholesky-row-scaled",
                                                "ceres-lm-identity",
                                                "ceres-dogleg-identity",
                                                "ceres-dense-qr",
                                                "ipopt",
                                                "ipopt-lbfgs",
                                                "ipopt-zero-hessian"};
constexpr double kTolerance = 1e-10;  // max|F| for success, every solver (D41)

struct Options {
  std::vector<std::string> problems;
  std::vector<std::string> solvers = kAllSolvers;
  int repeats = 5;               // timed runs per (problem, solver)
  bool quick = false;            // transfer-50 only, 1 run, short peer caps
  std::string out_json, out_md;  // empty: not written
  std::string machine;           // default: hostname
  std::string commit = "unknown";
  std::string cache_dir;         // reference transfer cache (empty: always recompute)
  double ipopt_max_cpu_s = 120;  // IPOPT max_cpu_time [s]
  int ipopt_max_iterations = 3000;
  double ceres_max_s = 120;  // Ceres max_solver_time_in_seconds [s]
  int ceres_max_iterations = 1000;
  double slow_run_s = 30;  // a first run longer than this is not repeated
  int floor_repeats = 21;  // timed calls per floor component
};

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double CpuNow() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Least-squares slope of log(y) against log(x).
double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 2) return std::nan("");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Expands groups and checks names: transfer-<nodes>, batch-<id>, transfer, batch, all.
std::vector<std::string> ParseProblems(const std::string& text) {
  std::vector<std::string> out;
  auto add = [&](const std::string& p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  const std::vector<std::string> items = SplitList(text);
  if (items.empty()) throw InputError("--problems: empty list '" + text + "'");
  for (const std::string& item : items) {
    if (item == "transfer" || item == "all")
      for (int n : kTransferNodes) add("transfer-" + std::to_string(n));
    if (item == "batch" || item == "all")
      for (int id : kDefaultBatchIds) add("batch-" + std::to_string(id));
    if (item == "transfer" || item == "batch" || item == "all") continue;
    const size_t dash = item.rfind('-');
    const std::string kind = dash == std::string::npos ? "" : item.substr(0, dash);
    int value = -1;
    try {
      if (kind == "transfer" || kind == "batch")
        value = static_cast<int>(FlagValue("--problems", item.substr(dash + 1), 0, 1e6, true));
    } catch (const InputError&) {
      value = -1;
    }
    const bool ok = (kind == "transfer" && value >= 3 && value <= 2000) ||
                    (kind == "batch" && value >= 0 && value < 160);
    if (!ok)
      throw InputError("--problems: unknown problem '" + item +
                       "' (expected transfer-<nodes 3..2000>, batch-<id 0..159>, transfer, "
                       "batch or all)");
    add(item);
  }
  return out;
}

std::vector<std::string> ParseSolvers(const std::string& text) {
  std::vector<std::string> out;
  const std::vector<std::string> items = SplitList(text);
  if (items.empty()) throw InputError("--solvers: empty list '" + text + "'");
  for (const std::string& s : items) {
    if (s == "all") {
      for (const std::string& a : kAllSolvers)
        if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
      continue;
    }
    if (s == "ceres-sparse-qr")
      throw InputError(
          "--solvers: 'ceres-sparse-qr' is not available: Ceres 2.1 has no sparse "
          "QR linear solver (SPARSE_QR is only a covariance algorithm there)");
    if (std::find(kKnownSolvers.begin(), kKnownSolvers.end(), s) == kKnownSolvers.end()) {
      std::string known;
      for (const std::string& k : kKnownSolvers) known += (known.empty() ? "" : ", ") + k;
      throw InputError("--solvers: unknown solver '" + s + "' (known: " + known + ", all)");
    }
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

Options ParseOptions(int argc, char** argv) {
  Options o;
  std::optional<std::string> problems, solvers, repeats;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a + ": missing value");
      return argv[++i];
    };
    if (a == "--problems")
      problems = value();
    else if (a == "--solvers")
      solvers = value();
    else if (a == "--repeats")
      repeats = value();
    else if (a == "--quick")
      o.quick = true;
    else if (a == "--out-json")
      o.out_json = value();
    else if (a == "--out-md")
      o.out_md = value();
    else if (a == "--machine")
      o.machine = value();
    else if (a == "--commit")
      o.commit = value();
    else if (a == "--cache-dir")
      o.cache_dir = value();
    else if (a == "--ipopt-max-cpu-s")
      o.ipopt_max_cpu_s = FlagValue(a, value(), 1e-3, 1e5);
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: solver_comparison [--problems LIST] [--solvers LIST] [--repeats N] "
                   "[--quick] [--out-json FILE] [--out-md FILE] [--machine NAME] "
                   "[--commit TEXT] [--cache-dir DIR] [--ipopt-max-cpu-s S]\n"
                   "  problems: transfer-<nodes>, batch-<id>, transfer, batch, all (default)\n"
                   "  solvers: gn-umfpack, gn-cholmod, gn-spqr, gn-envelope, gn-spqr-full-step, "
                   "gn-spqr-armijo, "
                   "gn-spqr-dogleg, gn-envelope-dogleg, gn-spqr-apply-q, "
                   "gn-envelope-watchdog, gn-envelope-dogleg-watchdog, gn-envelope-chord, "
                   "gn-envelope-dogleg-chord, gn-envelope-watchdog-chord, "
                   "gn-envelope-dogleg-watchdog-chord, "
                   "ceres-sparse-normal-cholesky, ceres-lm-identity, ceres-dogleg-identity, "
                   "ceres-dense-qr, ipopt, ipopt-lbfgs, "
                   "ipopt-zero-hessian, all (default)\n";
      std::exit(0);
    } else {
      throw InputError("unknown option '" + a + "'");
    }
  }
  if (o.quick) {
    o.problems = {"transfer-50"};
    o.repeats = 1;
    o.ipopt_max_cpu_s = std::min(o.ipopt_max_cpu_s, 5.0);
    o.ceres_max_s = 5.0;
    o.ceres_max_iterations = 200;
    o.floor_repeats = 3;
  }
  if (problems) o.problems = ParseProblems(*problems);
  if (o.problems.empty()) o.problems = ParseProblems("all");
  if (solvers) o.solvers = ParseSolvers(*solvers);
  if (repeats) o.repeats = static_cast<int>(FlagValue("--repeats", *repeats, 1, 1e6, true));
  if (o.machine.empty()) {
    char host[256] = {0};
    o.machine = gethostname(host, sizeof(host) - 1) == 0 && host[0] ? host : "unknown";
  }
  return o;
}

// One (problem, solver) measurement.
struct Record {
  std::string problem, solver;
  int nodes = 0, segments = 0, variables = 0, constraints = 0, nonzeros = 0;
  bool success = false;
  int iterations = -1;
  int repeats = 0;
  double median_s = -1, min_s = -1, median_cpu_s = -1;
  double max_constraint = -1, distance_from_guess = -1;
  std::string message;
  std::vector<double> times;
  // Gauss-Newton only: medians of the summary's time split [s] and the work counts.
  std::map<std::string, double> split;
  std::map<std::string, int> counts;
  Json iteration_log;
  double PerIteration() const { return iterations > 0 ? median_s / iterations : -1; }
};

struct Outcome {
  bool success = false;
  int iterations = -1;
  double max_constraint = -1;
  std::string message;
  Eigen::VectorXd x;
  std::map<std::string, double> split;
  std::map<std::string, int> counts;
  Json iteration_log;  // Gauss-Newton: per step max|F|, alpha, line-search evaluations
};

bool IsGaussNewton(const std::string& s) { return s.rfind("gn-", 0) == 0; }
// "gn-<backend>[-full-step|-armijo]".
LinearSolverType Backend(const std::string& s) {
  LinearSolverType t = LinearSolverType::kSpqr;
  const size_t end = s.find('-', 3);
  FromString(s.substr(3, end == std::string::npos ? std::string::npos : end - 3), &t);
  return t;
}
bool FullStep(const std::string& s) { return s.find("-full-step") != std::string::npos; }
// Diagnostic variant: the line search of Eq. 55 only when the full step does not decrease
// ||F||_2 (full_step_acceptance 0.9999 instead of 0.5).
bool Armijo(const std::string& s) { return s.find("-armijo") != std::string::npos; }
// Variants of gn-spqr (and gn-envelope): the dogleg trust region (D61) instead of Eq. 55's
// line search, and the step by applying SPQR's Q (the default before D68) instead of from R
// alone.
bool Dogleg(const std::string& s) { return s.find("-dogleg") != std::string::npos; }
bool ApplyQ(const std::string& s) { return s.find("-apply-q") != std::string::npos; }
// The watchdog (GaussNewtonOptions::watchdog_steps) on top of the globalisation: full steps
// that may raise ||F||_2 for a few iterations (D103).
bool Watchdog(const std::string& s) { return s.find("-watchdog") != std::string::npos; }
// Chord steps (GaussNewtonOptions::reuse_factorization_ratio = 0.1): in the quadratic phase
// the next step reuses the last factorization (D105).
bool Chord(const std::string& s) { return s.find("-chord") != std::string::npos; }
bool Variant(const std::string& s) {
  return FullStep(s) || Armijo(s) || Dogleg(s) || ApplyQ(s) || Watchdog(s) || Chord(s);
}

// F scaled row by row with the fixed weights 1 / ||row of J(X0)||_2: the same zero set, but the
// least-squares cost of Ceres no longer weighs the constraints by their units (sailtraj's
// Gauss-Newton equilibrates the rows the same way inside every factorization).
class RowScaledSystem final : public NonlinearSystem {
 public:
  RowScaledSystem(const NonlinearSystem& system, const Eigen::VectorXd& x0)
      : system_(system), w_(Eigen::VectorXd::Ones(system.NumConstraints())) {
    SparseMatrixd J = system.JacobianPattern();
    Eigen::VectorXd f(system.NumConstraints());
    if (!system.EvaluateJacobian(x0, &f, &J)) return;
    Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(J.rows());
    for (int c = 0; c < J.outerSize(); ++c)
      for (SparseMatrixd::InnerIterator it(J, c); it; ++it)
        norm2(it.row()) += it.value() * it.value();
    for (int r = 0; r < J.rows(); ++r)
      if (norm2(r) > 0) w_(r) = 1.0 / std::sqrt(norm2(r));
  }
  int NumVariables() const override { return system_.NumVariables(); }
  int NumConstraints() const override { return system_.NumConstraints(); }
  const SparseMatrixd& JacobianPattern() const override { return system_.JacobianPattern(); }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* f) const override {
    if (!system_.EvaluateResidual(x, f)) return false;
    f->array() *= w_.array();
    return true;
  }
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* f,
                        SparseMatrixd* jac) const override {
    if (!system_.EvaluateJacobian(x, f, jac)) return false;
    f->array() *= w_.array();
    for (int c = 0; c < jac->outerSize(); ++c)
      for (SparseMatrixd::InnerIterator it(*jac, c); it; ++it) it.valueRef() *= w_(it.row());
    return true;
  }

 private:
  const NonlinearSystem& system_;
  Eigen::VectorXd w_;
};

// The IPOPT Hessian mode behind the name "ipopt" (docs/DECISIONS.md: "IPOPT Hessian").
constexpr const char* kIpoptDefaultHessian = "limited-memory";

Outcome RunOnce(const std::string& solver, const Transcription& tr, const Eigen::VectorXd& x0,
                const Options& o) {
  Outcome out;
  if (IsGaussNewton(solver)) {
    GaussNewtonOptions g = TransferOptions::PaperSolverOptions();
    g.linear_solver_type = Backend(solver);
    g.constraint_tolerance = kTolerance;
    // Diagnostic variant: plain Gauss-Newton, alpha = 1 (no line search of Eq. 55).
    if (FullStep(solver)) g.use_line_search = false;
    if (Armijo(solver)) g.full_step_acceptance = 0.9999;
    if (Dogleg(solver)) {
      // The design's default solver (D100): the dogleg with the progress rule.
      const GaussNewtonOptions d = TransferOptions::DefaultSolverOptions();
      g.globalization = d.globalization;
      g.progress_window = d.progress_window;
      g.progress_min_reduction = d.progress_min_reduction;
    }
    if (ApplyQ(solver)) g.linear_solver_options.spqr_semi_normal = false;
    if (Watchdog(solver)) {
      g.watchdog_steps = 3;
      g.watchdog_max_increase = 100.0;
    }
    if (Chord(solver)) g.reuse_factorization_ratio = 0.1;
    GaussNewtonSolver gn(g);
    out.x = x0;
    const GaussNewtonSummary s = gn.Solve(tr, &out.x);
    out.iterations = s.num_iterations;
    out.message = s.BriefReport();
    out.split = {{"jacobian", s.time_jacobian}, {"normal_matrix", s.time_normal_matrix},
                 {"symbolic", s.time_symbolic}, {"numeric", s.time_numeric},
                 {"solve", s.time_solve},       {"line_search", s.time_line_search},
                 {"total", s.time_total}};
    out.counts = {{"jacobian_evaluations", s.num_jacobian_evaluations},
                  {"residual_evaluations", s.num_residual_evaluations},
                  {"numeric_factorizations", s.num_numeric_factorizations},
                  {"small_steps", s.num_small_steps}};
    Json log = Json::object();
    for (const IterationRecord& it : s.iterations) {
      log["max_abs_residual"].push_back(it.max_abs_residual);
      log["alpha"].push_back(it.alpha);
      log["line_search_evaluations"].push_back(it.line_search_evaluations);
    }
    out.iteration_log = log;
  } else {
    peers::PeerResult r;
    if (solver.rfind("ceres-", 0) == 0) {
      peers::CeresPeerOptions c;
      c.linear_solver = solver == "ceres-dense-qr" ? "DENSE_QR" : "SPARSE_NORMAL_CHOLESKY";
      // Ceres' defaults (LM, D = sqrt(diag(J^T J)), Jacobi scaling) keep the names
      // ceres-sparse-normal-cholesky / -row-scaled / ceres-dense-qr; the expert's setting
      // for these wide systems is D = I, with LM or DOGLEG.
      c.identity_metric = solver.find("-identity") != std::string::npos;
      c.strategy = solver == "ceres-dogleg-identity" ? "DOGLEG" : "LEVENBERG_MARQUARDT";
      c.constraint_tolerance = kTolerance;
      c.max_iterations = o.ceres_max_iterations;
      c.max_solver_time_s = o.ceres_max_s;
      if (solver.find("-row-scaled") != std::string::npos) {
        const RowScaledSystem scaled(tr, x0);
        // The scaled system's tolerance is irrelevant: success is judged on F below.
        c.constraint_tolerance = kTolerance * 1e-3;
        r = peers::SolveWithCeres(scaled, x0, c);
      } else {
        r = peers::SolveWithCeres(tr, x0, c);
      }
    } else {
      peers::IpoptPeerOptions p;
      p.constraint_tolerance = kTolerance;
      p.max_iterations = o.ipopt_max_iterations;
      p.max_cpu_time_s = o.ipopt_max_cpu_s;
      p.hessian = solver == "ipopt-lbfgs"          ? "limited-memory"
                  : solver == "ipopt-zero-hessian" ? "zero"
                                                   : kIpoptDefaultHessian;
      r = peers::SolveWithIpopt(tr, x0, p);
    }
    out.iterations = r.iterations;
    out.message = r.message;
    out.x = r.x.size() == x0.size() ? r.x : x0;
  }
  // Success is decided by sailtraj's own max|F| at the returned point, for every solver.
  Eigen::VectorXd f(tr.NumConstraints());
  out.max_constraint = tr.EvaluateResidual(out.x, &f) ? f.lpNorm<Eigen::Infinity>() : -1;
  out.success = out.max_constraint >= 0 && out.max_constraint <= kTolerance;
  return out;
}

Record Measure(const BenchProblem& p, const std::string& solver, const Options& o) {
  Record r;
  r.problem = p.name;
  r.solver = solver;
  r.nodes = p.nodes;
  r.segments = p.segments;
  r.variables = p.transcription->NumVariables();
  r.constraints = p.transcription->NumConstraints();
  r.nonzeros = static_cast<int>(p.transcription->JacobianPattern().nonZeros());
  std::vector<double> cpu;
  std::map<std::string, std::vector<double>> split;
  int planned = o.repeats;
  for (int k = 0; k < planned; ++k) {
    const double t0 = Now(), c0 = CpuNow();
    const Outcome out = RunOnce(solver, *p.transcription, p.x0, o);
    r.times.push_back(Now() - t0);
    cpu.push_back(CpuNow() - c0);
    for (const auto& [key, v] : out.split) split[key].push_back(v);
    if (k == 0) {
      r.success = out.success;
      r.iterations = out.iterations;
      r.max_constraint = out.max_constraint;
      r.distance_from_guess = (out.x - p.x0).norm();
      r.message = out.message;
      r.counts = out.counts;
      r.iteration_log = out.iteration_log;
      // Slow solvers are timed fewer times (the record says how many); a failed solve once:
      // its time is a lower bound, not the cost of a solve.
      if (r.times[0] > o.slow_run_s || !r.success)
        planned = 1;
      else if (r.times[0] > o.slow_run_s / 6)
        planned = std::min(planned, 3);
    } else if (out.success != r.success || out.iterations != r.iterations) {
      r.message += " [run " + std::to_string(k + 1) + " differed: success " +
                   std::to_string(out.success) + ", iterations " + std::to_string(out.iterations) +
                   "]";
    }
  }
  r.repeats = static_cast<int>(r.times.size());
  r.median_s = Median(r.times);
  r.min_s = *std::min_element(r.times.begin(), r.times.end());
  r.median_cpu_s = Median(cpu);
  for (const auto& [key, v] : split) r.split[key] = Median(v);
  return r;
}

// Floor of one Gauss-Newton iteration: one Jacobian evaluation, one numeric factorization
// (with forming J J^T or J^T) and one solve, each timed directly (medians).
struct Floor {
  std::string problem, solver;
  int nodes = 0;
  double jacobian_s = -1, factorize_s = -1, solve_s = -1, residual_s = -1, floor_s = -1;
  double normal_matrix_s = -1, numeric_s = -1;  // the two parts of factorize_s
  std::string error;
};

Floor MeasureFloor(const BenchProblem& p, const std::string& solver, int repeats) {
  Floor f;
  f.problem = p.name;
  f.solver = solver;
  f.nodes = p.nodes;
  const Transcription& tr = *p.transcription;
  GaussNewtonOptions g = TransferOptions::PaperSolverOptions();
  auto ls = CreateMinNormLinearSolver(Backend(solver), g.linear_solver_options);
  SparseMatrixd J = tr.JacobianPattern();
  Eigen::VectorXd F(tr.NumConstraints()), dx;
  std::string msg;
  if (ls->Analyze(J, &msg) != LinearSolverStatus::kSuccess) {
    f.error = "analyze: " + msg;
    return f;
  }
  std::vector<double> tj, tf, ts, tres, tn, tnum;
  for (int k = 0; k < repeats; ++k) {
    const LinearSolverStatistics before = ls->statistics();
    const double t0 = Now();
    tr.EvaluateJacobian(p.x0, &F, &J);
    const double t1 = Now();
    const LinearSolverStatus st = ls->Factorize(J, &msg);
    const double t2 = Now();
    if (st != LinearSolverStatus::kSuccess) {
      f.error = "factorize: " + ToString(st) + " " + msg;
      return f;
    }
    ls->Solve(F, &dx, &msg);
    const double t3 = Now();
    Eigen::VectorXd r(tr.NumConstraints());
    tr.EvaluateResidual(p.x0, &r);
    const double t4 = Now();
    const LinearSolverStatistics& after = ls->statistics();
    tj.push_back(t1 - t0);
    tf.push_back(t2 - t1);
    ts.push_back(t3 - t2);
    tres.push_back(t4 - t3);
    tn.push_back(after.time_normal_matrix - before.time_normal_matrix);
    tnum.push_back(after.time_numeric - before.time_numeric);
  }
  f.jacobian_s = Median(tj);
  f.factorize_s = Median(tf);
  f.solve_s = Median(ts);
  f.residual_s = Median(tres);
  f.normal_matrix_s = Median(tn);
  f.numeric_s = Median(tnum);
  f.floor_s = f.jacobian_s + f.factorize_s + f.solve_s;
  return f;
}

std::string UtcDate() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string FirstLine(const std::string& path, const std::string& key = "") {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (key.empty() || line.rfind(key, 0) == 0) {
      if (!key.empty()) {
        const size_t c = line.find(':');
        return c == std::string::npos ? line : line.substr(c + 2);
      }
      return line;
    }
  return "";
}

Json RecordJson(const Record& r) {
  Json j;
  j["problem"] = r.problem;
  j["nodes"] = r.nodes;
  j["solver"] = r.solver;
  j["success"] = r.success;
  j["iterations"] = r.iterations;
  j["median_s"] = r.median_s;
  j["max_constraint"] = r.max_constraint;
  j["distance_from_guess"] = r.distance_from_guess;
  j["time_per_iteration_s"] = r.PerIteration();
  j["min_s"] = r.min_s;
  j["median_cpu_s"] = r.median_cpu_s;
  j["repeats"] = r.repeats;
  j["times_s"] = r.times;
  j["segments"] = r.segments;
  j["variables"] = r.variables;
  j["constraints"] = r.constraints;
  j["jacobian_nonzeros"] = r.nonzeros;
  j["message"] = r.message;
  if (!r.split.empty()) {
    Json s;
    for (const auto& [k, v] : r.split) s[k] = v;
    j["time_split_s"] = s;
    Json c;
    for (const auto& [k, v] : r.counts) c[k] = v;
    j["counts"] = c;
    j["iteration_log"] = r.iteration_log;
  }
  return j;
}

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

// The markdown report beside the JSON.
std::string Markdown(const Json& doc) {
  std::ostringstream md;
  md << "# Solver comparison on " << doc["machine"].get<std::string>() << "\n\n";
  md << "Date " << doc["date"].get<std::string>() << ", commit " << doc["commit"].get<std::string>()
     << ", " << doc["environment"]["cpu"].get<std::string>() << ", "
     << doc["environment"]["hardware_threads"].get<int>() << " hardware threads, load "
     << doc["environment"]["load_average_at_start"].get<std::string>()
     << " at the start. Wall-clock medians; success = max|F| <= 1e-10 evaluated by sailtraj "
        "at the returned point. Problems and fields: docs/benchmarks.md.\n\n";
  md << "## Runs\n\n| problem | nodes | vars | cons | solver | success | iterations | median [s] "
        "| per iteration [ms] | max abs F | distance from guess | repeats |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Json& r : doc["runs"]) {
    md << "| " << r["problem"].get<std::string>() << " | " << r["nodes"] << " | " << r["variables"]
       << " | " << r["constraints"] << " | " << r["solver"].get<std::string>() << " | "
       << (r["success"].get<bool>() ? "yes" : "**no**") << " | " << r["iterations"] << " | "
       << Fmt("%.4g", r["median_s"]) << " | "
       << (r["time_per_iteration_s"].get<double>() > 0
               ? Fmt("%.3g", 1e3 * r["time_per_iteration_s"].get<double>())
               : "-")
       << " | " << Fmt("%.2e", r["max_constraint"]) << " | "
       << Fmt("%.4g", r["distance_from_guess"]) << " | " << r["repeats"] << " |\n";
  }
  std::map<std::string, std::map<std::string, const Json*>> by;
  std::vector<std::string> order;
  for (const Json& r : doc["runs"]) {
    const std::string p = r["problem"];
    if (!by.count(p)) order.push_back(p);
    by[p][r["solver"].get<std::string>()] = &r;
  }
  // The reference is sailtraj's default backend (gn-envelope, D91) when it ran, else gn-spqr.
  bool have_envelope = false;
  for (const Json& r : doc["runs"]) have_envelope |= r["solver"] == "gn-envelope";
  const std::string ref = have_envelope ? "gn-envelope" : "gn-spqr";
  md << "\n## Speed-up of " << ref << " (peer median / " << ref
     << " median)\n\n"
        "Only where both succeeded; `(fail)` marks a peer that missed the tolerance (its time "
        "is a lower bound of what it would need).\n\n| problem | "
     << ref << " [s] | gn-spqr / " << ref
     << " | gn-umfpack [s] | gn-cholmod [s] | best Ceres (D = I) | best Ceres / " << ref
     << " | Ceres defaults / " << ref << " | ipopt / " << ref
     << " |\n|---|---|---|---|---|---|---|---|---|\n";
  auto cell = [](const Json* r) {
    if (!r) return std::string("-");
    return Fmt("%.4g", (*r)["median_s"]) + ((*r)["success"].get<bool>() ? "" : " (fail)");
  };
  auto quotient = [](const Json* peer, const Json* gn) {
    if (!peer || !gn || !(*gn)["success"].get<bool>()) return -1.0;
    return (*peer)["median_s"].get<double>() / (*gn)["median_s"].get<double>();
  };
  auto ratio = [&](const Json* peer, const Json* gn) {
    if (!peer || !gn) return std::string("-");
    if (!(*gn)["success"].get<bool>()) return std::string("gn failed");
    return Fmt("%.1fx", quotient(peer, gn)) + ((*peer)["success"].get<bool>() ? "" : " (fail)");
  };
  // The best D = I configuration: a successful one before a failed one, then the faster.
  auto best_ceres = [](const std::function<const Json*(const std::string&)>& get) {
    const Json* best = nullptr;
    for (const char* name : {"ceres-lm-identity", "ceres-dogleg-identity"}) {
      const Json* r = get(name);
      if (!r) continue;
      auto key = [](const Json* q) {
        return std::make_pair(!(*q)["success"].get<bool>(), (*q)["median_s"].get<double>());
      };
      if (!best || key(r) < key(best)) best = r;
    }
    return best;
  };
  // Geometric means over the problems where both ran (a failed peer counts with its time).
  double log_ceres = 0, log_ipopt = 0;
  int n_ceres = 0, n_ipopt = 0;
  for (const std::string& p : order) {
    auto& m = by[p];
    auto get = [&](const std::string& s) { return m.count(s) ? m[s] : nullptr; };
    const Json* ceres = get("ceres-sparse-normal-cholesky");
    const Json* best = best_ceres(get);
    const Json* ipopt = get("ipopt") ? get("ipopt") : get("ipopt-lbfgs");
    const Json* gn = get(ref);
    if (quotient(best, gn) > 0) log_ceres += std::log(quotient(best, gn)), ++n_ceres;
    if (quotient(ipopt, gn) > 0) log_ipopt += std::log(quotient(ipopt, gn)), ++n_ipopt;
    md << "| " << p << " | " << cell(gn) << " | " << ratio(get("gn-spqr"), gn) << " | "
       << cell(get("gn-umfpack")) << " | " << cell(get("gn-cholmod")) << " | "
       << (best ? (*best)["solver"].get<std::string>() : std::string("-")) << " | "
       << ratio(best, gn) << " | " << ratio(ceres, gn) << " | " << ratio(ipopt, gn) << " |\n";
  }
  if (n_ceres > 0 || n_ipopt > 0) {
    md << "\nGeometric mean over the problems: best Ceres (D = I) / " << ref << " "
       << (n_ceres > 0 ? Fmt("%.2fx", std::exp(log_ceres / n_ceres)) : std::string("-")) << " ("
       << n_ceres << " problems), ipopt / " << ref << " "
       << (n_ipopt > 0 ? Fmt("%.2fx", std::exp(log_ipopt / n_ipopt)) : std::string("-")) << " ("
       << n_ipopt << " problems).\n";
  }
  // sailtraj's dogleg option (solver.globalization = "dogleg"), the watchdog and the chord
  // variants against the same peers.
  for (const std::string alt :
       {"gn-envelope-dogleg", "gn-envelope-watchdog", "gn-envelope-dogleg-watchdog",
        "gn-envelope-chord", "gn-envelope-dogleg-chord", "gn-envelope-watchdog-chord",
        "gn-envelope-dogleg-watchdog-chord"}) {
    bool have_alt = false;
    for (const Json& r : doc["runs"]) have_alt |= r["solver"] == alt;
    if (!have_alt) continue;
    double lc = 0, li = 0;
    int nc = 0, ni = 0;
    std::string failed;  // problems this variant did not solve (left out of the means)
    md << "\n| problem | " << alt << " [s] | " << alt << " / " << ref << " | best Ceres / " << alt
       << " | ipopt / " << alt << " |\n|---|---|---|---|---|\n";
    for (const std::string& p : order) {
      auto& m = by[p];
      auto get = [&](const std::string& s) { return m.count(s) ? m[s] : nullptr; };
      const Json* best = best_ceres(get);
      const Json* ipopt = get("ipopt") ? get("ipopt") : get("ipopt-lbfgs");
      const Json* gn = get(alt);
      if (gn && !(*gn)["success"].get<bool>()) failed += (failed.empty() ? "" : ", ") + p;
      if (quotient(best, gn) > 0) lc += std::log(quotient(best, gn)), ++nc;
      if (quotient(ipopt, gn) > 0) li += std::log(quotient(ipopt, gn)), ++ni;
      md << "| " << p << " | " << cell(gn) << " | " << ratio(gn, get(ref)) << " | "
         << ratio(best, gn) << " | " << ratio(ipopt, gn) << " |\n";
    }
    md << "\nGeometric mean over the problems: best Ceres (D = I) / " << alt << " "
       << (nc > 0 ? Fmt("%.2fx", std::exp(lc / nc)) : std::string("-")) << " (" << nc
       << " problems), ipopt / " << alt << " "
       << (ni > 0 ? Fmt("%.2fx", std::exp(li / ni)) : std::string("-")) << " (" << ni
       << " problems)"
       << (failed.empty() ? std::string(".")
                          : "; " + alt + " failed on " + failed + ", left out of both means.")
       << "\n";
  }
  if (doc.contains("floor") && !doc["floor"].empty()) {
    md << "\n## Floor of one Gauss-Newton iteration\n\nJacobian + numeric factorization "
          "(incl. J J^T or J^T) + solve, medians of direct calls, against the measured time per "
          "iteration (median solve time / iterations) and the solver's own time split per "
          "iteration.\n\n| problem | solver | jacobian [ms] | factorize [ms] | solve [ms] | "
          "floor [ms] | residual [ms] | per iteration [ms] | per iteration / floor | split per "
          "iteration [ms]: jac / normal / numeric / solve / line search / symbolic |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [solver, per_problem] : doc["floor"].items())
      for (const auto& [problem, f] : per_problem.items()) {
        md << "| " << f["problem"].get<std::string>() << " | " << f["solver"].get<std::string>()
           << " | " << Fmt("%.3g", 1e3 * f["jacobian_s"].get<double>()) << " | "
           << Fmt("%.3g", 1e3 * f["factorize_s"].get<double>()) << " | "
           << Fmt("%.3g", 1e3 * f["solve_s"].get<double>()) << " | "
           << Fmt("%.3g", 1e3 * f["floor_s"].get<double>()) << " | "
           << Fmt("%.3g", 1e3 * f["residual_s"].get<double>()) << " | ";
        if (f.contains("per_iteration_s")) {
          md << Fmt("%.3g", 1e3 * f["per_iteration_s"].get<double>()) << " | "
             << Fmt("%.2f", f["per_iteration_over_floor"].get<double>()) << " | ";
          const Json& s = f["split_per_iteration_s"];
          md << Fmt("%.3g", 1e3 * s["jacobian"].get<double>()) << " / "
             << Fmt("%.3g", 1e3 * s["normal_matrix"].get<double>()) << " / "
             << Fmt("%.3g", 1e3 * s["numeric"].get<double>()) << " / "
             << Fmt("%.3g", 1e3 * s["solve"].get<double>()) << " / "
             << Fmt("%.3g", 1e3 * s["line_search"].get<double>()) << " / "
             << Fmt("%.3g", 1e3 * s["symbolic"].get<double>()) << " |\n";
        } else {
          md << "- | - | - |\n";
        }
      }
  }
  if (doc.contains("scaling") && !doc["scaling"].empty()) {
    md << "\n## Scaling from 50 to 400 nodes (log-log least-squares slope)\n\n| solver | "
          "nodes | per iteration [ms] | slope of per-iteration time | slope of the floor |\n"
          "|---|---|---|---|---|\n";
    for (const auto& [solver, s] : doc["scaling"].items()) {
      std::string nodes, per;
      for (size_t k = 0; k < s["nodes"].size(); ++k) {
        nodes += (k ? ", " : "") + std::to_string(s["nodes"][k].get<int>());
        per += (k ? ", " : "") + Fmt("%.3g", 1e3 * s["per_iteration_s"][k].get<double>());
      }
      md << "| " << solver << " | " << nodes << " | " << per << " | "
         << (s["per_iteration_slope"].is_number()
                 ? Fmt("%.2f", s["per_iteration_slope"].get<double>())
                 : "-")
         << " | "
         << (s["floor_slope"].is_number() ? Fmt("%.2f", s["floor_slope"].get<double>()) : "-")
         << " |\n";
    }
  }
  md << "\nProblems:\n\n";
  for (const Json& p : doc["problems"])
    md << "- `" << p["name"].get<std::string>() << "`: " << p["description"].get<std::string>()
       << (p["error"].get<std::string>().empty()
               ? ""
               : " **not built: " + p["error"].get<std::string>() + "**")
       << "\n";
  return md.str();
}

// Fails with InputError naming the flag when `path` cannot be written.
void CheckWritable(const std::string& flag, const std::string& path) {
  const std::string probe = path + ".probe";
  if (std::filesystem::is_directory(path) || !std::ofstream(probe))
    throw InputError(flag + ": cannot write '" + path + "'");
  std::filesystem::remove(probe);
}

void WriteFile(const std::string& flag, const std::string& path, const std::string& text) {
  try {
    WriteTextFileAtomically(path, text);
  } catch (const std::runtime_error& e) {
    throw InputError(flag + ": " + e.what());
  }
}

int Run(const Options& o) {
  const double t_start = Now();
  // Check the outputs before any work.
  for (const auto& [flag, path] : {std::pair{"--out-json", o.out_json}, {"--out-md", o.out_md}})
    if (!path.empty()) CheckWritable(flag, path);

  Json doc;
  doc["machine"] = o.machine;
  doc["date"] = UtcDate();
  doc["commit"] = o.commit;
  doc["schema"] = "sailtraj.solver_comparison.v1";
  Json env;
  env["cpu"] = FirstLine("/proc/cpuinfo", "model name");
  env["hardware_threads"] = static_cast<int>(std::thread::hardware_concurrency());
  env["load_average_at_start"] = FirstLine("/proc/loadavg");
  env["tolerance"] = kTolerance;
  env["repeats_requested"] = o.repeats;
  env["quick"] = o.quick;
  env["ipopt_hessian"] = kIpoptDefaultHessian;
  env["ipopt_max_cpu_s"] = o.ipopt_max_cpu_s;
  env["ipopt_max_iterations"] = o.ipopt_max_iterations;
  env["ceres_max_s"] = o.ceres_max_s;
  env["ceres_max_iterations"] = o.ceres_max_iterations;
  env["gauss_newton_max_iterations"] = TransferOptions::PaperSolverOptions().max_iterations;
  doc["environment"] = env;

  // Build the problems.
  std::vector<BenchProblem> problems;
  bool need_reference = false;
  for (const std::string& name : o.problems) need_reference |= name.rfind("transfer-", 0) == 0;
  Solution reference;
  double cutoff_km = std::nan("");
  std::string ref_error;
  const OrbitTable& sso = DefaultSso();
  if (need_reference) {
    std::cerr << "reference transfer (guess " << kReferenceGuessId << ")..." << std::endl;
    const std::string cache =
        o.cache_dir.empty()
            ? ""
            : o.cache_dir + "/transfer_" + std::to_string(kReferenceGuessId) + "_heo.json";
    if (ReferenceTransfer(cache, &reference, &ref_error))
      cutoff_km = GuessCutoffAltitudeKm(sso, kReferenceGuessId);
  }
  bool all_built = true;
  Json problems_json = Json::array();
  for (const std::string& name : o.problems) {
    const double t0 = Now();
    BenchProblem p;
    if (name.rfind("transfer-", 0) == 0) {
      const int nodes = std::stoi(name.substr(9));
      if (!ref_error.empty()) {
        p.name = name;
        p.error = ref_error;
      } else {
        p = BuildTransferProblem(reference, cutoff_km, nodes);
      }
    } else {
      p = BuildBatchProblem(sso, std::stoi(name.substr(6)));
    }
    std::cerr << "problem " << name << ": "
              << (p.ok() ? std::to_string(p.transcription->NumVariables()) + " variables, " +
                               std::to_string(p.transcription->NumConstraints()) + " constraints"
                         : "NOT BUILT: " + p.error)
              << " (" << Fmt("%.1f", Now() - t0) << " s)" << std::endl;
    Json pj;
    pj["name"] = name;
    pj["description"] = p.description;
    pj["error"] = p.error;
    pj["nodes"] = p.nodes;
    pj["segments"] = p.segments;
    if (p.ok()) {
      pj["variables"] = p.transcription->NumVariables();
      pj["constraints"] = p.transcription->NumConstraints();
      pj["jacobian_nonzeros"] = p.transcription->JacobianPattern().nonZeros();
      Eigen::VectorXd f(p.transcription->NumConstraints());
      p.transcription->EvaluateResidual(p.x0, &f);
      pj["initial_max_constraint"] = f.lpNorm<Eigen::Infinity>();
    }
    problems_json.push_back(pj);
    all_built &= p.ok();
    problems.push_back(std::move(p));
  }
  doc["problems"] = problems_json;

  // Runs.
  Json runs = Json::array();
  std::vector<Record> records;
  std::map<std::pair<std::string, std::string>, Floor> measured_floors;
  for (const BenchProblem& p : problems) {
    if (!p.ok()) continue;
    for (const std::string& s : o.solvers) {
      const Record r = Measure(p, s, o);
      std::cerr << "  " << p.name << " " << s << ": " << (r.success ? "ok" : "FAILED") << ", "
                << r.iterations << " iterations, median " << Fmt("%.4g", r.median_s) << " s ("
                << r.repeats << " runs), max|F| " << Fmt("%.2e", r.max_constraint) << ", |X-X0| "
                << Fmt("%.4g", r.distance_from_guess) << std::endl;
      runs.push_back(RecordJson(r));
      records.push_back(r);
    }
    // The floor right after the runs it is compared with (the machine's load drifts).
    if (p.name.rfind("transfer-", 0) == 0)
      for (const std::string& s : o.solvers)
        if (IsGaussNewton(s) && !Variant(s))
          measured_floors[{p.name, s}] = MeasureFloor(p, s, o.floor_repeats);
  }
  doc["runs"] = runs;

  // Floor and scaling over the transfer-N family, per Gauss-Newton backend.
  Json floors = Json::object();  // backend -> problem -> entry
  Json scaling = Json::object();
  for (const std::string& s : o.solvers) {
    if (!IsGaussNewton(s) || Variant(s)) continue;
    std::vector<double> nodes, per_it, floor_t;
    for (const BenchProblem& p : problems) {
      if (!measured_floors.count({p.name, s})) continue;
      const Floor& f = measured_floors.at({p.name, s});
      Json fj;
      fj["problem"] = f.problem;
      fj["nodes"] = f.nodes;
      fj["solver"] = s;
      fj["jacobian_s"] = f.jacobian_s;
      fj["factorize_s"] = f.factorize_s;
      fj["normal_matrix_s"] = f.normal_matrix_s;
      fj["numeric_s"] = f.numeric_s;
      fj["solve_s"] = f.solve_s;
      fj["floor_s"] = f.floor_s;
      fj["residual_s"] = f.residual_s;
      fj["error"] = f.error;
      for (const Record& r : records)
        if (r.problem == p.name && r.solver == s && r.iterations > 0) {
          fj["iterations"] = r.iterations;
          fj["per_iteration_s"] = r.PerIteration();
          fj["per_iteration_over_floor"] = f.floor_s > 0 ? r.PerIteration() / f.floor_s : -1;
          Json sp;
          for (const auto& [k, v] : r.split) sp[k] = v / r.iterations;
          fj["split_per_iteration_s"] = sp;
          Json c;
          for (const auto& [k, v] : r.counts) c[k] = v;
          fj["counts"] = c;
          nodes.push_back(p.nodes);
          per_it.push_back(r.PerIteration());
          floor_t.push_back(f.floor_s);
        }
      std::cerr << "  floor " << p.name << " " << s << ": " << Fmt("%.3g", 1e3 * f.floor_s)
                << " ms (jacobian " << Fmt("%.3g", 1e3 * f.jacobian_s) << ", factorize "
                << Fmt("%.3g", 1e3 * f.factorize_s) << ", solve " << Fmt("%.3g", 1e3 * f.solve_s)
                << ")" << std::endl;
      floors[s][p.name] = fj;
    }
    if (!nodes.empty()) {
      Json sj;
      sj["nodes"] = nodes;
      sj["per_iteration_s"] = per_it;
      sj["floor_s"] = floor_t;
      const double a = LogLogSlope(nodes, per_it), b = LogLogSlope(nodes, floor_t);
      sj["per_iteration_slope"] = std::isfinite(a) ? Json(a) : Json(nullptr);
      sj["floor_slope"] = std::isfinite(b) ? Json(b) : Json(nullptr);
      scaling[s] = sj;
    }
  }
  doc["floor"] = floors;
  doc["scaling"] = scaling;
  doc["total_wall_s"] = Now() - t_start;

  if (!o.out_json.empty()) WriteFile("--out-json", o.out_json, doc.dump(2) + "\n");
  if (!o.out_md.empty()) WriteFile("--out-md", o.out_md, Markdown(doc));
  if (o.out_json.empty() && o.out_md.empty()) std::cout << doc.dump(2) << "\n";
  std::cerr << "done in " << Fmt("%.0f", Now() - t_start) << " s" << std::endl;
  return all_built ? kExitOk : kExitFailure;
}

}  // namespace
}  // namespace sailtraj::bench

int main(int argc, char** argv) {
  using namespace sailtraj;
  bench::Options o;
  try {
    o = bench::ParseOptions(argc, argv);
  } catch (const bench::InputError& e) {
    std::cerr << "solver_comparison: " << e.what() << "\n";
    return bench::kExitBadInput;
  }
  try {
    return bench::Run(o);
  } catch (const bench::InputError& e) {
    std::cerr << "solver_comparison: " << e.what() << "\n";
    return bench::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "solver_comparison: " << e.what() << "\n";
    return bench::kExitFailure;
  }
}
