include(GoogleTest)
add_subdirectory(lib)
add_subdirectory(solver)
add_subdirectory(mesh)
add_subdirectory(scenarios)
if(SAILTRAJ_BUILD_BENCH)
  # The peer solvers of bench/ (Ceres, IPOPT) are checked to work, not timed.
  add_subdirectory(peers)
endif()
