#!/usr/bin/env bash
# The formatter in check mode: every C++ file of the project must be as clang-format
# (.clang-format, Google style, 100 columns) writes it. Prints the files that differ and exits 1.
# To fix: clang-format -i $(git ls-files '*.h' '*.cc')
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format)
mapfile -t files < <(git ls-files '*.h' '*.cc' 2>/dev/null || find lib solver mesh scenarios tests bench examples python -name '*.h' -o -name '*.cc')
bad=()
for f in "${files[@]}"; do
  "$fmt" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  printf 'check_format: not formatted: %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted ($("$fmt" --version | head -1))"
