// Benchmarks of lib/: one evaluation of the sail-CR3BP right-hand side (paper Eqs. 2-10)
// in double and std::complex<double> (complex step), one 6x6 Jacobian by complex step,
// and a 30-TU LOSL propagation with DOP853 at rtol 1e-12 from the vz0 = 0.30 L2 vertical
// Lyapunov orbit (REFERENCE.md) with a0 = 0.1, reporting the step counts.
#include <benchmark/benchmark.h>

#include <complex>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {
namespace {

State6d LyapunovState() {
  State6d x;
  x << 1.132718797987354, 0, 0, 0, -0.063655747270531, 0.30;
  return x;
}

SailModel Model() {
  SailModel m;
  m.a0 = 0.1;
  return m;
}

void BM_SailDynamicsDouble(benchmark::State& state) {
  const SailModel m = Model();
  State6d x = LyapunovState();
  const Vec3d n = ConeClockToSsf(0.6, 0.3);
  double t = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    State6d f = SailDynamics<double>(m, t, x, n);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_SailDynamicsDouble);

void BM_SailDynamicsComplex(benchmark::State& state) {
  using Cd = std::complex<double>;
  const SailModel m = Model();
  State<Cd> x = LyapunovState().cast<Cd>();
  x(0) += Cd(0, 1e-30);
  const Vec3<Cd> n = ConeClockToSsf(0.6, 0.3).cast<Cd>();
  const Cd t(0.1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    State<Cd> f = SailDynamics<Cd>(m, t, x, n);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_SailDynamicsComplex);

void BM_JacobianComplexStep(benchmark::State& state) {
  using Cd = std::complex<double>;
  const SailModel m = Model();
  const State6d x = LyapunovState();
  const Vec3<Cd> n = ConeClockToSsf(0.6, 0.3).cast<Cd>();
  for (auto _ : state) {
    Eigen::Matrix<double, 6, 6> A;
    for (int j = 0; j < 6; ++j) {
      State<Cd> xc = x.cast<Cd>();
      xc(j) += Cd(0, 1e-30);
      A.col(j) = SailDynamics<Cd>(m, Cd(0.1), xc, n).imag() / 1e-30;
    }
    benchmark::DoNotOptimize(A);
  }
}
BENCHMARK(BM_JacobianComplexStep);

void BM_LoslPropagation30Tu(benchmark::State& state) {
  const SailModel m = Model();
  const LoslSteering losl;
  PropagatorOptions o;  // rtol = atol = 1e-12
  int steps = 0, rejected = 0, rhs = 0;
  double t_end = 0;
  for (auto _ : state) {
    const SailTrajectory tr = PropagateSail(m, losl, 0.0, LyapunovState(), 30.0, {}, o);
    steps = tr.accepted_steps;
    rejected = tr.rejected_steps;
    rhs = tr.rhs_evaluations;
    t_end = tr.t.back();
    benchmark::DoNotOptimize(tr);
  }
  state.counters["steps"] = steps;
  state.counters["rejected"] = rejected;
  state.counters["rhs_evals"] = rhs;
  state.counters["t_end"] = t_end;
}
BENCHMARK(BM_LoslPropagation30Tu)->Unit(benchmark::kMillisecond);

void BM_StmPropagation(benchmark::State& state) {
  // One period of the vz0 = 0.30 orbit with the 48-dimensional variational system.
  SailModel m = Model();
  const ConeClockSteering steer(-35.26 * kDegToRad, 0.0);
  PropagatorOptions o;
  int steps = 0;
  for (auto _ : state) {
    const StmResult r = PropagateWithStm(m, steer, 0.0, LyapunovState(), 3.724990786036, o);
    steps = r.accepted_steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = steps;
}
BENCHMARK(BM_StmPropagation)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sailtraj

BENCHMARK_MAIN();
