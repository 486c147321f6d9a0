# Benchmarks and the peer solvers they compare against. Every bench/*_benchmark.cc becomes its
# own Google Benchmark executable; they are built in CI so they cannot rot, and never run as
# pass/fail tests (timings do not belong in tests).
find_package(benchmark REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Peers on the same residuals: Ceres (least squares) and IPOPT (feasibility NLP).
add_library(sailtraj_peers STATIC peers/ceres_peer.cc peers/ipopt_peer.cc)
target_include_directories(sailtraj_peers PUBLIC ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(sailtraj_peers PUBLIC sailtraj_solver Ceres::ceres PkgConfig::IPOPT)

file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${benches})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE sailtraj_scenarios sailtraj_peers benchmark::benchmark)
  target_include_directories(${stem} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/ fixtures
endforeach()

# The solver comparison harness (issue #5): problems from the design process, every solver on
# them, JSON + markdown. A plain program (not a *_benchmark.cc): tools/run_benchmarks.sh runs
# it; tests/peers/solver_comparison_test.cc runs its quick mode so it cannot rot.
add_library(sailtraj_bench_problems STATIC transfer_problems.cc)
target_include_directories(sailtraj_bench_problems PUBLIC ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(sailtraj_bench_problems PUBLIC sailtraj_scenarios)
add_executable(solver_comparison solver_comparison.cc)
target_link_libraries(solver_comparison PRIVATE sailtraj_bench_problems sailtraj_peers)

# The per-feature open-loop effects of the ephemeris model on a CR3BP transfer (issue 36,
# docs/ephemeris.md): a plain program, its output in bench/results/ephemeris_features.md.
add_executable(ephemeris_features ephemeris_features.cc)
target_link_libraries(ephemeris_features PRIVATE sailtraj_scenarios)
