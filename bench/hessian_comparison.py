#!/usr/bin/python3
"""The optimisation row of the benchmarks (issue 34, docs/DECISIONS.md D122): IPOPT with the
exact hyper-dual Hessian against its finite-difference Hessian and L-BFGS, side by side in one
run, through the CLI.

  hessian_comparison.py --sailtraj build/sailtraj --transfer T.json [--sso SSO.json]
                        --out-dir DIR [--out-md F] [--repeats N] [--no-pole-sitter]

Pole-sitter rows (`sailtraj pole-sitter`): Table 2's d_max = 0.012 AU (one solve from the flat
guess) and 0.018 AU (the continuation), each with --hessian exact, differences, limited-memory.
Transfer row (`sailtraj optimize T`, the default path: IPOPT in the moving trust box with two
meshes, D133): the sail transcription's own exact Hessian (D131) against its differenced one and
L-BFGS, with the transfer time reached, whether the optimum is certified (exit 0: KKT-certified
and verified), every mesh's IPOPT iterations, and the last mesh's Hessian share and cost per
evaluation. Each case runs --repeats times (default 3), alternating the modes, and the median
wall time is reported.
"""
import argparse
import pathlib
import re
import statistics
import subprocess
import time

MODES = ["exact", "differences", "limited-memory"]


def run(cmd):
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.returncode, time.monotonic() - t0, r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sailtraj", default="build/sailtraj")
    ap.add_argument("--transfer", help="a transfer file for the optimize row (optional)")
    ap.add_argument("--sso", help="its target orbit file (default: the one its design names)")
    ap.add_argument("--no-pole-sitter", action="store_true", help="the optimize row only")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--out-md")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    out = pathlib.Path(a.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    cases = [("pole-sitter d_max 0.012", ["pole-sitter", "--beta0", "0.05", "--dmax", "0.012"]),
             ("pole-sitter d_max 0.018", ["pole-sitter", "--beta0", "0.05", "--dmax", "0.018"])]
    for name, args in [] if a.no_pole_sitter else cases:
        times = {m: [] for m in MODES}
        text = {}
        for _ in range(a.repeats):
            for m in MODES:
                code, wall, log = run([a.sailtraj, *args, "--hessian", m, "--out",
                                       str(out / f"ps_{m}.json")])
                times[m].append(wall)
                text[m] = (code, log)
        for m in MODES:
            code, log = text[m]
            mass = re.search(r"final mass ([0-9.]+) kg", log)
            its = re.search(r"(\d+) solves, (\d+) iterations", log)
            rows.append((name, m, statistics.median(times[m]), code == 0,
                         its.group(2) if its else "-", mass.group(1) if mass else "-", ""))
    if a.transfer:
        walls = {m: [] for m in MODES}
        logs = {}
        for _ in range(a.repeats):
            for m in MODES:
                code, wall, log = run([a.sailtraj, "optimize", a.transfer, "--hessian", m,
                                       "--out", str(out / f"t_{m}.json")]
                                      + (["--sso", a.sso] if a.sso else []))
                walls[m].append(wall)
                logs[m] = (code, log)
        for m in MODES:
            code, log = logs[m]
            split = None
            for split in re.finditer(r"time \[s\]: total ([0-9.]+) = .* Hessian ([0-9.e-]+) \+",
                                     log):
                pass  # the last mesh's
            evals = None
            for evals in re.finditer(r"Hessian (\d+) \((analytic|differences)\)", log):
                pass
            share = ""
            if split:
                share = f"Hessian {float(split.group(2)):.1f} of {float(split.group(1)):.1f} s"
                if evals and int(evals.group(1)) > 0:
                    share += (f", {1e3 * float(split.group(2)) / int(evals.group(1)):.1f} ms "
                              f"per Hessian ({evals.group(2)})")
            meshes = re.findall(r"\[(\d+) segments, (\d+) iterations", log)
            its = " + ".join(f"{i} ({n} seg)" for n, i in meshes) or "-"
            days = re.search(r"transfer time [0-9.]+ -> ([0-9.]+) days", log)
            rows.append(("optimize, min-time (default)", m, statistics.median(walls[m]),
                         code == 0, its, "-", (f"{days.group(1)} days; " if days else "") + share))
    lines = ["| problem | Hessian | median wall [s] | converged | iterations | final mass [kg] "
             "| NLP time split |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {'yes' if r[3] else 'no'} | {r[4]} | "
                     f"{r[5]} | {r[6]} |")
    md = "\n".join(lines) + "\n"
    print(md)
    if a.out_md:
        pathlib.Path(a.out_md).write_text(
            "# IPOPT's Hessian: exact (hyper-dual) against differences and L-BFGS "
            "(`bench/hessian_comparison.py`)\n\n" + md)


if __name__ == "__main__":
    main()
