sailtraj_add_layer(sailtraj_scenarios DEPS sailtraj_mesh sailtraj_solver sailtraj_lib
                   nlohmann_json::nlohmann_json EXCLUDE sailtraj_main.cc)
add_executable(sailtraj sailtraj_main.cc)
target_include_directories(sailtraj PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(sailtraj PRIVATE sailtraj_scenarios)
# The CLI lands at build/sailtraj, where README.md says it is.
set_target_properties(sailtraj PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
