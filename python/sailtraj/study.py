"""sailtraj.study: parameter sweeps of the transfer design on Dask distributed.

A study is a mission (a ``sailtraj.mission.v1`` file, dict or :class:`sailtraj.Mission`; the
paper's when none) and a sweep: guess ids times the product of any mission fields' values,
for example ::

    {"format": "sailtraj.study.v1",
     "mission": "mission.json",
     "guesses": "0-159",
     "sweep": {"a0": [0.08, 0.09, 0.1], "path_constraints.rate_limit": [true]},
     "pair": true,
     "time_limit_s": 0}

Every task is one guess of one sweep point, run exactly as ``sailtraj batch`` runs it (the
design process, verification by re-propagation, spacecraft 2). The guesses of a point that pose
the same problem (two windows of one arrival phase cut at the same flyby) go to the cluster as
one job that designs it once and records each of them from that design, as the batch does
(``same_problem_as``, zero times; docs/distributed.md). The jobs run on a Dask cluster: by default an
embedded ``LocalCluster`` of one single-threaded worker process per core, or an existing one
(``scheduler="tcp://HOST:8786"``, docs/distributed.md). The target orbit of each distinct
target-orbit setting is made once, on the cluster, and shared by that point's tasks.

The client writes DIR/results.jsonl, one JSON line per task as it completes (the batch's fields
plus ``task``, ``sweep`` and each sweep key), and the solution files beside it (in a folder per
sweep point when there is a sweep). Each line goes out in one write and is flushed to disk, so a
crash of the client leaves whole lines only; ``resume=True`` skips the tasks already recorded.

Faults: a task whose worker process dies runs again on another worker; one involved in three
worker deaths is recorded with stage ``"failed"`` and the reason; a task past ``time_limit_s``
stops at its next solver iteration and is recorded with stage ``"timeout"``; a task that raises
is recorded with stage ``"error"``. A bad study (unknown field, empty range, wrong type, a guess
outside the grid) raises ValueError naming the field before any task is sent.

Command line: ``python3 -m sailtraj.study --help``.
"""

import argparse
import copy
import datetime
import itertools
import json
import math
import os
import pathlib
import re
import signal
import sys
import time

from . import _sailtraj

FORMAT = "sailtraj.study.v1"
# A task involved in this many worker deaths is recorded as failed (the embedded cluster's
# scheduler allows this many minus one; see docs/distributed.md for an external one).
WORKER_DEATHS = 3
STAGES = ["none", "guess", "geo", "perigee", "heo", "pair"]
NOT_DESIGNED = ("failed", "timeout", "error")
_SPEC_KEYS = {"format", "mission", "guesses", "sweep", "pair", "time_limit_s"}


# ---------------------------------------------------------------------------------------------
# The study: mission, sweep, tasks


class Task:
    """One guess of one sweep point: ``key`` names it in results.jsonl."""

    def __init__(self, point_index, point, guess):
        self.point_index = point_index
        self.point = point  # {sweep key: value}
        self.guess = guess
        self.key = (point_label(point) + "/" if point else "") + f"guess={guess}"


class Study:
    """A validated study: the missions of its sweep points and its tasks.

    Build it with :func:`make_study` or :func:`load_study`; every field is checked there.
    """

    def __init__(self, spec, base_dir, points, missions, guesses):
        self.spec = spec  # the JSON form, as written to DIR/study.json
        self.base_dir = base_dir  # resolves the mission's relative target_orbit.file
        self.points = points  # [{sweep key: value}], the product of the sweep's values
        self.missions = missions  # one sailtraj.Mission per point
        self.guesses = guesses  # sorted guess ids
        self.pair = spec["pair"]
        self.time_limit_s = spec["time_limit_s"]
        self.tasks = [Task(i, p, g) for i, p in enumerate(points) for g in guesses]

    @property
    def sweep_keys(self):
        return list(self.spec["sweep"])


def point_label(point):
    """'a0=0.08,path_constraints.rate_limit=true': the point's sweep values as JSON."""
    return ",".join(f"{k}={json.dumps(v)}" for k, v in point.items())


def point_folder(point):
    """The folder of a point's solution files ('' without a sweep): its label, made safe."""
    if not point:
        return ""
    return re.sub(r"[^A-Za-z0-9._=,+-]", "_", point_label(point)) + "/"


def parse_guesses(value, count, field="guesses"):
    """'0-3,10' or [0, 1, 2] or 52 -> sorted ids within 0..count-1 (ValueError otherwise)."""
    if isinstance(value, bool):
        raise ValueError(f"{field}: {value!r} is not a guess id or a list of them")
    if isinstance(value, int):
        value = [value]
    ids = []
    if isinstance(value, str):
        for item in value.split(","):
            m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", item)
            if not m:
                raise ValueError(f"{field}: {item!r} is not a guess id or a range 'A-B'")
            a = int(m.group(1))
            b = int(m.group(2)) if m.group(2) is not None else a
            if b < a:
                raise ValueError(f"{field}: range {item!r} is empty")
            ids.extend(range(a, b + 1))
    elif isinstance(value, (list, tuple)):
        for g in value:
            if isinstance(g, bool) or not isinstance(g, int):
                raise ValueError(f"{field}: {g!r} is not an integer guess id")
            ids.append(g)
    else:
        raise ValueError(f"{field}: {value!r} is not a guess list ('0-159', [52, 53])")
    if not ids:
        raise ValueError(f"{field}: {value!r} selects no guess")
    for g in ids:
        if not 0 <= g < count:
            raise ValueError(f"{field}: guess {g} is outside the mission's grid 0..{count - 1}")
    return sorted(set(ids))


def _set_field(doc, path, value):
    """Sets a dotted mission field in a JSON dict, creating the objects on the way."""
    parts = path.split(".")
    node = doc
    for i, p in enumerate(parts[:-1]):
        child = node.get(p)
        if child is None:
            child = node[p] = {}
        if not isinstance(child, dict):
            raise ValueError(f"sweep: '{path}': mission field '{'.'.join(parts[:i + 1])}' "
                             f"is not an object")
        node = child
    node[parts[-1]] = value


def _apply_point(base, point):
    doc = copy.deepcopy(base)
    for key, value in point.items():
        _set_field(doc, key, value)
        # One sail flies both: a0 is the sail's and the generated orbit's (docs/mission-format.md).
        sso = doc.get("target_orbit", {}).get("sso") if isinstance(doc.get("target_orbit"),
                                                                   dict) else None
        if key == "a0" and isinstance(sso, dict) and "a0" in sso:
            sso["a0"] = value
        if key == "target_orbit.sso.a0" and "a0" in doc:
            doc["a0"] = value
    return doc


def _mission_doc(mission):
    """The mission as (JSON dict, base folder): a path, a dict, a Mission or None (paper)."""
    if mission is None:
        return {"format": "sailtraj.mission.v1"}, ""
    if isinstance(mission, _sailtraj.Mission):
        return json.loads(mission.to_json()), ""
    if isinstance(mission, dict):
        return copy.deepcopy(mission), ""
    if isinstance(mission, (str, os.PathLike)):
        path = pathlib.Path(mission)
        try:
            text = path.read_text()
        except OSError as e:
            raise ValueError(f"mission: cannot read '{path}': {e.strerror}") from None
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"mission: {path}: not JSON ({e})") from None
        if not isinstance(doc, dict):
            raise ValueError(f"mission: {path}: not a JSON object")
        return doc, str(path.resolve().parent)
    raise ValueError(f"mission: {mission!r} is not a file path, a dict or a sailtraj.Mission")


def make_study(mission=None, guesses=None, sweep=None, pair=True, time_limit_s=0,
               base_dir=None):
    """Validates a study and returns it (ValueError naming the field otherwise).

    mission: a sailtraj.mission.v1 path, dict or Mission (None: the paper's); guesses: '0-159',
    a list or an id (None: the mission's whole grid); sweep: {mission field: [values]}, fields
    by their dotted path in docs/mission-format.md (e.g. 'a0', 'path_constraints.rate_limit',
    'target_orbit.sso.theta_s0'); pair: spacecraft 2 for verified HEO-feasible transfers;
    time_limit_s: per-task wall-time limit [s] (0: none).
    """
    base, folder = _mission_doc(mission)
    if base_dir is not None:
        folder = str(base_dir)
    sweep = {} if sweep is None else sweep
    if not isinstance(sweep, dict):
        raise ValueError(f"sweep: {sweep!r} is not an object of field: [values]")
    for key, values in sweep.items():
        if not isinstance(key, str) or not re.fullmatch(r"[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*", key):
            raise ValueError(f"sweep: {key!r} is not a mission field path like 'a0' or "
                             f"'path_constraints.rate_limit'")
        if key in ("format", "guess", "guesses"):
            raise ValueError(f"sweep: '{key}' cannot be swept (give guesses on their own)")
        if not isinstance(values, (list, tuple)):
            raise ValueError(f"sweep: '{key}': {values!r} is not a list of values")
        if not values:
            raise ValueError(f"sweep: '{key}' has no values (an empty range)")
        if len({json.dumps(v, sort_keys=True) for v in values}) != len(values):
            raise ValueError(f"sweep: '{key}': {list(values)!r} repeats a value")
    if isinstance(pair, bool) is False:
        raise ValueError(f"pair: {pair!r} is not true or false")
    if isinstance(time_limit_s, bool) or not isinstance(time_limit_s, (int, float)) or \
            not math.isfinite(time_limit_s) or time_limit_s < 0:
        raise ValueError(f"time_limit_s: {time_limit_s!r} must be a number >= 0 [s] (0: none)")
    keys = list(sweep)
    points = [dict(zip(keys, combo)) for combo in itertools.product(*(sweep[k] for k in keys))]
    missions = []
    for point in points:
        doc = _apply_point(base, point)
        try:
            missions.append(_sailtraj.Mission.from_json(json.dumps(doc), folder))
        except ValueError as e:
            where = f"sweep point {point_label(point)}: " if point else ""
            raise ValueError(f"mission: {where}{e}") from None
    counts = {m.num_guesses for m in missions}
    ids = None
    for m in missions:
        ids = parse_guesses(f"0-{m.num_guesses - 1}" if guesses is None else guesses,
                            m.num_guesses)
    if len(counts) > 1 and guesses is None:
        raise ValueError("guesses: the sweep points have grids of different sizes "
                         f"({sorted(counts)}): give the guesses")
    spec = {"format": FORMAT, "mission": base, "guesses": ids, "sweep": dict(sweep),
            "pair": pair, "time_limit_s": float(time_limit_s)}
    return Study(spec, folder, points, missions, ids)


def load_study(path, **overrides):
    """Reads a sailtraj.study.v1 file (mission path relative to the file's folder);
    keyword arguments (mission, guesses, sweep, pair, time_limit_s) override its fields."""
    path = pathlib.Path(path)
    try:
        doc = json.loads(path.read_text())
    except OSError as e:
        raise ValueError(f"study: cannot read '{path}': {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"study: {path}: not JSON ({e})") from None
    if not isinstance(doc, dict):
        raise ValueError(f"study: {path}: not a JSON object")
    if doc.get("format") != FORMAT:
        raise ValueError(f"study: {path}: field 'format': {doc.get('format')!r} is not "
                         f"'{FORMAT}'")
    unknown = sorted(set(doc) - _SPEC_KEYS)
    if unknown:
        raise ValueError(f"study: {path}: unknown field '{unknown[0]}' (known: "
                         f"{', '.join(sorted(_SPEC_KEYS))})")
    args = {k: doc[k] for k in ("mission", "guesses", "sweep", "pair", "time_limit_s")
            if k in doc}
    if isinstance(args.get("mission"), str):
        m = pathlib.Path(args["mission"])
        args["mission"] = m if m.is_absolute() else path.resolve().parent / m
    elif isinstance(args.get("mission"), dict):
        args["base_dir"] = str(path.resolve().parent)
    args.update({k: v for k, v in overrides.items() if v is not None})
    return make_study(**args)


# ---------------------------------------------------------------------------------------------
# What runs on the workers


def make_orbit(mission):
    """The mission's target orbit (generated, or read from its file)."""
    return mission.target_orbit()


def run_task(orbit, mission, guess, pair, time_limit_s, file_prefix, orbit_file):
    """One task: sailtraj.run_guess_task plus its wall time [s]."""
    _sailtraj._keep_large_blocks_on_the_heap()  # a Dask worker's malloc setting (D99)
    t0 = time.monotonic()
    r = _sailtraj.run_guess_task(orbit, mission, guess, pair=pair, time_limit_s=time_limit_s,
                                 file_prefix=file_prefix, orbit_file=orbit_file)
    r["wall_s"] = time.monotonic() - t0
    return r


def run_problem_task(orbit, mission, guesses, pair, time_limit_s, file_prefix, orbit_file):
    """The tasks of one problem: the first guess designs it, each further guess of `guesses`
    (the same problem, same_problem_representatives) takes that design. A list of run_task
    results, one per guess, without the (unpicklable) design."""
    _sailtraj._keep_large_blocks_on_the_heap()  # a Dask worker's malloc setting (D99)
    out, design = [], None
    for guess in guesses:
        t0 = time.monotonic()
        r = _sailtraj.run_guess_task(orbit, mission, guess, pair=pair, time_limit_s=time_limit_s,
                                     file_prefix=file_prefix, orbit_file=orbit_file,
                                     same_problem=design)
        own = r.pop("design")
        if design is None:
            design = own  # None after a time limit: the next guess designs itself
        r["wall_s"] = time.monotonic() - t0
        out.append(r)
    return out


def problem_groups(orbit, mission, guesses):
    """`guesses` split into lists that pose one problem each, the first guess first, in the
    order of each list's first guess."""
    reps = _sailtraj.same_problem_representatives(orbit, mission, guesses)
    groups = {}
    for g, rep in zip(guesses, reps):
        groups.setdefault(rep, []).append(g)
    return list(groups.values())


# ---------------------------------------------------------------------------------------------
# Results: records written by the client


def read_records(path, repair=False):
    """The records of a results.jsonl (whole lines only). A torn last line (a crash mid-write)
    is left out, and with repair=True removed from the file."""
    path = pathlib.Path(path)
    if not path.exists():
        return []
    data = path.read_bytes()
    records, good = [], 0
    pos = 0
    while pos < len(data):
        end = data.find(b"\n", pos)
        if end < 0:
            break  # no newline: torn
        try:
            rec = json.loads(data[pos:end])
        except ValueError:
            break
        if not isinstance(rec, dict):
            break
        records.append(rec)
        pos = good = end + 1
    if good < len(data):
        if not repair:
            return records
        print(f"sailtraj.study: {path}: dropping a torn last line ({len(data) - good} bytes)",
              file=sys.stderr)
        with open(path, "r+b") as f:
            f.truncate(good)
            f.flush()
            os.fsync(f.fileno())
    return records


class _ResultsFile:
    """Appends whole lines: one os.write of the line and an fsync, so a crash leaves none torn
    (a torn line can only come from the disk filling, and read_records drops it)."""

    def __init__(self, path):
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def append(self, record):
        line = (json.dumps(record, allow_nan=False, default=str) + "\n").encode()
        n = os.write(self.fd, line)
        if n != len(line):
            raise OSError(f"short write to results.jsonl ({n} of {len(line)} bytes)")
        os.fsync(self.fd)

    def close(self):
        os.close(self.fd)


def _write_atomically(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _json_safe(rec):
    """NaN and infinities (a diverged design) as null, so every line is strict JSON."""
    if isinstance(rec, float):
        return rec if math.isfinite(rec) else None
    if isinstance(rec, dict):
        return {k: _json_safe(v) for k, v in rec.items()}
    if isinstance(rec, list):
        return [_json_safe(v) for v in rec]
    return rec


def _failure_reason(exc):
    name = type(exc).__name__
    if name == "KilledWorker":
        return (f"failed: the task's worker process died {WORKER_DEATHS} times while running it "
                f"(KilledWorker: {exc})")
    if name == "CancelledError":
        return "cancelled: the scheduler or the cluster went away"
    return f"{name}: {exc}"


# ---------------------------------------------------------------------------------------------
# Running a study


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


# ---------------------------------------------------------------------------------------------
# Summaries


def _rank(stage):
    return STAGES.index(stage) if stage in STAGES else -1


def _counts(records):
    c = {"tasks": len(records), "perigee": 0, "heo": 0, "pair": 0, "failed": 0, "timeout": 0,
         "error": 0, "quickest_days": None, "quickest_guess": None}
    for r in records:
        s = r.get("stage")
        if s in NOT_DESIGNED:
            c[s] += 1
        k = _rank(s)
        c["perigee"] += k >= 3
        c["heo"] += k >= 4
        c["pair"] += k >= 5
        d = r.get("transfer_days")
        if k >= 3 and isinstance(d, (int, float)) and (c["quickest_days"] is None or
                                                        d < c["quickest_days"]):
            c["quickest_days"], c["quickest_guess"] = d, r.get("id")
    return c


def summarize(out):
    """Counts of a study folder: overall, per sweep point and per value of each sweep key.

    Counts are cumulative, as the batch prints them: 'perigee' are the verified
    perigee-feasible transfers (stage perigee, heo or pair), 'heo' the verified HEO-feasible
    ones, 'pair' those with a verified spacecraft 2; failed / timeout / error count the tasks
    that ended so; quickest_days [days] and quickest_guess the quickest perigee-feasible one."""
    records = read_records(pathlib.Path(out) / "results.jsonl")
    keys = []
    for r in records:
        for k in r.get("sweep", {}):
            if k not in keys:
                keys.append(k)
    groups = {}
    for r in records:
        groups.setdefault(point_label(r.get("sweep", {})), []).append(r)
    by_value = {}
    for k in keys:
        vals = {}
        for r in records:
            if k in r.get("sweep", {}):
                vals.setdefault(json.dumps(r["sweep"][k]), []).append(r)
        by_value[k] = {v: _counts(rs) for v, rs in vals.items()}
    tasks = [r.get("task") for r in records]
    return {"folder": str(out), "records": len(records),
            "duplicates": len(tasks) - len(set(tasks)), "sweep_keys": keys,
            "total": _counts(records),
            "points": {label: _counts(rs) for label, rs in groups.items()},
            "by_value": by_value}


def format_summary(summary):
    """The summary as a text table: one row per sweep point (and per value of each key)."""
    def row(name, c):
        q = "-" if c["quickest_days"] is None else \
            f"{c['quickest_days']:.2f} (guess {c['quickest_guess']})"
        return (f"{name:<44} {c['tasks']:>5} {c['perigee']:>7} {c['heo']:>5} {c['pair']:>5} "
                f"{c['failed'] + c['timeout'] + c['error']:>6}  {q}")

    head = (f"{'sweep point':<44} {'tasks':>5} {'perigee':>7} {'heo':>5} {'pair':>5} "
            f"{'failed':>6}  quickest perigee-feasible [days]")
    lines = [head]
    for label, c in summary["points"].items():
        lines.append(row(label or "(no sweep)", c))
    if len(summary["sweep_keys"]) > 1:
        for k, vals in summary["by_value"].items():
            for v, c in vals.items():
                lines.append(row(f"{k}={v} (all points)", c))
    if len(summary["points"]) > 1:
        lines.append(row("all", summary["total"]))
    lines.append("(perigee, heo, pair: verified transfers reaching the stage, cumulative; "
                 "failed: failed, timeout or error)")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Command line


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


if __name__ == "__main__":
    from sailtraj.study import main as _main  # the module under its name, for the workers

    sys.exit(_main())
