#!/usr/bin/python3
"""Throughput of the 160-guess study: runs `sailtraj batch` (rate limit on and off) and
records where the wall time goes.

Per study: wall time, counts per stage (perigee / HEO / spacecraft 2, verified), the
quickest verified transfers, and the design time summed per final stage (how far a guess
got), per outcome (converged or failed solves), per continuation stage (rate, geo, perigee,
heo, altitude, spacecraft 2) and per component (initial guess, Jacobian, factorization,
linear solves, line search / trust-region trials, mesh refinement, trims, the altitude
check's re-propagations, verification, spacecraft 2). Component times are summed over the
guesses, so with --jobs 2 they add up to about twice the wall time.

  /usr/bin/python3 bench/study_throughput.py --sailtraj build/sailtraj --sso out/sso.json \\
      --out-json bench/results/study_throughput.json --out-md bench/results/study_throughput.md

`--from DIR[,DIR]` summarises finished batch folders instead of running (mode read from the
folder name: a name containing 'norate' or 'no-rate' is the no-rate study).
"""
import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time

# Column headings of the component table ("guess" is the LOSL guess propagation, not an id).
COMPONENT_HEADINGS = {"guess": "initial guess"}
COMPONENTS = ["guess", "jacobian", "factorization", "linear_solve", "line_search", "refine",
              "trim", "altitude_check", "verify", "pair"]


def read_records(folder):
    path = os.path.join(folder, "results.jsonl")
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def summarise(records, wall_s, mode):
    """Counts and time splits of one study's records."""
    def verified(r, key):
        return bool(r.get(key))
    perigee = [r for r in records if verified(r, "perigee_verified")]
    heo = [r for r in records if verified(r, "heo_verified")]
    pair = [r for r in records if verified(r, "sc2_verified")]
    out = {
        "mode": mode,
        "guesses": len(records),
        "wall_s": wall_s,
        "counts": {"perigee": len(perigee), "heo": len(heo), "sc2": len(pair)},
        "quickest_perigee_days": min((r["transfer_days"] for r in perigee
                                      if "transfer_days" in r), default=None),
        "design_s_total": sum(r.get("wall_s", 0.0) for r in records),
    }
    by_stage = {}
    for r in records:
        entry = by_stage.setdefault(r.get("stage", "none"), {"guesses": 0, "wall_s": 0.0})
        entry["guesses"] += 1
        entry["wall_s"] += r.get("wall_s", 0.0)
    out["by_final_stage"] = by_stage
    timed = [r for r in records if "time_s" in r]
    if timed:
        comp = {c: sum(r["time_s"].get(c, 0.0) for r in timed) for c in COMPONENTS}
        comp["other"] = sum(r.get("wall_s", 0.0) for r in timed) - sum(comp.values())
        out["by_component_s"] = comp
        out["by_outcome_s"] = {k: sum(r["time_s"].get(k, 0.0) for r in timed)
                               for k in ("converged_solves", "failed_solves")}
        stages = {}
        for r in timed:
            for k, v in r.get("stage_s", {}).items():
                stages[k] = stages.get(k, 0.0) + v
        out["by_continuation_stage_s"] = stages
    # A guess that took the design of an earlier guess with the same problem (same_problem_as)
    # counts, but its iterations are that guess's: summed once.
    out["repeats"] = sum(1 for r in records if "same_problem_as" in r)
    out["iterations"] = sum(sum(r.get("iterations", {}).values()) for r in records
                            if "same_problem_as" not in r)
    return out


def run_study(args, mode, folder):
    cmd = [args.sailtraj, "batch", "--sso", args.sso, "--jobs", str(args.jobs), "--out", folder]
    if mode == "no-rate":
        cmd.append("--no-rate-limit")
    if args.guesses:
        cmd += ["--guesses", args.guesses]
    print("running:", " ".join(cmd), file=sys.stderr, flush=True)
    t0 = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=sys.stderr, text=True)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        raise SystemExit(f"study_throughput: sailtraj batch exited {proc.returncode}")
    return wall


def markdown(doc):
    lines = [f"# Study throughput ({doc['label']})", "",
             f"{doc['date']}, commit {doc['commit']}, {doc['machine']}, jobs {doc['jobs']}. "
             "Component and outcome times are summed over the guesses [s].", ""]
    lines += ["| study | wall [s] | perigee / HEO / sc2 | quickest perigee [days] | iterations |"
              " converged solves [s] | failed solves [s] |", "|---|---|---|---|---|---|---|"]
    for s in doc["studies"]:
        c = s["counts"]
        o = s.get("by_outcome_s", {})
        q = s["quickest_perigee_days"]
        lines.append(f"| {s['mode']} | {s['wall_s']:.0f} | {c['perigee']} / {c['heo']} / "
                     f"{c['sc2']} | {q:.2f} | {s['iterations']} | "
                     f"{o.get('converged_solves', float('nan')):.0f} | "
                     f"{o.get('failed_solves', float('nan')):.0f} |" if q is not None else
                     f"| {s['mode']} | {s['wall_s']:.0f} | {c['perigee']} / {c['heo']} / "
                     f"{c['sc2']} | - | {s['iterations']} | - | - |")
    for s in doc["studies"]:
        if "by_component_s" not in s:
            continue
        lines += ["", f"## {s['mode']}: time per component and per final stage [s]", "",
                  "| " + " | ".join(COMPONENT_HEADINGS.get(k, k) for k in s["by_component_s"])
                  + " |",
                  "|" + "---|" * len(s["by_component_s"]),
                  "| " + " | ".join(f"{v:.0f}" for v in s["by_component_s"].values()) + " |", "",
                  "| final stage | guesses | design time [s] |", "|---|---|---|"]
        for k, v in sorted(s["by_final_stage"].items()):
            lines.append(f"| {k} | {v['guesses']} | {v['wall_s']:.0f} |")
        lines += ["", "| continuation stage | solve time [s] |", "|---|---|"]
        for k, v in sorted(s["by_continuation_stage_s"].items()):
            lines.append(f"| {k} | {v:.0f} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sailtraj", default="build/sailtraj", help="the sailtraj executable")
    ap.add_argument("--sso", help="target orbit file (sailtraj.orbit.v1)")
    ap.add_argument("--jobs", type=int, default=2, help="worker threads of each batch")
    ap.add_argument("--modes", default="rate,no-rate", help="studies to run: rate, no-rate")
    ap.add_argument("--guesses", default="", help="guess list (default: all 160)")
    ap.add_argument("--work", default="/tmp/sailtraj_throughput", help="folder for the runs")
    ap.add_argument("--from", dest="from_dirs", default="",
                    help="summarise finished batch folders (comma-separated) instead")
    ap.add_argument("--wall", default="", help="with --from: wall times [s], comma-separated")
    ap.add_argument("--names", default="",
                    help="with --from: a name per folder for the tables (default: the mode)")
    ap.add_argument("--label", default="study", help="name of this measurement")
    ap.add_argument("--commit", default="unknown")
    ap.add_argument("--out-json", default="")
    ap.add_argument("--out-md", default="")
    args = ap.parse_args()
    if args.jobs < 1:
        ap.error(f"--jobs: {args.jobs} must be at least 1")
    studies = []
    if args.from_dirs:
        dirs = args.from_dirs.split(",")
        walls = [float(w) for w in args.wall.split(",")] if args.wall else [None] * len(dirs)
        if len(walls) != len(dirs):
            ap.error(f"--wall: {len(walls)} values for {len(dirs)} folders")
        names = args.names.split(",") if args.names else [None] * len(dirs)
        if len(names) != len(dirs):
            ap.error(f"--names: {len(names)} names for {len(dirs)} folders")
        for d, w, label in zip(dirs, walls, names):
            name = os.path.basename(os.path.normpath(d))
            mode = "no-rate" if ("norate" in name or "no-rate" in name) else "rate"
            records = read_records(d)
            study = summarise(records, w if w is not None else float("nan"), mode)
            if label:
                study["mode"] = f"{label} ({mode})"
            studies.append(study)
    else:
        if not args.sso:
            ap.error("--sso: the target orbit file is required to run the studies")
        modes = [m for m in args.modes.split(",") if m]
        for m in modes:
            if m not in ("rate", "no-rate"):
                ap.error(f"--modes: unknown study '{m}' (rate, no-rate)")
        for m in modes:
            folder = os.path.join(args.work, m)
            if os.path.exists(os.path.join(folder, "results.jsonl")):
                os.remove(os.path.join(folder, "results.jsonl"))
            wall = run_study(args, m, folder)
            studies.append(summarise(read_records(folder), wall, m))
    doc = {"label": args.label, "commit": args.commit, "jobs": args.jobs,
           "machine": f"{platform.node()} ({os.cpu_count()} hardware threads)",
           "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
           "studies": studies}
    text = json.dumps(doc, indent=1)
    if args.out_json:
        with open(args.out_json, "w") as f:
            f.write(text + "\n")
    if args.out_md:
        with open(args.out_md, "w") as f:
            f.write(markdown(doc))
    print(markdown(doc))


if __name__ == "__main__":
    main()
