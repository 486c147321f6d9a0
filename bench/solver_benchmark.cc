// Cost of one minimum-norm Gauss-Newton step (paper Eq. 54) per backend on synthetic Jacobians
// with the transcription's block structure (solver/synthetic_jacobian.h, paper density 0.57):
// J J^T formation, symbolic analysis, numeric factorization and solve, timed separately.
// Run: OMP_NUM_THREADS=1 build/bench/solver_benchmark --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true (CPU time is the robust figure on a shared box)
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

#include "sailtraj/solver/internal/normal_matrix.h"
#include "sailtraj/solver/sparse_linear_solver.h"
#include "support/synthetic_jacobian.h"

namespace sailtraj {
namespace {

constexpr double kPaperFill = 0.57;  // 26,959 non-zeros at 50 nodes (paper Sec. 5.5)

SparseMatrixd Jacobian(int segments, unsigned seed) {
  return MakeSyntheticTranscriptionJacobian(segments, kPaperFill, seed);
}

Eigen::VectorXd Rhs(int size) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd f(size);
  for (int i = 0; i < size; ++i) f[i] = u(rng);
  return f;
}

// Same pattern, different values: what each Gauss-Newton iteration presents.
SparseMatrixd Revalued(const SparseMatrixd& j) {
  SparseMatrixd out = j;
  for (int p = 0; p < out.nonZeros(); ++p) out.valuePtr()[p] *= 1.0 + 0.1 * std::sin(p);
  return out;
}

// Numeric part of one Gauss-Newton linear step: Factorize = J J^T values (or J^T for SPQR)
// + numeric factorization, alternating two value sets of one pattern as iterations do. The
// counters split the wall time with the solver's own timers.
void BM_Factorize(benchmark::State& state, LinearSolverType type) {
  const int segments = static_cast<int>(state.range(0));
  const SparseMatrixd j0 = Jacobian(segments, 1);
  const SparseMatrixd j1 = Revalued(j0);
  auto solver = CreateMinNormLinearSolver(type);
  std::string message;
  if (solver->Analyze(j0, &message) != LinearSolverStatus::kSuccess) {
    state.SkipWithError(message.c_str());
    return;
  }
  const LinearSolverStatistics before = solver->statistics();
  int k = 0;
  for (auto _ : state) {
    const SparseMatrixd& j = (k++ % 2 == 0) ? j0 : j1;
    if (solver->Factorize(j, &message) != LinearSolverStatus::kSuccess) {
      state.SkipWithError(message.c_str());
      return;
    }
  }
  const LinearSolverStatistics& after = solver->statistics();
  const double n = static_cast<double>(state.iterations());
  state.counters["normal_wall_ms"] =
      1e3 * (after.time_normal_matrix - before.time_normal_matrix) / n;
  state.counters["numeric_wall_ms"] = 1e3 * (after.time_numeric - before.time_numeric) / n;
  state.counters["rows"] = static_cast<double>(j0.rows());
  state.counters["nnz"] = static_cast<double>(j0.nonZeros());
}

// Solve with a fixed factorization: triangular solves (or Q, R^T for SPQR) and -J^T y.
void BM_Solve(benchmark::State& state, LinearSolverType type) {
  const int segments = static_cast<int>(state.range(0));
  const SparseMatrixd j = Jacobian(segments, 1);
  const Eigen::VectorXd f = Rhs(static_cast<int>(j.rows()));
  auto solver = CreateMinNormLinearSolver(type);
  std::string message;
  if (solver->Factorize(j, &message) != LinearSolverStatus::kSuccess) {
    state.SkipWithError(message.c_str());
    return;
  }
  Eigen::VectorXd dx;
  for (auto _ : state) {
    if (solver->Solve(f, &dx, &message) != LinearSolverStatus::kSuccess) {
      state.SkipWithError(message.c_str());
      return;
    }
    benchmark::DoNotOptimize(dx.data());
  }
}

// Symbolic analysis alone: a fresh solver each iteration (the cache would make it a no-op).
void BM_Symbolic(benchmark::State& state, LinearSolverType type) {
  const int segments = static_cast<int>(state.range(0));
  const SparseMatrixd j = Jacobian(segments, 1);
  std::string message;
  for (auto _ : state) {
    auto solver = CreateMinNormLinearSolver(type);
    if (solver->Analyze(j, &message) != LinearSolverStatus::kSuccess) {
      state.SkipWithError(message.c_str());
      return;
    }
  }
}

// J J^T values by the fixed-pattern map (what the CHOLMOD / UMFPACK backends do per step).
void BM_NormalMatrixMap(benchmark::State& state, NormalMatrixBuilder::Storage storage) {
  const SparseMatrixd j = Jacobian(static_cast<int>(state.range(0)), 1);
  NormalMatrixBuilder builder;
  builder.Analyze(j, storage);
  for (auto _ : state) {
    builder.Compute(j);
    benchmark::DoNotOptimize(builder.values());
  }
  state.counters["normal_nnz"] = builder.nonzeros();
}

// Reference: Eigen's generic sparse product, which the map replaces (REFERENCE.md).
void BM_NormalMatrixEigenProduct(benchmark::State& state) {
  const SparseMatrixd j = Jacobian(static_cast<int>(state.range(0)), 1);
  const SparseMatrixd jt = j.transpose();
  for (auto _ : state) {
    SparseMatrixd a = j * jt;
    benchmark::DoNotOptimize(a.valuePtr());
  }
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int segments : {50, 100, 200, 400}) b->Arg(segments);
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
}

BENCHMARK_CAPTURE(BM_Factorize, umfpack, LinearSolverType::kUmfpack)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Factorize, cholmod, LinearSolverType::kCholmod)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Factorize, spqr, LinearSolverType::kSpqr)->Apply(Sizes);
// Dense LLT is O(m^3): 50 segments only (1312 rows).
BENCHMARK_CAPTURE(BM_Factorize, dense, LinearSolverType::kDense)
    ->Arg(50)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_Solve, umfpack, LinearSolverType::kUmfpack)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Solve, cholmod, LinearSolverType::kCholmod)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Solve, spqr, LinearSolverType::kSpqr)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Symbolic, umfpack, LinearSolverType::kUmfpack)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Symbolic, cholmod, LinearSolverType::kCholmod)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_Symbolic, spqr, LinearSolverType::kSpqr)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_NormalMatrixMap, lower, NormalMatrixBuilder::Storage::kLower)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_NormalMatrixMap, full, NormalMatrixBuilder::Storage::kFull)->Apply(Sizes);
BENCHMARK(BM_NormalMatrixEigenProduct)->Apply(Sizes);

}  // namespace
}  // namespace sailtraj

BENCHMARK_MAIN();
