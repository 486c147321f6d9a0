# sailtraj: solar-sail trajectory design in the Earth-Moon system.
# Layers (each links only the ones before it): lib (physics) <- solver (generic
# sparse Gauss-Newton) <- mesh (Gauss-Lobatto transcription) <- scenarios (design
# process, CLI). See docs/DECISIONS.md for why solver sits below mesh.
cmake_minimum_required(VERSION 3.25)
project(sailtraj VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Sanitizer build type: cmake -DCMAKE_BUILD_TYPE=Asan (ASan + UBSan).
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
    CACHE STRING "Flags for the ASan+UBSan build" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined" CACHE STRING "" FORCE)

option(SAILTRAJ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SAILTRAJ_BUILD_BENCH "Build the Google Benchmark harnesses" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# SuiteSparse 5.12 from Debian ships no CMake config: locate the pieces directly.
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib umfpack cholmod spqr suitesparseconfig amd colamd)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
endforeach()
add_library(sailtraj_suitesparse INTERFACE)
target_include_directories(sailtraj_suitesparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(sailtraj_suitesparse INTERFACE
  ${SUITESPARSE_umfpack_LIBRARY} ${SUITESPARSE_cholmod_LIBRARY} ${SUITESPARSE_spqr_LIBRARY}
  ${SUITESPARSE_amd_LIBRARY} ${SUITESPARSE_colamd_LIBRARY} ${SUITESPARSE_suitesparseconfig_LIBRARY})

include(cmake/sailtraj_helpers.cmake)

add_subdirectory(lib)
add_subdirectory(solver)
add_subdirectory(mesh)
add_subdirectory(scenarios)

if(SAILTRAJ_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(SAILTRAJ_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
