#!/usr/bin/python3
"""The same study through `sailtraj batch --jobs N` and `python3 -m sailtraj.study` (an embedded
LocalCluster of N worker processes), run one after the other on the same mission and target
orbit: wall times, counts, and a record-by-record comparison (stage and transfer days of every
guess, the field sets). Writes a JSON and a Markdown summary.

  study_vs_batch.py --sailtraj build/sailtraj --mission M.json --out-dir DIR
                    [--jobs 2] [--guesses 0-159] [--out-json F] [--out-md F]
  study_vs_batch.py --from DIR --batch-wall S --study-wall S ...   (folders already run)

DIR/batch and DIR/study hold the two studies. PYTHONPATH must reach the sailtraj module
(build/python). Timings are single runs on a shared machine: run it on an idle one.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time


def records(folder):
    out = {}
    with open(folder / "results.jsonl") as f:
        for line in f:
            r = json.loads(line)
            out[r["id"]] = r
    return out


def counts(recs):
    order = ["none", "guess", "geo", "perigee", "heo", "pair"]
    rank = [order.index(r["stage"]) if r["stage"] in order else -1 for r in recs.values()]
    quick = [r["transfer_days"] for r in recs.values()
             if r["stage"] in ("perigee", "heo", "pair")]
    return {"perigee": sum(k >= 3 for k in rank), "heo": sum(k >= 4 for k in rank),
            "pair": sum(k >= 5 for k in rank), "quickest_days": min(quick) if quick else None}


def timed(cmd, log):
    t0 = time.monotonic()
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"study_vs_batch.py: {' '.join(cmd)} exited {r.returncode} (see {log})")
    return time.monotonic() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sailtraj", help="the sailtraj CLI")
    p.add_argument("--mission", help="mission file (give it a target_orbit.file: same orbit)")
    p.add_argument("--out-dir", help="folder for batch/ and study/")
    p.add_argument("--from", dest="from_dir", help="compare the studies already in this folder")
    p.add_argument("--batch-wall", type=float, help="with --from: the batch's wall time [s]")
    p.add_argument("--study-wall", type=float, help="with --from: the study's wall time [s]")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--guesses", default="0-159")
    p.add_argument("--out-json")
    p.add_argument("--out-md")
    a = p.parse_args()
    if a.from_dir:
        root = pathlib.Path(a.from_dir)
        if a.batch_wall is None or a.study_wall is None:
            p.error("--from needs --batch-wall and --study-wall")
        walls = {"batch": a.batch_wall, "study": a.study_wall}
    else:
        if not (a.sailtraj and a.mission and a.out_dir):
            p.error("give --sailtraj, --mission and --out-dir (or --from)")
        root = pathlib.Path(a.out_dir)
        root.mkdir(parents=True, exist_ok=True)
        walls = {
            "batch": timed([a.sailtraj, "batch", "--mission", a.mission, "--jobs", str(a.jobs),
                            "--guesses", a.guesses, "--out", str(root / "batch")],
                           root / "batch.log"),
            "study": timed([sys.executable, "-m", "sailtraj.study", "--mission", a.mission,
                            "--workers", str(a.jobs), "--guesses", a.guesses, "--quiet",
                            "--out", str(root / "study")], root / "study.log"),
        }
    b, s = records(root / "batch"), records(root / "study")
    differ = sorted(i for i in set(b) | set(s)
                    if i not in b or i not in s or b[i]["stage"] != s[i]["stage"]
                    or b[i].get("transfer_days") != s[i].get("transfer_days"))
    fields_b = set().union(*map(set, b.values()))
    fields_s = set().union(*map(set, s.values()))
    doc = {"host": os.uname().nodename, "jobs": a.jobs,
           "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "wall_s": walls, "ratio_study_over_batch": walls["study"] / walls["batch"],
           "task_time_sum_s": {"batch": sum(r["wall_s"] for r in b.values()),
                               "study": sum(r["wall_s"] for r in s.values())},
           "counts": {"batch": counts(b), "study": counts(s)},
           "guesses": {"batch": len(b), "study": len(s)},
           "guesses_that_differ": differ,
           "fields_only_in_study": sorted(fields_s - fields_b),
           "fields_only_in_batch": sorted(fields_b - fields_s)}
    text = json.dumps(doc, indent=2)
    print(text)
    if a.out_json:
        pathlib.Path(a.out_json).write_text(text + "\n")
    if a.out_md:
        cb, cs = doc["counts"]["batch"], doc["counts"]["study"]
        md = [f"# `sailtraj batch` and `sailtraj.study` on the same study ({doc['date']})", "",
              f"{len(b)} guesses, {a.jobs} threads / {a.jobs} worker processes, one after the "
              f"other on {doc['host']}.", "",
              "| run | wall [s] | sum of task times [s] | perigee / HEO / sc2 | quickest [days] |",
              "|---|---|---|---|---|",
              f"| batch | {walls['batch']:.1f} | {doc['task_time_sum_s']['batch']:.1f} | "
              f"{cb['perigee']} / {cb['heo']} / {cb['pair']} | {cb['quickest_days']:.4f} |",
              f"| study | {walls['study']:.1f} | {doc['task_time_sum_s']['study']:.1f} | "
              f"{cs['perigee']} / {cs['heo']} / {cs['pair']} | {cs['quickest_days']:.4f} |", "",
              f"Study / batch wall time: {doc['ratio_study_over_batch']:.3f}. Guesses whose stage "
              f"or transfer days differ: {differ or 'none'}. Fields only in the study's records: "
              f"{', '.join(doc['fields_only_in_study']) or 'none'}; only in the batch's: "
              f"{', '.join(doc['fields_only_in_batch']) or 'none'}."]
        pathlib.Path(a.out_md).write_text("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
