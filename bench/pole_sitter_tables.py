#!/usr/bin/python3
"""Ceriotti & McInnes (2011) Tables 1 and 2 and the mesh study through `sailtraj pole-sitter`,
every optimum checked by `sailtraj verify`. Writes a JSON and a Markdown table next to the
paper's figures.

  pole_sitter_tables.py --sailtraj build/sailtraj --out-dir DIR
                        [--only table2,table1,flat,mesh] [--out-json F] [--out-md F]

`flat` solves each Table 2 row from the flat inverse-method orbit without a continuation
(`--d-start` at d_max), before (IPOPT's theta_max_fact 1e4 on that solve, no re-solve) and
after (the defaults: 1e-2, and an uncertified optimum re-solved once from itself, D161). `mesh` refines to 60, 120 and 240 segments, before (the primal point
only, mu_init 1e-4) and after (the multipliers moved too, mu_init 1e-8: the defaults, D160),
side by side in one run; each mesh's figures come from the log's step lines.

DIR keeps each row's solution (sailtraj.polesitter.v1) and log. The masses reported are the
re-propagated ones (`verify`'s final_mass_kg: DOP853 under the solution's own controls with
the mass flow -|T| / v_e); the transcription's own m(tf) is given beside them. Wall times are
single runs on a shared machine.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import time

# Paper rows: (beta0, d_max or None, min d, max d, m_f kg, m_prop/m0, peak thrust mN).
TABLE2 = [(0.05, 0.018, 0.013184, 0.018, 904.45, 0.095, 137),
          (0.05, 0.016, 0.013201, 0.016, 900.39, 0.100, 135),
          (0.05, 0.014, 0.013107, 0.014, 892.81, 0.107, 130),
          (0.05, 0.012, 0.011991, 0.012, 878.01, 0.122, 133)]
TABLE1 = [(0.0, None, 0.015675, 0.020332, 843.430417, 0.156570, 180.648),
          (0.05, None, 0.013116, 0.023422, 901.896219, 0.098104, 141.085),
          (0.1, None, 0.011896, 0.028363, 925.192867, 0.074807, 134.256)]


def run(sailtraj, out_dir, name, args):
    sol = out_dir / f"{name}.json"
    log = out_dir / f"{name}.log"
    t0 = time.monotonic()
    with open(log, "w") as f:
        r = subprocess.run([sailtraj, "pole-sitter", *args, "--out", str(sol)], stdout=f,
                           stderr=subprocess.STDOUT)
    wall = time.monotonic() - t0
    row = {"name": name, "args": args, "wall_s": wall, "converged": r.returncode == 0,
           "meshes": mesh_steps(log.read_text())}
    if r.returncode != 0:
        row["log"] = log.read_text()[-2000:]
        return row
    data = json.loads(sol.read_text())
    v = subprocess.run([sailtraj, "verify", "--json", str(sol)], capture_output=True, text=True)
    checks = {c["name"]: c for c in json.loads(v.stdout)["checks"]}
    row.update({
        "verified": v.returncode == 0,
        "final_mass_kg": checks["final_mass_kg"]["value"],
        "transcription_mass_kg": data["figures"]["final_mass_kg"],
        "min_d_au": data["figures"]["min_d_au"], "max_d_au": data["figures"]["max_d_au"],
        "propellant_fraction": 1 - checks["final_mass_kg"]["value"] / data["problem"]["m0_kg"],
        "peak_thrust_mN": data["figures"]["peak_thrust_mN"],
        "segments": data["problem"]["segments"],
        "steps": data["steps"],
        "iterations": sum(s["iterations"] for s in data["steps"]),
        "solve_s": sum(s["wall_s"] for s in data["steps"]),
        "last_step": data["steps"][-1],
    })
    return row


STEP = re.compile(r"^  beta0 \S+ d_max (\S+)(?: AU)? N=(\d+): (converged(?: \(second-order certified\))?|FAILED \(([^)]*)\)), "
                  r"(\d+) it, ([\d.]+) s \| m_f ([\d.]+) kg", re.M)


def mesh_steps(log):
    """Every solve's line of a pole-sitter log: d_max, segments, converged, certified,
    iterations, wall time, final mass."""
    steps = []
    for m in STEP.finditer(log):
        steps.append({"d_max": m.group(1), "segments": int(m.group(2)),
                      "converged": m.group(3).startswith("converged"),
                      "certified": "certified" in m.group(3), "termination": m.group(4),
                      "iterations": int(m.group(5)), "wall_s": float(m.group(6)),
                      "final_mass_kg": float(m.group(7))})
    return steps


def yes(b):
    return "yes" if b else "no"


def md_row(label, paper, row):
    if not row["converged"]:
        return f"| {label} | not converged | | | | | | | |"
    return (f"| {label} | {row['min_d_au']:.6f} ({paper[2]:.6f}) | {row['max_d_au']:.6f} "
            f"({paper[3]:.6f}) | **{row['final_mass_kg']:.3f}** ({paper[4]:.2f}) | "
            f"{row['transcription_mass_kg']:.3f} | {row['propellant_fraction']:.4f} "
            f"({paper[5]:.4f}) | {row['peak_thrust_mN']:.1f} ({paper[6]:g}) | "
            f"{len(row['steps'])} / {row['iterations']} / {row['solve_s']:.0f} s | "
            f"{'yes' if row['verified'] else 'NO'} |")


HEADER = ("| row | min d [AU] (paper) | max d [AU] (paper) | m_f re-propagated [kg] (paper) | "
          "m_f transcription [kg] | m_prop/m0 (paper) | peak thrust [mN] (paper) | "
          "solves / iterations / time | verified |\n|---|---|---|---|---|---|---|---|---|")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sailtraj", required=True)
    p.add_argument("--out-dir", required=True, type=pathlib.Path)
    p.add_argument("--only", default="table2,table1,flat,mesh")
    p.add_argument("--mesh-dmax", default="0.018,none",
                   help="d_max of the mesh studies [AU] or none, comma-separated (default: Table "
                        "2's 0.018 AU row and the unconstrained optimum, whose short summer "
                        "thrust arc 20 segments resolve worst)")
    p.add_argument("--mesh-refine", default="60,120,240")
    p.add_argument("--out-json", type=pathlib.Path)
    p.add_argument("--out-md", type=pathlib.Path)
    a = p.parse_args()
    parts = set(a.only.split(","))
    known = {"table2", "table1", "flat", "mesh"}
    if parts - known:
        sys.exit(f"pole_sitter_tables.py: --only: unknown part(s) {parts - known}")
    a.out_dir.mkdir(parents=True, exist_ok=True)
    results = {"table2": [], "table1": [], "flat": [], "mesh": []}
    md = ["# Ceriotti & McInnes (2011) pole-sitter tables (`bench/pole_sitter_tables.py`)", "",
          "20 GL7 segments unless stated; the paper's figures in parentheses (60 PSOPT nodes).",
          "Masses re-propagated by `sailtraj verify` (DOP853, -|T| / v_e); the transcription's "
          "m(tf) beside them.", ""]
    if "table2" in parts:
        md += ["## Table 2 (beta0 = 0.05, Isp 3200 s)", "", HEADER]
        for paper in TABLE2:
            row = run(a.sailtraj, a.out_dir, f"t2_dmax{paper[1]}",
                      ["--beta0", str(paper[0]), "--dmax", str(paper[1])])
            results["table2"].append({"paper": paper, **row})
            md.append(md_row(f"d_max {paper[1]}", paper, row))
            print(md[-1], flush=True)
        md.append("")
    if "table1" in parts:
        for isp in (3200, 3000):
            md += [f"## Table 1 (unconstrained, Isp {isp} s)", "", HEADER]
            for paper in TABLE1:
                args = ["--beta0", str(paper[0]), "--isp", str(isp)]
                row = run(a.sailtraj, a.out_dir, f"t1_beta{paper[0]}_isp{isp}", args)
                results["table1"].append({"paper": paper, "isp_s": isp, **row})
                md.append(md_row(f"beta0 {paper[0]}", paper, row))
                print(md[-1], flush=True)
            md.append("")
    if "flat" in parts:
        md += ["## Table 2 from the flat orbit, no continuation (`--d-start` = d_max)", "",
               "Before: `--direct-max-infeasibility 1e4 --recertify off` (IPOPT's "
               "theta_max_fact on the first solve, the old default, and no re-solve); after: "
               "the defaults, 1e-2 and an uncertified optimum re-solved once from itself "
               "(D161). Iterations and time of all solves.", "",
               "| d_max [AU] | before: iterations / time / m_f / certified | after: iterations / "
               "time / m_f / certified | verified (after) |", "|---|---|---|---|"]
        for paper in TABLE2:
            cells = []
            pair = {}
            for label, extra in (("before", ["--direct-max-infeasibility", "1e4",
                                             "--recertify", "off"]),
                                 ("after", [])):
                row = run(a.sailtraj, a.out_dir, f"flat_dmax{paper[1]}_{label}",
                          ["--beta0", str(paper[0]), "--dmax", str(paper[1]), "--d-start",
                           str(paper[1]), *extra])
                pair[label] = row
                # A converged run's result is its last converged solve (a failed re-solve of
                # the direct start's optimum leaves the first one standing, D161).
                ok = [s_ for s_ in row["meshes"] if s_["converged"]] if row["converged"] else []
                st = ok[-1] if ok else row["meshes"][-1] if row["meshes"] else None
                if st is not None:
                    st = dict(st, iterations=sum(s_["iterations"] for s_ in row["meshes"]),
                              wall_s=sum(s_["wall_s"] for s_ in row["meshes"]))
                if st is None:
                    cells.append("no solve")
                elif not st["converged"]:
                    cells.append(f"not converged ({st['termination']}): {st['iterations']} / "
                                 f"{st['wall_s']:.1f} s / {st['final_mass_kg']:.3f} kg")
                else:
                    cells.append(f"{st['iterations']} / {st['wall_s']:.1f} s / "
                                 f"{st['final_mass_kg']:.3f} kg / {yes(st['certified'])}")
            results["flat"].append({"d_max": paper[1], **pair})
            verified = pair["after"].get("verified")
            md.append(f"| {paper[1]} | {cells[0]} | {cells[1]} | "
                      f"{'yes' if verified else 'NO' if verified is not None else '-'} |")
            print(md[-1], flush=True)
        md.append("")
    if "mesh" in parts:
        for dmax in a.mesh_dmax.split(","):
            label = "no d_max" if dmax == "none" else f"d_max = {dmax} AU"
            md += [f"## Mesh (beta0 = 0.05, {label}): 20, then {a.mesh_refine} segments", "",
                   "Each mesh starts from the previous optimum (`--refine "
                   f"{a.mesh_refine}`). Before: the primal point only at mu_init 1e-4 "
                   "(`--refine-start primal --refine-barrier 1e-4`); after: its multipliers "
                   "moved too, mu_init 1e-8 (the defaults, D160).", "",
                   "| segments | before: iterations / time / m_f / certified | after: "
                   "iterations / time / m_f / certified |", "|---|---|---|"]
            pair = {}
            for how, extra in (("before", ["--refine-start", "primal", "--refine-barrier",
                                           "1e-4"]), ("after", [])):
                args = ["--beta0", "0.05", "--refine", a.mesh_refine, *extra]
                if dmax != "none":
                    args += ["--dmax", dmax]
                pair[how] = run(a.sailtraj, a.out_dir, f"mesh_dmax{dmax}_{how}", args)
            results["mesh"].append({"d_max": dmax, **pair})
            segs = [20] + [int(n) for n in a.mesh_refine.split(",")]

            def cell(row, n):
                st = [s_ for s_ in row["meshes"] if s_["segments"] == n]
                if not st:
                    return "-"
                st = st[-1]
                if not st["converged"]:
                    return (f"not converged ({st['termination']}): {st['iterations']} / "
                            f"{st['wall_s']:.1f} s / {st['final_mass_kg']:.3f} kg")
                # The file's steps carry the mass to every digit (the log's line to 1 g).
                full = [s_ for s_ in row.get("steps", []) if s_["segments"] == n]
                mass = (f"{full[-1]['final_mass_kg']:.6f}" if full
                        else f"{st['final_mass_kg']:.3f}")
                return (f"{st['iterations']} / {st['wall_s']:.1f} s / {mass} kg / "
                        f"{yes(st['certified'])}")
            for n in segs:
                md.append(f"| {n} | {cell(pair['before'], n)} | {cell(pair['after'], n)} |")
            md.append("")
            for how in ("before", "after"):
                row = pair[how]
                if row["converged"]:
                    md.append(f"{how}: final ({row['segments']} segments) re-propagated m_f "
                              f"{row['final_mass_kg']:.4f} kg, d {row['min_d_au']:.6f}..."
                              f"{row['max_d_au']:.6f} AU, peak thrust "
                              f"{row['peak_thrust_mN']:.1f} mN, {row['iterations']} iterations "
                              f"in all, {row['wall_s']:.1f} s wall, verified: "
                              f"{yes(row['verified'])}.")
                else:
                    md.append(f"{how}: not converged ({row['wall_s']:.1f} s wall).")
                md.append("")
            print("\n".join(md[-12:]), flush=True)
    text = "\n".join(md) + "\n"
    print(text)
    if a.out_json:
        a.out_json.write_text(json.dumps(results, indent=1) + "\n")
    if a.out_md:
        a.out_md.write_text(text)


if __name__ == "__main__":
    main()
