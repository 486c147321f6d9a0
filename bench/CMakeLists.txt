# Every bench/*_benchmark.cc becomes its own Google Benchmark executable. They are
# built in CI so they cannot rot; they are never run as pass/fail tests.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${benches})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE sailtraj_scenarios benchmark::benchmark)
endforeach()
