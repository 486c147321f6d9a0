#!/usr/bin/env python3
"""Checks sailtraj's include rules; prints each violation and exits 1 if there is any.

- Project headers are included by their installed path, "sailtraj/<layer>/...": no generic
  prefix such as "lib/..." (the build's include root enforces this too).
- A file includes only its own layer or layers below it:
  lib < solver < mesh < scenarios/orbits < scenarios/analysis < scenarios/transfer <
  scenarios/formats < scenarios/optimize < scenarios/study < scenarios/polesitter < scenarios/dgeo < scenarios/cli.
  (python/, tests/, bench/ and examples/ sit above everything.)
- A public header (one that is installed) never includes an internal one (*/internal/*) or the
  CLI's headers, so an installed header always finds what it includes.
"""
import pathlib
import re
import sys

ORDER = ["lib", "solver", "mesh", "scenarios/orbits", "scenarios/analysis", "scenarios/transfer",
         "scenarios/formats", "scenarios/optimize", "scenarios/study", "scenarios/polesitter",
         "scenarios/dgeo", "scenarios/cli"]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def layer_of(path):
    p = path.as_posix()
    for i in reversed(range(len(ORDER))):
        if p == ORDER[i] or p.startswith(ORDER[i] + "/"):
            return i
    return None


def main(root):
    root = pathlib.Path(root)
    problems = []
    files = [f for d in ORDER[:4] + ["scenarios", "tests", "bench", "python", "examples"]
             for f in (root / d).rglob("*") if f.suffix in (".h", ".cc", ".cpp")]
    for f in sorted(set(files)):
        rel = f.relative_to(root)
        if rel.parts[0].startswith("build"):
            continue
        own = layer_of(rel)
        public = own is not None and rel.suffix == ".h" and "internal" not in rel.parts \
            and rel.parts[:2] != ("scenarios", "cli")
        for n, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            inc = m.group(1)
            first = inc.split("/")[0]
            if first in ("lib", "solver", "mesh", "scenarios"):
                problems.append(f"{rel}:{n}: '{inc}' uses a generic prefix; "
                                f"include \"sailtraj/{inc}\"")
                continue
            if not inc.startswith("sailtraj/"):
                continue
            target = pathlib.PurePosixPath(inc[len("sailtraj/"):])
            tl = layer_of(target)
            if tl is None:
                problems.append(f"{rel}:{n}: '{inc}' is not a sailtraj layer header")
                continue
            if own is not None and tl > own:
                problems.append(f"{rel}:{n}: {ORDER[own]} includes the higher layer "
                                f"{ORDER[tl]} ('{inc}')")
            if public and ("internal" in target.parts or ORDER[tl] == "scenarios/cli"):
                problems.append(f"{rel}:{n}: public header includes '{inc}', "
                                "which is not installed")
    for p in problems:
        print(p)
    print(f"check_layers: {len(files)} files, {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
