# sailtraj_add_layer(NAME DEPS...): one static library per layer from every .cc in
# the layer's folder (main programs excluded), include root = repository top.
function(sailtraj_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS;EXCLUDE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  foreach(ex ${ARG_EXCLUDE})
    list(REMOVE_ITEM srcs ${CMAKE_CURRENT_SOURCE_DIR}/${ex})
  endforeach()
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# sailtraj_add_tests(LAYER_LIB): registers every tests/<layer>/*_test.cc as its own
# GoogleTest executable, so that a test file cannot exist without being run.
function(sailtraj_add_tests layer_lib)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE ${layer_lib} GTest::gtest_main)
    target_compile_definitions(${stem} PRIVATE SAILTRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SAILTRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # CLI tests (scenarios layer) run build/sailtraj: make sure it is built first.
    if(layer_lib STREQUAL "sailtraj_scenarios")
      add_dependencies(${stem} sailtraj)
    endif()
    gtest_discover_tests(${stem} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endforeach()
endfunction()
