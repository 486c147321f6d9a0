#!/usr/bin/env bash
# The README's test command: install what is missing, check the include layers and the
# formatting, build Release (library, CLI, tests, benchmark harnesses) in build/, run the whole
# suite under ctest (GoogleTest cases and the install-tree test), then the sanitizer runs
# (tools/run_sanitizers.sh: ASan+UBSan on the suite, ThreadSanitizer on the parallel tests).
# SAILTRAJ_SKIP_SANITIZERS=1 skips the last part (about 9 minutes) for a quick local run.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each part starts with a "== part (elapsed)" line, so that CI's log shows where the time goes.
start=$SECONDS
part() { echo "== $1 ($((SECONDS - start)) s elapsed)"; }
part "dependencies"
bash tools/install_deps.sh
python3 tools/check_layers.py
bash tools/check_format.sh
part "Release build (build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSAILTRAJ_BUILD_TESTS=ON -DSAILTRAJ_BUILD_BENCH=ON
cmake --build build -j2
part "Release tests (ctest: GoogleTest, pytest, the install-tree example)"
ctest --test-dir build -j2 --output-on-failure --timeout 900
if [ "${SAILTRAJ_SKIP_SANITIZERS:-0}" != 1 ]; then
  bash tools/run_sanitizers.sh
fi
part "done"
