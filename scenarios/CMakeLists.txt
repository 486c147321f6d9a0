add_library(CLI11_headers INTERFACE)
target_include_directories(CLI11_headers INTERFACE ${CLI11_INCLUDE_DIR})
sailtraj_add_layer(sailtraj_scenarios DEPS sailtraj_mesh sailtraj_solver sailtraj_lib CLI11_headers
                   nlohmann_json::nlohmann_json EXCLUDE sailtraj_main.cc)
add_executable(sailtraj sailtraj_main.cc)
target_link_libraries(sailtraj PRIVATE sailtraj_scenarios)
# The CLI lands at build/sailtraj, where README.md says it is.
set_target_properties(sailtraj PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
