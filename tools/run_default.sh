#!/usr/bin/env bash
# The README's main command: install what is missing, build Release, and run the default
# case. Leaves the CLI at build/sailtraj and the outputs in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSAILTRAJ_BUILD_TESTS=OFF -DSAILTRAJ_BUILD_BENCH=OFF
cmake --build build -j2 --target sailtraj
mkdir -p out
set -x
# 1. One period of the classical L2 vertical Lyapunov orbit (vz0 = 0.10, REFERENCE.md).
build/sailtraj propagate --state 1.153069440014226,0,0,0,-0.005976575784901,0.10 \
  --t0 0 --tf 3.532526939851 --out out/lyapunov_vz010.csv
# 2. Its osculating Earth-centred elements at t = 0.
build/sailtraj elements --state 1.153069440014226,0,0,0,-0.005976575784901,0.10 --t 0
