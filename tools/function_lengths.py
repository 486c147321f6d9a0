#!/usr/bin/env python3
"""Lists the longest function bodies of sailtraj's library (lib, solver, mesh, scenarios).

  python3 tools/function_lengths.py [--top 15] [--root .] [DIR ...]

A function is a definition that clang-format (Google style) writes as a line ending in ")
{", ") const {", ") override {" and the like, whose closing brace stands at the same
indentation; its length is the number of lines from that line to the closing brace. Lambdas
and local classes count towards the function that holds them. A heuristic for the code's own
formatting, not a C++ parser: it is the measure quoted in the design reviews.
"""
import argparse
import pathlib
import re

CONTROL = re.compile(r"^\s*(?:\}\s*)?(?:if|else|for|while|switch|catch|do|return|namespace|"
                     r"struct|class|enum|union|extern)\b")
START = re.compile(r"^(\s*)\S.*\)\s*(?:const\s*)?(?:noexcept\s*)?(?:override\s*)?"
                   r"(?:->\s*[\w:<>,\s*&]+)?\{\s*$")


def functions(path):
    lines = path.read_text(errors="replace").splitlines()
    i = 0
    while i < len(lines):
        m = START.match(lines[i])
        if not m or CONTROL.match(lines[i]) or lines[i].lstrip().startswith("//"):
            i += 1
            continue
        # The signature may start on earlier lines: walk back while they continue it.
        first = i
        while first > 0 and lines[first - 1].strip() and not lines[first - 1].rstrip().endswith(
                (";", "}", "{", "*/", "public:", "private:", "protected:")) and not lines[first - 1].lstrip().startswith(("//", "#")):
            first -= 1
        if CONTROL.match(lines[first]) or "=" in lines[first].split("(")[0] or \
                "[" in lines[first].split("(")[0]:
            i += 1  # a statement or a lambda, not a definition
            continue
        indent = lines[first][:len(lines[first]) - len(lines[first].lstrip())]
        end = i + 1
        close = indent + "}"
        while end < len(lines) and not (lines[end].startswith(close) and
                                        (len(lines[end]) == len(close) or
                                         lines[end][len(close)] in " ;/")):
            end += 1
        name = lines[first].strip()[:90]
        yield first + 1, end - first + 1, name
        i = end + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="*", default=["lib", "solver", "mesh", "scenarios"])
    ap.add_argument("--root", default=".")
    ap.add_argument("--top", type=int, default=15)
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    found = []
    for d in args.dirs:
        for f in sorted((root / d).rglob("*.cc")) + sorted((root / d).rglob("*.h")):
            for line, length, name in functions(f):
                found.append((length, f"{f.relative_to(root)}:{line}", name))
    found.sort(key=lambda t: (-t[0], t[1]))
    for length, where, name in found[:args.top]:
        print(f"{length:5d}  {where}  {name}")
    over = sum(1 for t in found if t[0] > 80)
    print(f"{len(found)} functions; {over} longer than 80 lines")


if __name__ == "__main__":
    main()
