"""The command line, ``python3 -m sailtraj.study``: flags (or a study file) to a study, run or
summarised; exit status 0 when every task is recorded, 2 for bad input, 1 when stopped.
"""

import argparse
import datetime
import json
import pathlib
import signal
import sys

from .dask_runner import run
from .spec import load_study, make_study
from .summary import format_summary, summarize


def _parse_values(text):
    """'0.08,0.09' -> [0.08, 0.09]; '[[3],[4]]' -> [[3], [4]]; 'pi,0' -> ['pi', 0]."""
    text = text.strip()
    if text.startswith("["):
        try:
            v = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"'{text}' is not a JSON list ({e})") from None
        return v
    values = []
    for item in text.split(","):
        item = item.strip()
        try:
            values.append(json.loads(item))
        except json.JSONDecodeError:
            values.append(item)  # a bare word: a string ("pi")
    return values if text else []


def _parser():
    p = argparse.ArgumentParser(
        prog="python3 -m sailtraj.study",
        description="Runs a parameter sweep of the transfer design (each guess of each sweep "
        "point as `sailtraj batch` runs it) on Dask distributed, writing OUT/results.jsonl (one "
        "JSON record per task: the batch's fields plus task, sweep and the sweep keys), the "
        "solution files, OUT/study.json and OUT/summary.json, and printing the counts per stage "
        "and per sweep value.",
        epilog="Example: python3 -m sailtraj.study --set a0=0.08,0.09,0.1 --guesses 0-159 "
        "--out a0-study. Exit status: 0 when every task is recorded (a failed design is a "
        "result), 2 for bad input (nothing is started or written), 1 when the study stopped "
        "(interrupted, or the cluster went away); --resume continues it.")
    p.add_argument("study", nargs="?", help="study file (sailtraj.study.v1; flags override it)")
    p.add_argument("--mission", metavar="FILE", help="mission file (sailtraj.mission.v1); "
                   "default: the study file's, else the paper's mission")
    p.add_argument("--guesses", metavar="LIST",
                   help="guess ids, e.g. '0-159' or '5,45-47' (default: the mission's grid)")
    p.add_argument("--set", metavar="FIELD=VALUES", action="append", default=[],
                   help="sweep a mission field over comma-separated JSON values, e.g. "
                   "a0=0.08,0.09,0.1 or path_constraints.rate_limit=true,false or "
                   "'guess_grid.windows_pi=[[3],[4]]' (repeat for a product)")
    p.add_argument("--no-pair", action="store_true", help="skip spacecraft 2")
    p.add_argument("--time-limit", type=float, metavar="S",
                   help="per-task wall-time limit [s]; a task past it is recorded as 'timeout' "
                   "(default: none)")
    p.add_argument("--out", metavar="DIR", help="output folder (created)")
    p.add_argument("--resume", action="store_true",
                   help="continue the study in DIR: skip the tasks DIR/results.jsonl records")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="an existing Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: an "
                   "embedded LocalCluster; docs/distributed.md)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes of the embedded cluster (default: one per core)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or per-task lines")
    p.add_argument("--summarize", metavar="DIR",
                   help="print the counts of an existing study folder and exit")
    return p


def main(argv=None):
    p = _parser()
    a = p.parse_args(argv)

    def bad(msg):
        p.exit(2, f"{p.prog}: error: {msg}\n")

    if a.summarize:
        if not (pathlib.Path(a.summarize) / "results.jsonl").exists():
            bad(f"--summarize: '{a.summarize}' holds no results.jsonl")
        print(format_summary(summarize(a.summarize)))
        return 0
    if not a.out:
        bad("--out: give the output folder")
    if a.workers is not None and a.workers < 1:
        bad(f"--workers: value {a.workers} must be >= 1")
    if a.workers is not None and a.scheduler:
        bad("--workers: only for the embedded cluster, not with --scheduler")
    try:
        sweep = None
        if a.set:
            sweep = {}
            for item in a.set:
                field, eq, values = item.partition("=")
                if not eq or not field:
                    raise ValueError(f"--set: '{item}' is not FIELD=VALUES")
                try:
                    sweep[field.strip()] = _parse_values(values)
                except ValueError as e:
                    raise ValueError(f"--set {field}: {e}") from None
        overrides = dict(mission=a.mission, guesses=a.guesses, sweep=sweep,
                         pair=False if a.no_pair else None, time_limit_s=a.time_limit)
        if a.study:
            study = load_study(a.study, **overrides)
        else:
            study = make_study(**{k: v for k, v in overrides.items() if v is not None})
    except ValueError as e:
        bad(str(e))
    started = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")

    def stop(signum, frame):  # SIGTERM (a batch system's stop) as Ctrl-C: close the cluster
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    try:
        summary = run(study, a.out, scheduler=a.scheduler, workers=a.workers, resume=a.resume,
                      progress=not a.quiet)
    except ValueError as e:
        bad(str(e))
    except KeyboardInterrupt:
        print(f"{p.prog}: interrupted; the finished tasks are recorded, --resume continues the "
              f"study in {a.out}",
              file=sys.stderr)
        return 1
    except OSError as e:
        print(f"{p.prog}: {e}; --resume continues the study in {a.out}", file=sys.stderr)
        return 1
    print(f"study: {summary['records']} tasks recorded in {a.out}, started {started}, "
          f"{summary.get('wall_s', 0):.1f} s wall")
    print(format_summary(summary))
    if summary.get("unrecorded"):
        print(f"{p.prog}: {summary['unrecorded']} tasks were not run (the cluster went away); "
              f"--resume runs them", file=sys.stderr)
        return 1
    return 0
