#!/usr/bin/env bash
# The README's main command: install what is missing, build Release, and run a short default
# case of the paper's design process. Leaves the CLI at build/sailtraj and the outputs in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSAILTRAJ_BUILD_TESTS=OFF -DSAILTRAJ_BUILD_BENCH=OFF
cmake --build build -j2 --target sailtraj_app  # the CLI target (its file is build/sailtraj)
mkdir -p out
S=${SAILTRAJ_BIN:-build/sailtraj}
step() { printf '\n== %s\n' "$*"; }

step "1. Target orbit: the paper's SSO (a0 = 0.1, pitch -35.26 deg, two synodic periods)"
$S sso --out out/sso.json

step "2. LOSL map: 200 arrival phases, backward 365 days (paper Fig. 11 uses 2000)"
$S losl-map --sso out/sso.json --samples 200 --days 365 --jobs 2 --out out/losl_map.csv

step "3. One transfer: guess 52 (arrival phase 0.3, window 4 pi TU), rate limit 20 deg/day"
$S transfer --sso out/sso.json --mission data/paper-mission.json --guess 52 --out out/transfer_52.json

step "4. Independent verification by re-propagation"
$S verify out/transfer_52.json --sso out/sso.json

step "5. Spacecraft 2: same launch (spacecraft 1's HEO), arrival half an orbit period later"
$S pair --sso out/sso.json --sc1 out/transfer_52.json --out out/transfer_52_sc2.json
$S verify out/transfer_52_sc2.json  # target orbit and P/2 offset from its design block

step "6. Mass budget (paper Table 5; the launcher table holds only the paper's 335,200 km point)"
$S mass

step "7. Figures (PNG, in out/)"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 tools/plot_orbit.py orbit out/sso.json --out out/sso.png
  /usr/bin/python3 tools/plot_losl_map.py out/losl_map.csv --out out/losl_map.png
  /usr/bin/python3 tools/plot_transfer.py out/transfer_52.json --sol2 out/transfer_52_sc2.json \
    --sso out/sso.json --out out/transfer_52
  ls -1 out/*.png
else
  echo "matplotlib not available for /usr/bin/python3: figures skipped"
fi
