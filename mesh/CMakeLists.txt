sailtraj_add_layer(sailtraj_mesh DEPS sailtraj_lib sailtraj_solver nlohmann_json::nlohmann_json)
# Complex-step Jacobians: plain complex multiply/divide formulas instead of the C99 Annex G
# calls (__muldc3/__divdc3) that guard inf/NaN cases the residuals never produce
# (docs/DECISIONS.md).
set_source_files_properties(transcription.cc point_constraints.cc PROPERTIES COMPILE_OPTIONS
                            -fcx-limited-range)
