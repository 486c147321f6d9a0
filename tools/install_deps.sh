#!/usr/bin/env bash
# Installs the Debian packages sailtraj needs, only when some are missing
# (runs `apt-get update` first, as the machine's package lists may be stale or empty).
set -euo pipefail
pkgs=(g++ cmake make libeigen3-dev libsuitesparse-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libbenchmark-dev python3-matplotlib pkg-config libceres-dev coinor-libipopt-dev
      clang-format python3 python3-dev python3-numpy python3-pybind11 pybind11-dev python3-pytest
      python3-distributed python3-tqdm liberfa-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "sailtraj: installing missing packages: ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
