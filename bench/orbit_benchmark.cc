// Cost of the target-orbit construction (scenarios/sso.h): the whole SSO (natural start, ten
// a0 continuation steps, 400-sample table and monodromy) and one symmetric-shooting Jacobian
// evaluation (12 arcs with STMs), for 4-16 arcs per revolution.
// Run:  build/bench/orbit_benchmark --benchmark_repetitions=5
//       (add --benchmark_report_aggregates_only=true for medians only)
#include <benchmark/benchmark.h>

#include "sailtraj/scenarios/orbits/periodic_orbit.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj {
namespace {

void BM_GenerateSso(benchmark::State& state) {
  SsoOptions o;
  o.shooting.arcs_per_revolution = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const SsoResult r = GenerateSso(o);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.table.x.back());
  }
}
BENCHMARK(BM_GenerateSso)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_ShootingJacobian(benchmark::State& state) {
  SymmetricOrbitProblem p;
  p.period = 2.0 * kSynodicPeriodTu;
  p.revolutions = 3;
  p.cone = kSsoPitchDeg * kDegToRad;
  p.model.a0 = 0.05;
  ShootingOptions so;
  so.arcs_per_revolution = static_cast<int>(state.range(0));
  PeriodicOrbit orbit;
  std::string msg;
  if (!OrbitGuessFromTip(p, SsoNaturalTip(), so, &orbit, &msg)) {
    state.SkipWithError(msg.c_str());
    return;
  }
  const SymmetricShootingSystem system(orbit, so);
  const Eigen::VectorXd x = system.Pack(orbit);
  Eigen::VectorXd f;
  SparseMatrixd j = system.JacobianPattern();
  for (auto _ : state) {
    benchmark::DoNotOptimize(system.EvaluateJacobian(x, &f, &j));
  }
  state.counters["unknowns"] = system.NumVariables();
}
BENCHMARK(BM_ShootingJacobian)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sailtraj

BENCHMARK_MAIN();
