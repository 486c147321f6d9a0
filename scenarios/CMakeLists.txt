# Target orbits (scenarios/orbits) and the transfer design process (scenarios/design): one
# library. The command-line application (scenarios/cli) is a target of its own.
sailtraj_add_layer(sailtraj_scenarios DIRS orbits design
                   DEPS sailtraj_mesh sailtraj_solver sailtraj_lib nlohmann_json::nlohmann_json)
