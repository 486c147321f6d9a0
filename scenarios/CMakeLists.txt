# Target orbits (scenarios/orbits), the transfer design process (scenarios/design) and the hybrid
# pole-sitter (scenarios/polesitter): one library. The command-line application (scenarios/cli)
# is a target of its own.
sailtraj_add_layer(sailtraj_scenarios DIRS orbits design polesitter
                   DEPS sailtraj_mesh sailtraj_solver sailtraj_lib nlohmann_json::nlohmann_json)
