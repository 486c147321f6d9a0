# The command-line application: the only target that sees CLI11. Its subcommands are a static
# library of their own (the CLI tests link it), the program is build/sailtraj.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cc)
add_library(sailtraj_cli STATIC ${cli_srcs})
target_include_directories(sailtraj_cli PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(sailtraj_cli PUBLIC sailtraj_scenarios)
sailtraj_warnings(sailtraj_cli)
add_executable(sailtraj_app sailtraj_main.cc)
target_link_libraries(sailtraj_app PRIVATE sailtraj_cli)
# `sailtraj --version` prints the project version.
target_compile_definitions(sailtraj_app PRIVATE SAILTRAJ_VERSION="${PROJECT_VERSION}")
sailtraj_warnings(sailtraj_app)
# The CLI lands at build/sailtraj, where README.md says it is.
set_target_properties(sailtraj_app PROPERTIES OUTPUT_NAME sailtraj
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The subcommands are glue (options, files, tables) around the optimised libraries, and CLI11
# is header-only: at -O1 a subcommand compiles in 0.6-0.7x the time of -O3 (D70).
target_compile_options(sailtraj_cli PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_options(sailtraj_app PRIVATE $<$<CONFIG:Release>:-O1>)
