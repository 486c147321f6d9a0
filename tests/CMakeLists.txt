include(GoogleTest)
# One precompiled header of GoogleTest, Eigen and the standard library for every test
# executable (REUSE_FROM: built once; docs/DECISIONS.md D70 has the build times it saves).
option(SAILTRAJ_TEST_PCH "Precompile the test executables' common headers once" ON)
if(SAILTRAJ_TEST_PCH)
  add_library(sailtraj_test_pch OBJECT support/pch_anchor.cc)
  target_link_libraries(sailtraj_test_pch PRIVATE sailtraj_lib GTest::gtest)
  target_compile_definitions(sailtraj_test_pch PRIVATE SAILTRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       SAILTRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}")
  sailtraj_warnings(sailtraj_test_pch)
  target_precompile_headers(sailtraj_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core>
                            <Eigen/SparseCore> <cmath> <filesystem> <fstream> <functional>
                            <memory> <sstream> <string> <vector>)
endif()
add_subdirectory(lib)
add_subdirectory(solver)
add_subdirectory(mesh)
add_subdirectory(scenarios)
if(SAILTRAJ_INSTALL AND SAILTRAJ_BUILD_CLI)
  add_subdirectory(install)
endif()
if(SAILTRAJ_BUILD_BENCH)
  # The peer solvers of bench/ (Ceres, IPOPT) are checked to work, not timed.
  add_subdirectory(peers)
endif()
