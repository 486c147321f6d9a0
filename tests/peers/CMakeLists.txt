sailtraj_add_tests(sailtraj_peers)
# The harness test runs build/bench/solver_comparison: build it first.
add_dependencies(solver_comparison_test solver_comparison)
target_link_libraries(solver_comparison_test PRIVATE nlohmann_json::nlohmann_json)
