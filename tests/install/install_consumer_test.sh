#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, then configures, builds and runs
# examples/embed_transfer against the *installed* package (find_package(sailtraj CONFIG)),
# with a target orbit made by the installed CLI. Fails on any step.
# Usage: install_consumer_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
# What a consumer gets: headers under include/sailtraj, no internals, no CLI headers.
test -f "$prefix/include/sailtraj/scenarios/transfer/transfer_pipeline.h"
test -f "$prefix/lib/cmake/sailtraj/sailtrajConfig.cmake"
test -x "$prefix/bin/sailtraj"
if find "$prefix/include" -path '*internal*' -o -name 'cli_*' | grep -q .; then
  echo "internal or CLI headers were installed:"; find "$prefix/include" -path '*internal*' -o -name 'cli_*'
  exit 1
fi
# The example is configured with nothing but the prefix: no path into the source or build tree.
cmake -S "$src/examples/embed_transfer" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/example" -j2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }
# Its compile flags and link line name only the prefix (and system paths).
for f in flags.make link.txt; do
  if grep -q -- "$src/\(lib\|solver\|mesh\|scenarios\)\|$build" "$work/example/CMakeFiles/embed_transfer.dir/$f"; then
    echo "the example's $f refers to sailtraj's source or build tree:"; cat "$work/example/CMakeFiles/embed_transfer.dir/$f"
    exit 1
  fi
done
# The Python package, when built, imports from the prefix (not from the build tree).
pydir=$prefix/lib/python3/dist-packages
if [ -d "$pydir/sailtraj" ]; then
  PYTHONPATH=$pydir /usr/bin/python3 -c "
import sailtraj, sys
assert sailtraj.__file__.startswith('$pydir'), sailtraj.__file__
print('installed Python module:', sailtraj.__file__, file=sys.stderr)
assert sailtraj.mass_budget(0.1, 1160.0)['sail_side_m'] > 185
import sailtraj.study  # the package and each of its modules (cli imports the others)
assert sailtraj.study.__file__.startswith('$pydir'), sailtraj.study.__file__
assert sailtraj.study.make_study(guesses=[52]).tasks[0].key == 'guess=52'"
fi
"$prefix/bin/sailtraj" sso --out "$work/sso.json" >/dev/null
"$work/example/embed_transfer" "$work/sso.json" 52 2>/dev/null | tee "$work/out.txt"
grep -q "verification PASSED" "$work/out.txt"
