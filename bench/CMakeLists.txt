# Benchmarks and the peer solvers they compare against. Every bench/*_benchmark.cc becomes its
# own Google Benchmark executable; they are built in CI so they cannot rot, and never run as
# pass/fail tests (timings do not belong in tests).
find_package(Ceres 2.1 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Peers on the same residuals: Ceres (least squares) and IPOPT (feasibility NLP).
add_library(sailtraj_peers STATIC peers/ceres_peer.cc peers/ipopt_peer.cc)
target_include_directories(sailtraj_peers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sailtraj_peers PUBLIC sailtraj_solver Ceres::ceres PkgConfig::IPOPT)

file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${benches})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE sailtraj_scenarios sailtraj_peers benchmark::benchmark)
endforeach()
