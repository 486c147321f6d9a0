// Cost of one Gauss-Newton iteration on the transfer-sized collocation problem (paper
// Sec. 5.5: free control, all 8 path constraints, 28 variables per segment, 3 departure and
// 9 arrival point constraints), split into the Jacobian (closed-form defects, and the
// all-complex-step reference), the symbolic analysis, the numeric factorization (with forming J J^T
// reported separately) and the solve, for 50-400 segments and each linear backend.
//
// The guess is a LOSL propagation of the sail problem backward from the L2 vertical Lyapunov
// orbit (REFERENCE.md, vz0 = 0.10), as the paper builds its initial guesses (Sec. 7.1).
// Run:  build/bench/collocation_benchmark --benchmark_repetitions=7 \
//         --benchmark_report_aggregates_only=true --benchmark_out=...json
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/trajectory_guess.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj {
namespace {

struct Problem {
  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd x;
  SparseMatrixd jacobian;
  Eigen::VectorXd residual;
};

const Problem& TransferProblem(int segments) {
  static std::map<int, Problem> cache;
  auto it = cache.find(segments);
  if (it != cache.end()) return it->second;
  SailModel m;
  m.a0 = kDefaultA0;
  State6d xa;
  xa << 1.153069440014226, 0, 0, 0, -0.005976575784901, 0.10;
  auto losl = std::make_shared<LoslSteering>();
  PropagatorOptions po;
  po.rtol = po.atol = 1e-9;
  const double t_arrival = 0.0, t_back = -12.0;  // ~52 days of LOSL backward
  const SailTrajectory g = PropagateSail(m, *losl, t_arrival, xa, t_back,
                                         {{StopEventKind::kEarthAltitudeBelow, 3000.0}}, po);
  const double t_start = g.t.back();
  TranscriptionSpec spec;
  spec.model = m;
  PhaseSpec ph;
  ph.name = "transfer";
  ph.control = ControlMode::kFree;
  for (int i = 0; i <= segments; ++i)
    ph.t.push_back(t_start + (t_arrival - t_start) * i / segments);
  ph.t.back() = t_arrival;
  spec.phases = {ph};
  spec.point_constraints.push_back({{0, 0}, std::make_shared<EarthDistanceConstraint>()});
  spec.point_constraints.push_back(
      {{0, 0}, std::make_shared<InclinationConstraint>(kHeoInclinationDeg * kDegToRad, 0.0)});
  spec.point_constraints.push_back(
      {{0, 0},
       std::make_shared<ArgPerigeeConstraint>(kHeoArgPerigeeDeg * kDegToRad, 0.0,
                                              ArgPerigeeForm::kAtan2)});
  auto state = DenseStateFunction(g);
  auto control = SteeringControlFunction(m, losl, state);
  spec.point_constraints.push_back(
      {{0, -1}, std::make_shared<TargetStateControlConstraint>(xa, control(t_arrival))});
  Problem p;
  p.tr = std::make_unique<Transcription>(spec);
  p.x = p.tr->InitialGuess(state, control);
  p.jacobian = p.tr->JacobianPattern();
  p.tr->EvaluateJacobian(p.x, &p.residual, &p.jacobian);
  return cache.emplace(segments, std::move(p)).first->second;
}

void SetCounters(benchmark::State& state, const Problem& p) {
  state.counters["rows"] = p.tr->NumConstraints();
  state.counters["cols"] = p.tr->NumVariables();
  state.counters["nnz"] = p.jacobian.nonZeros();
}

// The Jacobian as the solver sees it (closed-form defects, D67) or its all-complex-step
// reference.
void RunJacobian(benchmark::State& state, bool complex_step_reference) {
  const Problem& p = TransferProblem(static_cast<int>(state.range(0)));
  SparseMatrixd J = p.jacobian;
  Eigen::VectorXd f;
  for (auto _ : state) {
    if (complex_step_reference)
      p.tr->EvaluateJacobianByComplexStep(p.x, &f, &J);
    else
      p.tr->EvaluateJacobian(p.x, &f, &J);
    benchmark::DoNotOptimize(J.valuePtr());
  }
  SetCounters(state, p);
}

void BM_Jacobian(benchmark::State& state) { RunJacobian(state, false); }
void BM_JacobianComplexStep(benchmark::State& state) { RunJacobian(state, true); }

void BM_Residual(benchmark::State& state) {
  const Problem& p = TransferProblem(static_cast<int>(state.range(0)));
  Eigen::VectorXd f;
  for (auto _ : state) {
    p.tr->EvaluateResidual(p.x, &f);
    benchmark::DoNotOptimize(f.data());
  }
}

LinearSolverType Backend(int64_t k) { return static_cast<LinearSolverType>(k); }

void BM_Symbolic(benchmark::State& state) {
  const Problem& p = TransferProblem(static_cast<int>(state.range(0)));
  std::string msg;
  for (auto _ : state) {
    auto solver = CreateMinNormLinearSolver(Backend(state.range(1)));
    if (solver->Analyze(p.jacobian, &msg) != LinearSolverStatus::kSuccess)
      state.SkipWithError(msg.c_str());
  }
  state.SetLabel(ToString(Backend(state.range(1))));
}

void BM_Numeric(benchmark::State& state) {
  const Problem& p = TransferProblem(static_cast<int>(state.range(0)));
  auto solver = CreateMinNormLinearSolver(Backend(state.range(1)));
  std::string msg;
  solver->Analyze(p.jacobian, &msg);
  const LinearSolverStatistics before = solver->statistics();
  for (auto _ : state) {
    const LinearSolverStatus s = solver->Factorize(p.jacobian, &msg);
    if (s != LinearSolverStatus::kSuccess) {
      state.SkipWithError((ToString(s) + ": " + msg).c_str());
      break;
    }
  }
  const LinearSolverStatistics& after = solver->statistics();
  const double n = std::max(1, after.num_factorizations - before.num_factorizations);
  // Inside Factorize: forming J J^T (or J^T) values, then the backend's numeric phase.
  state.counters["normal_ms"] = 1e3 * (after.time_normal_matrix - before.time_normal_matrix) / n;
  state.counters["numeric_ms"] = 1e3 * (after.time_numeric - before.time_numeric) / n;
  state.SetLabel(ToString(Backend(state.range(1))));
  SetCounters(state, p);
}

void BM_Solve(benchmark::State& state) {
  const Problem& p = TransferProblem(static_cast<int>(state.range(0)));
  auto solver = CreateMinNormLinearSolver(Backend(state.range(1)));
  std::string msg;
  if (solver->Factorize(p.jacobian, &msg) != LinearSolverStatus::kSuccess) {
    state.SkipWithError(msg.c_str());
    return;
  }
  Eigen::VectorXd dx;
  for (auto _ : state) {
    solver->Solve(p.residual, &dx, &msg);
    benchmark::DoNotOptimize(dx.data());
  }
  state.SetLabel(ToString(Backend(state.range(1))));
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {50, 100, 200, 400}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}
void SizesAndBackends(benchmark::internal::Benchmark* b) {
  for (int n : {50, 100, 200, 400})
    for (LinearSolverType t : {LinearSolverType::kUmfpack, LinearSolverType::kCholmod,
                               LinearSolverType::kSpqr, LinearSolverType::kDense}) {
      if (t == LinearSolverType::kDense && n > 100) continue;  // O(m^3): minutes at 400
      b->Args({n, static_cast<int64_t>(t)});
    }
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Jacobian)->Apply(Sizes);
BENCHMARK(BM_JacobianComplexStep)->Apply(Sizes);
BENCHMARK(BM_Residual)->Apply(Sizes);
BENCHMARK(BM_Symbolic)->Apply(SizesAndBackends);
BENCHMARK(BM_Numeric)->Apply(SizesAndBackends);
BENCHMARK(BM_Solve)->Apply(SizesAndBackends);

}  // namespace
}  // namespace sailtraj

BENCHMARK_MAIN();
