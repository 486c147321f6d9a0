"""The Dask driver: runs a study's tasks on a cluster and records them as they complete.

:func:`run` sends the jobs (one per problem of a sweep point, the target orbits made once per
setting) to a given client, an existing scheduler or the :func:`embedded_cluster`, writes each
finished task's record and files, and returns the summary. Dask is imported here only when a
study runs.
"""

import json
import os
import pathlib
import sys
import time

from .results_file import NOT_DESIGNED, _json_safe, _ResultsFile, _write_atomically, read_records
from .spec import Study
from .summary import summarize
from .task import make_orbit, point_folder, point_label, problem_groups, run_problem_task, run_task

# A task involved in this many worker deaths is recorded as failed (the embedded cluster's
# scheduler allows this many minus one; see docs/distributed.md for an external one).
WORKER_DEATHS = 3


def _failure_reason(exc):
    name = type(exc).__name__
    if name == "KilledWorker":
        return (f"failed: the task's worker process died {WORKER_DEATHS} times while running it "
                f"(KilledWorker: {exc})")
    if name == "CancelledError":
        return "cancelled: the scheduler or the cluster went away"
    return f"{name}: {exc}"


def embedded_cluster(workers=None):
    """The default cluster: a LocalCluster of `workers` worker processes (default: one per
    core) of one thread each, whose scheduler gives each worker one task at a time
    (worker-saturation 1.0: no task waits behind a long one on a busy worker, and a worker's
    death involves only the task it runs) and records a task as failed after WORKER_DEATHS
    worker deaths. Close it when done."""
    import dask
    from distributed import LocalCluster
    n = workers or os.cpu_count() or 1
    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                            dashboard_address=None,
                            scheduler_kwargs={"allowed_failures": WORKER_DEATHS - 1})


def _progress_bar(total, initial, enabled):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # python3-tqdm missing: the per-task lines remain
        return None
    return tqdm(total=total, initial=initial, unit="task", file=sys.stderr, dynamic_ncols=True,
                desc="study")


def run(study, out, *, client=None, scheduler=None, workers=None, resume=False, progress=True,
        log=None, task=None):
    """Runs a study (see the module's docstring) into folder `out`; returns summarize(out).

    client: a distributed.Client to use; else scheduler 'tcp://HOST:PORT' connects to an
    existing cluster; else an embedded LocalCluster of `workers` single-threaded processes
    (default: one per core). resume: keep out/results.jsonl and run only the tasks it does not
    record (the study must be the same as the one recorded in out/study.json). progress: a
    progress bar on stderr; log: called with one line per finished task (None: printed with
    the bar when progress is on). task: the function run per task (tests only); by default
    the guesses of a point that pose one problem run as one run_problem_task job (D96).
    """
    if not isinstance(study, Study):
        raise ValueError("study: give a Study from make_study() or load_study()")
    out = pathlib.Path(out)
    results = out / "results.jsonl"
    spec_file = out / "study.json"
    if resume:
        if spec_file.exists():
            recorded = json.loads(spec_file.read_text())
            for field in ("mission", "guesses", "sweep", "pair", "time_limit_s"):
                if recorded.get(field) != study.spec.get(field):
                    raise ValueError(f"resume: {out} holds a different study (field '{field}' "
                                     f"differs from {spec_file})")
    elif results.exists() and results.stat().st_size > 0:
        raise ValueError(f"out: {results} exists: resume=True (--resume) continues that study; "
                         f"or choose another folder")
    out.mkdir(parents=True, exist_ok=True)
    if not spec_file.exists() or not resume:
        _write_atomically(spec_file, json.dumps(study.spec, indent=2) + "\n")
    done = {r.get("task") for r in read_records(results, repair=True)}
    # Guess-major: every sweep point's guess K before any point's guess K + 1, so that a
    # study stopped part-way has compared its sweep values on the same guesses.
    todo = sorted((t for t in study.tasks if t.key not in done),
                  key=lambda t: (study.guesses.index(t.guess), t.point_index))
    skipped = len(study.tasks) - len(todo)
    bar = _progress_bar(len(study.tasks), skipped, progress)

    def say(line):
        if log is not None:
            log(line)
        elif bar is not None:
            bar.write(line, file=sys.stderr)
        elif progress:
            print(line, file=sys.stderr)

    say(f"sailtraj.study: {len(study.tasks)} tasks ({len(study.points)} sweep points x "
        f"{len(study.guesses)} guesses), {skipped} already recorded -> {results}")
    if not todo:
        if bar is not None:
            bar.close()
        return summarize(out)

    own_cluster = own_client = None
    if client is None:
        from distributed import Client
        if scheduler:
            own_client = client = Client(scheduler)
        else:
            own_cluster = embedded_cluster(workers)
            own_client = client = Client(own_cluster)
    task_fn = task or run_task
    writer = _ResultsFile(results)
    failed = lost = 0
    orbits = {}
    t0 = time.monotonic()
    try:
        from distributed import as_completed
        # Target orbits: one per distinct setting, made on the cluster (or read here when the
        # mission names a file, which the workers may not see) and shared by its tasks.
        orbit_of_point = []
        for p, m in zip(study.points, study.missions):
            doc = json.loads(m.to_json())
            key = json.dumps({"a0": doc.get("a0"), "target_orbit": doc.get("target_orbit")},
                             sort_keys=True)
            if key not in orbits:
                if doc.get("target_orbit", {}).get("file"):
                    orbits[key] = client.scatter(m.target_orbit(), broadcast=False)
                else:
                    orbits[key] = client.submit(make_orbit, m, pure=False,
                                                key=f"sailtraj-orbit-{len(orbits)}-{os.getpid()}"
                                                    f"-{time.time_ns()}")
            orbit_of_point.append((orbits[key], doc.get("target_orbit", {}).get("file", "")))
        # Jobs: with the default task, one per problem of a point (its guesses in one list,
        # D96); with a caller's task function, one per task.
        jobs = []
        if task is None:
            by_point = {}
            for t in todo:
                by_point.setdefault(t.point_index, []).append(t)
            group_futures = {
                p: client.submit(problem_groups, orbit_of_point[p][0], study.missions[p],
                                 [t.guess for t in ts], pure=False)
                for p, ts in by_point.items()}
            for p, ts in by_point.items():
                of_guess = {t.guess: t for t in ts}
                try:
                    groups = group_futures[p].result()
                except Exception:  # noqa: BLE001 -- e.g. no target orbit: each task says why
                    groups = [[t.guess] for t in ts]
                for group in groups:
                    jobs.append([of_guess[g] for g in group])
            rank = {t.key: k for k, t in enumerate(todo)}
            jobs.sort(key=lambda ts: rank[ts[0].key])
        else:
            jobs = [[t] for t in todo]
        futures = {}
        for ts in jobs:
            t = ts[0]
            orbit, orbit_file = orbit_of_point[t.point_index]
            args = (orbit, study.missions[t.point_index])
            rest = (study.pair, study.time_limit_s, point_folder(t.point), orbit_file or "")
            if task is None:
                f = client.submit(run_problem_task, *args, [u.guess for u in ts], *rest,
                                  pure=False)
            else:
                f = client.submit(task_fn, *args, t.guess, *rest, pure=False)
            futures[f] = ts
        for f in as_completed(list(futures)):
            ts = futures.pop(f)
            try:
                results = f.result()
                if task is not None:
                    results = [results]
                error = None
            except Exception as e:  # noqa: BLE001 -- a task's failure is its record
                results, error = [None] * len(ts), e
            for t, r in zip(ts, results):
                rec = {"task": t.key, "id": t.guess, "sweep": t.point}
                rec.update(t.point)
                if error is None:
                    for name, text in r["files"]:
                        _write_atomically(out / name, text)
                    rec.update(r["record"])
                    rec["wall_s"] = r["wall_s"]
                    line = f"guess {t.guess}: {r['outcome']}"
                elif type(error).__name__ == "CancelledError":
                    # The scheduler went away, not the task: left for --resume, not recorded.
                    lost += 1
                    say(f"guess {t.guess}: not run ({_failure_reason(error)})")
                    continue
                else:
                    rec.update({"stage": "failed" if type(error).__name__ == "KilledWorker"
                                else "error", "reason": _failure_reason(error)})
                    line = f"guess {t.guess}: {rec['stage']}: {rec['reason']}"
                if rec["stage"] in NOT_DESIGNED:
                    failed += 1
                writer.append(_json_safe(rec))
                if bar is not None:
                    bar.set_postfix(failed=failed, refresh=False)
                    bar.update(1)
                where = f"{point_label(t.point)}: " if t.point else ""
                say(f"{where}{line} ({time.monotonic() - t0:.1f} s elapsed)")
            f.release()
    finally:
        writer.close()
        if bar is not None:
            bar.close()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    summary = summarize(out)
    summary["wall_s"] = time.monotonic() - t0
    summary["unrecorded"] = lost
    summary["target_orbits"] = len(orbits)  # made (or read) in this run, one per distinct setting
    _write_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary
