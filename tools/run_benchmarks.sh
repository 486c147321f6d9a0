#!/usr/bin/env bash
# The README's benchmark command: install what is missing, build the solver comparison harness
# (Release, build-bench/), run it on every problem and solver, and write
# bench/results/<machine>.json and bench/results/<machine>.md (machine = hostname unless
# --machine is given). Extra arguments go to the harness, e.g. --quick or
# --problems transfer-50 --solvers gn-spqr,ipopt (docs/benchmarks.md). About 15 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
machine="$(hostname)"
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  [[ "${args[i]}" == "--machine" && $((i + 1)) -lt ${#args[@]} ]] && machine="${args[i + 1]}"
done
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [[ "$commit" != unknown ]] && ! git diff --quiet HEAD -- lib solver mesh scenarios bench 2>/dev/null; then
  commit="${commit}-dirty"
fi
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DSAILTRAJ_BUILD_TESTS=OFF -DSAILTRAJ_BUILD_BENCH=ON
cmake --build build-bench -j2 --target solver_comparison
mkdir -p build-bench/bench_cache bench/results
build-bench/bench/solver_comparison --machine "$machine" --commit "$commit" \
  --cache-dir build-bench/bench_cache \
  --out-json "bench/results/${machine}.json" --out-md "bench/results/${machine}.md" "$@"
echo "wrote bench/results/${machine}.json and bench/results/${machine}.md" >&2
