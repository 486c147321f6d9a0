# sailtraj: solar-sail trajectory design in the Earth-Moon system.
# Layers (each links only the ones before it): lib (physics) <- solver (generic sparse
# Gauss-Newton) <- mesh (Gauss-Lobatto transcription) <- scenarios (target orbits, the design
# process) <- the command-line application (scenarios/cli). docs/DECISIONS.md says why solver
# sits below mesh and how the tree maps onto the <sailtraj/...> include prefix.
cmake_minimum_required(VERSION 3.25)
project(sailtraj VERSION 0.2.0 LANGUAGES CXX)

# Settings a consumer's build owns are set only when sailtraj is the top-level project.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release, Debug, Asan, Tsan)" FORCE)
  endif()
  # Sanitizer build types: -DCMAKE_BUILD_TYPE=Asan (ASan + UBSan, a UBSan report aborts) and
  # -DCMAKE_BUILD_TYPE=Tsan (ThreadSanitizer). tools/run_sanitizers.sh runs both.
  set(CMAKE_CXX_FLAGS_ASAN
      "-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
      CACHE STRING "Flags for the ASan+UBSan build")
  set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "")
  set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "")
  set(CMAKE_MODULE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "")
  set(CMAKE_CXX_FLAGS_TSAN "-O1 -g1 -fsanitize=thread -fno-omit-frame-pointer"
      CACHE STRING "Flags for the ThreadSanitizer build")
  set(CMAKE_EXE_LINKER_FLAGS_TSAN "-fsanitize=thread" CACHE STRING "")
  set(CMAKE_SHARED_LINKER_FLAGS_TSAN "-fsanitize=thread" CACHE STRING "")
  set(CMAKE_MODULE_LINKER_FLAGS_TSAN "-fsanitize=thread" CACHE STRING "")
endif()

option(SAILTRAJ_BUILD_CLI "Build the sailtraj command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(SAILTRAJ_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SAILTRAJ_BUILD_BENCH "Build the benchmark harnesses (needs Ceres, IPOPT, Google Benchmark)" OFF)
option(SAILTRAJ_BUILD_PYTHON "Build the Python module (pybind11)" ${PROJECT_IS_TOP_LEVEL})
option(SAILTRAJ_INSTALL "Install the libraries, headers, CLI and CMake package" ${PROJECT_IS_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(SailtrajSuiteSparse REQUIRED)
find_package(SailtrajIpopt REQUIRED)
find_package(SailtrajErfa REQUIRED)

include(sailtraj_helpers)
sailtraj_make_include_root()

add_subdirectory(lib)
add_subdirectory(solver)
add_subdirectory(mesh)
add_subdirectory(scenarios)

# sailtraj::sailtraj: everything a consumer links.
add_library(sailtraj_sailtraj INTERFACE)
set_target_properties(sailtraj_sailtraj PROPERTIES EXPORT_NAME sailtraj)
target_link_libraries(sailtraj_sailtraj INTERFACE sailtraj_scenarios)
add_library(sailtraj::sailtraj ALIAS sailtraj_sailtraj)

if(SAILTRAJ_BUILD_CLI OR SAILTRAJ_BUILD_TESTS)
  add_subdirectory(scenarios/cli)
endif()
if(SAILTRAJ_BUILD_TESTS)
  enable_testing()
endif()
if(SAILTRAJ_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SAILTRAJ_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SAILTRAJ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SAILTRAJ_INSTALL)
  include(sailtraj_install)
endif()
