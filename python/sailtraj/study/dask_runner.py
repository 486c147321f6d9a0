"""The Dask driver: runs a study's tasks on a cluster and records them as they complete.

:func:`run` sends the jobs (one per problem of a sweep point, the target orbits made once per
setting) to a given client, an existing scheduler or the :func:`embedded_cluster`, at most one
per worker thread at a time, writes each finished task's record and files, and returns the
summary. It counts, per job, the worker deaths that came while the job ran (a job reports its
start through the scheduler's event log, and the scheduler logs each worker's removal with
the tasks it held): such a job runs again, up to WORKER_DEATHS deaths, and its records say
how many times it ran and why (``attempts``, ``retries``). Dask is imported here only when a
study runs.
"""

import json
import os
import pathlib
import queue
import sys
import time
import uuid

from .results_file import NOT_DESIGNED, _json_safe, _ResultsFile, _write_atomically, read_records
from .spec import Study
from .summary import summarize
from .task import make_orbit, point_folder, point_label, problem_groups, run_problem_task, \
    run_reporting_start, run_task

# A task whose worker process dies this many times while running it is recorded as failed;
# deaths while it only waited on a worker are not counted (docs/distributed.md, "Faults").
WORKER_DEATHS = 3

# The reasons of a record's retries: the job had reported its start on the worker that died;
# or nothing had (the death came as the job started), see _charged.
RAN = "worker died while running"
UNREPORTED = "worker died as the task started, before it reported its start"


def _failure_reason(exc, worker=None):
    name = type(exc).__name__
    if exc is None or name == "KilledWorker":
        last = f"KilledWorker: {exc}" if exc is not None else f"KilledWorker; the last: {worker}"
        return (f"failed: the task's worker process died {WORKER_DEATHS} times while running it "
                f"({last})")
    if name == "CancelledError":
        return "cancelled: the scheduler or the cluster went away"
    return f"{name}: {exc}"


def _retries_text(retries):
    deaths = sum(r["reason"] in (RAN, UNREPORTED) for r in retries)
    return f"its worker died under it {deaths} time{'s' if deaths != 1 else ''}"


class _Job:
    """One job (the tasks of one problem, or one task) on its way through the cluster: its
    current Dask key and future, the runs that reported their start, {(key, worker): (pid,
    scheduler time)}, and the runs lost to a worker's death, in order (a record's retries)."""

    def __init__(self, tasks, fn, args):
        self.tasks, self.fn, self.args = tasks, fn, args
        self.key = self.future = None
        self.started = {}
        self.retries = []

    def attempts(self, failed=False):
        """The runs: each lost one, and the one that finished (none when it failed; none at
        all when it was never sent, its target orbit not made)."""
        if self.key is None:
            return 0
        return len(self.retries) + (0 if failed else 1)


def _charged(address, processing, in_flight):
    """[(key, job)]: the jobs charged with the death of worker `address`, which held the tasks
    `processing`. Those of the jobs in_flight ({key: job}) that had reported their start there
    (they were running; at one job per worker thread, the worker's own); when none had and the
    worker held nothing else, every job it held (the death came as they started). A job that
    only waited there is not charged: the scheduler sends it elsewhere."""
    ours = [(k, in_flight[k]) for k in processing if k in in_flight]
    running = [(k, j) for k, j in ours if (k, address) in j.started]
    if running:
        return running
    return ours if ours and len(ours) == len(processing) else []


def _worker_threads(client):
    """The cluster's worker threads now (at least 1: jobs wait for a worker to join)."""
    try:
        return max(1, sum(client.nthreads().values()))
    except Exception:  # noqa: BLE001 -- the scheduler going away is handled by the caller
        return 1


def embedded_cluster(workers=None):
    """The default cluster: a LocalCluster of `workers` worker processes (default: one per
    core) of one thread each. Its scheduler queues root tasks at one per worker thread
    (worker-saturation 1.0) and fails a task after WORKER_DEATHS deaths of workers that held
    it (allowed-failures WORKER_DEATHS - 1); run() itself keeps one job per worker thread in
    flight and counts only the deaths while a job ran (docs/distributed.md). Close it when
    done."""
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
    counts = {"failed": 0, "lost": 0}
    orbits = {}
    t0 = time.monotonic()
    events = queue.Queue()  # ("start" | "removed", time, msg) and ("done", future), in order
    topic = f"sailtraj-study-{uuid.uuid4().hex}"
    previous_all = None
    subscribed = False

    def record(job, results=None, error=None, reason=None):
        """Writes the records of a finished job's tasks (results: one per task, or the error
        or the failure reason of them all)."""
        for t, r in zip(job.tasks, results or [None] * len(job.tasks)):
            rec = {"task": t.key, "id": t.guess, "sweep": t.point}
            rec.update(t.point)
            if r is not None:
                for name, text in r["files"]:
                    _write_atomically(out / name, text)
                rec.update(r["record"])
                rec["wall_s"] = r["wall_s"]
                line = f"guess {t.guess}: {r['outcome']}"
            elif error is not None and type(error).__name__ == "CancelledError":
                # The scheduler went away, not the task: left for --resume, not recorded.
                counts["lost"] += 1
                say(f"guess {t.guess}: not run ({_failure_reason(error)})")
                continue
            else:
                stage = "failed" if reason or type(error).__name__ == "KilledWorker" else "error"
                rec.update({"stage": stage, "reason": reason or _failure_reason(error)})
                line = f"guess {t.guess}: {rec['stage']}: {rec['reason']}"
            rec["attempts"] = job.attempts(failed=r is None and rec["stage"] == "failed")
            rec["retries"] = [dict(x) for x in job.retries]
            if job.retries:
                line += f" (ran {rec['attempts']} times: {_retries_text(job.retries)})"
            if rec["stage"] in NOT_DESIGNED:
                counts["failed"] += 1
            writer.append(_json_safe(rec))
            if bar is not None:
                bar.set_postfix(failed=counts["failed"], refresh=False)
                bar.update(1)
            where = f"{point_label(t.point)}: " if t.point else ""
            say(f"{where}{line} ({time.monotonic() - t0:.1f} s elapsed)")

    try:
        from dask.utils import funcname
        # Target orbits: one per distinct setting, made on the cluster (or read here when the
        # mission names a file, which the workers may not see), fetched, and given to its
        # tasks as a plain argument: a task with no dependency goes to an idle worker, where a
        # dependency would draw the scheduler to the one worker holding it (docs/distributed.md).
        orbit_of_point, made = [], {}
        for p, m in zip(study.points, study.missions):
            doc = json.loads(m.to_json())
            key = json.dumps({"a0": doc.get("a0"), "target_orbit": doc.get("target_orbit")},
                             sort_keys=True)
            if key not in made:
                if doc.get("target_orbit", {}).get("file"):
                    made[key] = m.target_orbit()
                else:
                    made[key] = client.submit(make_orbit, m, pure=False,
                                              key=f"sailtraj-orbit-{len(made)}-{os.getpid()}"
                                                  f"-{time.time_ns()}")
            orbit_of_point.append((key, doc.get("target_orbit", {}).get("file", "")))
        for key, value in made.items():
            try:
                orbits[key] = (value.result() if hasattr(value, "result") else value), None
            except Exception as e:  # noqa: BLE001 -- e.g. no such orbit: its tasks say why
                orbits[key] = None, e
            if hasattr(value, "release"):
                value.release()
        # Jobs: with the default task, one per problem of a point (its guesses in one list,
        # D96); with a caller's task function, one per task.
        groups_of = []
        if task is None:
            by_point = {}
            for t in todo:
                by_point.setdefault(t.point_index, []).append(t)
            group_futures = {
                p: client.submit(problem_groups, orbits[orbit_of_point[p][0]][0],
                                 study.missions[p], [t.guess for t in ts], pure=False)
                for p, ts in by_point.items() if orbits[orbit_of_point[p][0]][1] is None}
            for p, ts in by_point.items():
                of_guess = {t.guess: t for t in ts}
                try:
                    groups = group_futures[p].result()
                except Exception:  # noqa: BLE001 -- e.g. no target orbit: each task says why
                    groups = [[t.guess] for t in ts]
                groups_of.extend([of_guess[g] for g in group] for group in groups)
            rank = {t.key: k for k, t in enumerate(todo)}
            groups_of.sort(key=lambda ts: rank[ts[0].key])
        else:
            groups_of = [[t] for t in todo]
        waiting = []
        for ts in groups_of:
            t = ts[0]
            orbit_key, orbit_file = orbit_of_point[t.point_index]
            orbit, orbit_error = orbits[orbit_key]
            rest = (study.pair, study.time_limit_s, point_folder(t.point), orbit_file or "")
            if task is None:
                job = _Job(ts, run_problem_task,
                           (orbit, study.missions[t.point_index], [u.guess for u in ts]) + rest)
            else:
                job = _Job(ts, task_fn, (orbit, study.missions[t.point_index], t.guess) + rest)
            if orbit_error is not None:
                record(job, error=orbit_error)
            else:
                waiting.append(job)

        # Each job runs as run_reporting_start(topic, ...), which logs its start under
        # `topic`; the scheduler logs every worker's removal, with the tasks it held, under
        # "all". Both arrive here in the scheduler's order, before the result of any task
        # they concern.
        # A handler of "all" the caller's client has is kept and called; one an earlier run
        # left (Client.unsubscribe_topic keeps the handler) is not.
        previous_all = getattr(client, "_event_handlers", {}).get("all")
        if getattr(previous_all, "sailtraj_study", False):
            previous_all = None

        def on_all(event):
            if isinstance(event[1], dict) and event[1].get("action") == "remove-worker":
                events.put(("removed", event[0], event[1]))
            if previous_all is not None:
                return previous_all(event)
            return None
        on_all.sailtraj_study = True

        client.subscribe_topic(topic, lambda event: events.put(("start", event[0], event[1])))
        client.subscribe_topic("all", on_all)
        subscribed = True
        in_flight = {}  # key -> job

        def submit(job):
            job.key = f"{funcname(job.fn)}-{uuid.uuid4().hex}"
            in_flight[job.key] = job
            job.future = client.submit(run_reporting_start, topic, job.fn, *job.args,
                                       key=job.key, pure=False)
            job.future.add_done_callback(lambda f: events.put(("done", f)))

        def finish(job):
            in_flight.pop(job.key, None)
            if job.future is not None:
                job.future.release()
                job.future = None

        while waiting or in_flight:
            if client.status in ("closing", "closed"):
                for job in waiting:  # the scheduler went away: left for --resume
                    counts["lost"] += len(job.tasks)
                say(f"sailtraj.study: the client closed; {sum(len(j.tasks) for j in waiting)} "
                    f"tasks not sent")
                waiting = []
                if not in_flight:
                    break
            # At most one job per worker thread in flight: none waits on a busy worker while
            # another is idle, and a worker's death finds at most the job it runs.
            room = _worker_threads(client) - len(in_flight)
            while waiting and room > 0:
                submit(waiting.pop(0))
                room -= 1
            try:
                item = events.get(timeout=1.0)
            except queue.Empty:
                continue
            if item[0] == "start":
                _, when, msg = item
                job = in_flight.get(msg.get("key"))
                if job is not None:
                    job.started[(msg["key"], msg.get("worker"))] = (msg.get("pid"), when)
            elif item[0] == "removed":
                _, when, msg = item
                address = msg.get("worker")
                for key, job in _charged(address, msg.get("processing-tasks") or (), in_flight):
                    pid, began = job.started.get((key, address), (None, None))
                    job.retries.append({
                        "reason": RAN if began is not None else UNREPORTED, "worker": address,
                        "pid": pid, "after_s": None if began is None else round(when - began, 3)})
                    guesses = ",".join(str(t.guess) for t in job.tasks)
                    say(f"guess {guesses}: worker {address} died while running it "
                        f"({len(job.retries)} of {WORKER_DEATHS})")
                    if len(job.retries) >= WORKER_DEATHS:
                        job.future.cancel()
                        finish(job)
                        record(job, reason=_failure_reason(None, address))
            else:
                f = item[1]
                job = in_flight.get(f.key)
                if job is None or job.future is not f:
                    continue  # a job already recorded (its limit reached), or resubmitted
                try:
                    out_results = f.result()
                    if task is not None:
                        out_results = [out_results]
                    error = None
                except Exception as e:  # noqa: BLE001 -- a task's failure is its record
                    out_results, error = None, e
                if error is not None and type(error).__name__ == "KilledWorker" and \
                        len(job.retries) < WORKER_DEATHS:
                    # The scheduler counts every death of a worker that held the task, also
                    # while it waited there; sailtraj counts those while it ran. Below the
                    # limit it runs again, under a new key (the scheduler's count starts anew).
                    finish(job)
                    last = getattr(getattr(error, "last_worker", None), "address", "?")
                    say(f"guess {','.join(str(t.guess) for t in job.tasks)}: the scheduler "
                        f"gave up on it (KilledWorker, last on {last}); {len(job.retries)} of "
                        f"{WORKER_DEATHS} worker deaths came while it ran, so it is sent again")
                    submit(job)
                    continue
                finish(job)
                record(job, out_results, error)
    finally:
        if subscribed and client.status == "running":
            try:
                client.unsubscribe_topic(topic)
                if previous_all is not None:
                    client.subscribe_topic("all", previous_all)
                else:
                    client.unsubscribe_topic("all")
            except Exception:  # noqa: BLE001 -- the client is going away
                pass
        writer.close()
        if bar is not None:
            bar.close()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    summary = summarize(out)
    summary["wall_s"] = time.monotonic() - t0
    summary["unrecorded"] = counts["lost"]
    summary["target_orbits"] = len(orbits)  # made (or read) in this run, one per distinct setting
    _write_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary
