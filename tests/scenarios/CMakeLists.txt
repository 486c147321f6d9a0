sailtraj_add_tests(sailtraj_scenarios DIR orbits)
sailtraj_add_tests(sailtraj_scenarios DIR analysis)
sailtraj_add_tests(sailtraj_scenarios DIR transfer)
sailtraj_add_tests(sailtraj_scenarios DIR formats)
sailtraj_add_tests(sailtraj_scenarios DIR optimize)
sailtraj_add_tests(sailtraj_scenarios DIR study)
sailtraj_add_tests(sailtraj_scenarios DIR polesitter)
# CLI tests run build/sailtraj: build it first.
sailtraj_add_tests(sailtraj_cli DIR cli)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cc)
foreach(src ${cli_tests})
  get_filename_component(stem ${src} NAME_WE)
  add_dependencies(${stem} sailtraj_app)
endforeach()
# LoslMapCli runs the CLI. The ThreadSanitizer run builds only the library tests (the CLI's
# threads are the library's pools) and leaves that case out.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Tsan")
  add_dependencies(losl_map_test sailtraj_app)
endif()
