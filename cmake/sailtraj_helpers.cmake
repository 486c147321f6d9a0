# Helpers of sailtraj's build.

# sailtraj_make_include_root(): the include root of the build tree. Every project header is
# included as "sailtraj/<folder>/<file>.h" (lib, solver, mesh, scenarios), the same path it
# has when installed under PREFIX/include. In the build tree PROJECT_BINARY_DIR/include/sailtraj
# holds one symbolic link per layer folder (docs/DECISIONS.md).
function(sailtraj_make_include_root)
  set(root ${PROJECT_BINARY_DIR}/include/sailtraj)
  file(MAKE_DIRECTORY ${root})
  foreach(layer lib solver mesh scenarios)
    if(NOT EXISTS ${root}/${layer})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${layer} ${root}/${layer} SYMBOLIC)
    endif()
  endforeach()
endfunction()

# Warnings for sailtraj's own targets; private, so a consumer never inherits them.
function(sailtraj_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()

# sailtraj_add_layer(NAME DIRS d... DEPS t...): one static library per layer from every .cc
# in the given folders (relative to the current one); position independent, so that the
# Python module can link it.
function(sailtraj_add_layer name)
  cmake_parse_arguments(ARG "" "" "DIRS;DEPS" ${ARGN})
  if(NOT ARG_DIRS)
    set(ARG_DIRS .)
  endif()
  set(srcs)
  foreach(d ${ARG_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/*.cc)
    list(APPEND srcs ${s})
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  target_compile_features(${name} PUBLIC cxx_std_20)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  sailtraj_warnings(${name})
endfunction()

# sailtraj_add_tests(LIB [DIR d]): registers every <d>/*_test.cc (default: the current
# folder) as its own GoogleTest executable linked to LIB, so that a test file cannot exist
# without being run. Shared fixtures are included as "support/<file>.h" (tests/support).
function(sailtraj_add_tests lib)
  cmake_parse_arguments(ARG "" "DIR" "" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR .)
  endif()
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DIR}/*_test.cc)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE ${lib} GTest::gtest_main)
    target_include_directories(${stem} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${stem} PRIVATE SAILTRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SAILTRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    sailtraj_warnings(${stem})
    if(TARGET sailtraj_test_pch)
      target_precompile_headers(${stem} REUSE_FROM sailtraj_test_pch)
    endif()
    # Labelled by executable, so that a run of a subset (the ThreadSanitizer tree builds only
    # some) selects its tests with -L and skips the placeholders of the executables not built.
    gtest_discover_tests(${stem} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${stem})
    set_property(GLOBAL APPEND PROPERTY SAILTRAJ_TEST_TARGETS ${stem})
  endforeach()
endfunction()
