# The scenarios layer, one library; its folders go one way (tools/check_layers.py):
#   orbits/     target orbits: periodic orbits, families, the SSO, orbit files
#   analysis/   stand-alone analyses: the LOSL map, the mass budget, the launcher table, the IVP
#   transfer/   the design process of one transfer: initial guess, pipeline, spacecraft 2, verify
#   formats/    file formats: mission files, the design block of a solution, elements as JSON
#   optimize/   optimal transfers and pairs from feasible ones
#   study/      many designs: the batch runner, one guess's task, guesses sharing a problem
#   polesitter/ the hybrid sail/SEP pole-sitter
#   dgeo/       displaced geostationary orbits (thesis Chs. 3-4)
# The command-line application (scenarios/cli) is a target of its own.
sailtraj_add_layer(sailtraj_scenarios DIRS orbits analysis transfer formats optimize study polesitter dgeo
                   DEPS sailtraj_mesh sailtraj_solver sailtraj_lib nlohmann_json::nlohmann_json)
