#!/usr/bin/env bash
# The README's test command: install what is missing, build Release (library, CLI, tests
# and benchmark harnesses) in build/, and run the whole GoogleTest suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSAILTRAJ_BUILD_TESTS=ON -DSAILTRAJ_BUILD_BENCH=ON
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure --timeout 900
