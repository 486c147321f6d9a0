#!/usr/bin/python3
"""Ceriotti & McInnes (2011) Tables 1 and 2 and the mesh study through `sailtraj pole-sitter`,
every optimum checked by `sailtraj verify`. Writes a JSON and a Markdown table next to the
paper's figures.

  pole_sitter_tables.py --sailtraj build/sailtraj --out-dir DIR [--only table2,table1,mesh]
                        [--out-json F] [--out-md F]

DIR keeps each row's solution (sailtraj.polesitter.v1) and log. The masses reported are the
re-propagated ones (`verify`'s final_mass_kg: DOP853 under the solution's own controls with
the mass flow -|T| / v_e); the transcription's own m(tf) is given beside them. Wall times are
single runs on a shared machine.
"""
import argparse
import json
import pathlib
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
    row = {"name": name, "args": args, "wall_s": wall, "converged": r.returncode == 0}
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
    p.add_argument("--only", default="table2,table1,mesh")
    p.add_argument("--mesh-dmax", default="none",
                   help="d_max of the mesh study [AU] or none (default: the unconstrained optimum, "
                        "whose short summer thrust arc 20 segments resolve worst)")
    p.add_argument("--out-json", type=pathlib.Path)
    p.add_argument("--out-md", type=pathlib.Path)
    a = p.parse_args()
    parts = set(a.only.split(","))
    if parts - {"table2", "table1", "mesh"}:
        sys.exit(f"pole_sitter_tables.py: --only: unknown part(s) {parts - {'table2', 'table1', 'mesh'}}")
    a.out_dir.mkdir(parents=True, exist_ok=True)
    results = {"table2": [], "table1": [], "mesh": []}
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
    if "mesh" in parts:
        label = "no d_max" if a.mesh_dmax == "none" else f"d_max = {a.mesh_dmax} AU"
        md += [f"## Mesh (beta0 = 0.05, {label}): 20, then 60, then 120 segments", "",
               "Each mesh starts from the previous optimum (`--refine 60,120`).", "",
               "| segments | m_f [kg] | iterations | time [s] |", "|---|---|---|---|"]
        args = ["--beta0", "0.05", "--refine", "60,120"]
        if a.mesh_dmax != "none":
            args += ["--dmax", a.mesh_dmax]
        row = run(a.sailtraj, a.out_dir, f"mesh_dmax{a.mesh_dmax}", args)
        results["mesh"].append(row)
        if row["converged"]:
            last = {}
            for s_ in row["steps"]:
                last[s_["segments"]] = s_
            for n, s_ in sorted(last.items()):
                md.append(f"| {n} | {s_['final_mass_kg']:.3f} | {s_['iterations']} | "
                          f"{s_['wall_s']:.0f} |")
            md.append("")
            md.append(f"Final ({row['segments']} segments): re-propagated m_f "
                      f"{row['final_mass_kg']:.3f} kg, d {row['min_d_au']:.6f}..."
                      f"{row['max_d_au']:.6f} AU, peak thrust {row['peak_thrust_mN']:.1f} mN, "
                      f"verified: {row['verified']}.")
        else:
            md.append("| not converged | | | |")
            md.append("")
            md.append("```\n" + row.get("log", "")[-1500:] + "\n```")
        md.append("")
    text = "\n".join(md) + "\n"
    print(text)
    if a.out_json:
        a.out_json.write_text(json.dumps(results, indent=1) + "\n")
    if a.out_md:
        a.out_md.write_text(text)


if __name__ == "__main__":
    main()
