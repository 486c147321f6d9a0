"""A study's task and what runs on the workers.

:class:`Task` is one guess of one sweep point, named in results.jsonl by its ``key``
(:func:`point_label`) and writing its solution files under :func:`point_folder`. The functions
below it are the ones the Dask driver submits: the target orbit, one task, the tasks of one
problem, and the split of a point's guesses into problems; :func:`run_reporting_start` wraps a
job so that the client learns which worker began running it (docs/distributed.md, "Faults").
"""

import json
import os
import re
import time

from .. import _sailtraj


class Task:
    """One guess of one sweep point: ``key`` names it in results.jsonl."""

    def __init__(self, point_index, point, guess):
        self.point_index = point_index
        self.point = point  # {sweep key: value}
        self.guess = guess
        self.key = (point_label(point) + "/" if point else "") + f"guess={guess}"


def point_label(point):
    """'a0=0.08,path_constraints.rate_limit=true': the point's sweep values as JSON."""
    return ",".join(f"{k}={json.dumps(v)}" for k, v in point.items())


def point_folder(point):
    """The folder of a point's solution files ('' without a sweep): its label, made safe."""
    if not point:
        return ""
    return re.sub(r"[^A-Za-z0-9._=,+-]", "_", point_label(point)) + "/"


def make_orbit(mission):
    """The mission's target orbit (generated, or read from its file)."""
    return mission.target_orbit()


def run_task(orbit, mission, guess, pair, time_limit_s, file_prefix, orbit_file):
    """One task: sailtraj.run_guess_task plus its wall time [s], without the (unpicklable)
    design."""
    _sailtraj._keep_large_blocks_on_the_heap()  # a Dask worker's malloc setting (D99)
    t0 = time.monotonic()
    r = _sailtraj.run_guess_task(orbit, mission, guess, pair=pair, time_limit_s=time_limit_s,
                                 file_prefix=file_prefix, orbit_file=orbit_file)
    r.pop("design", None)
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


def run_reporting_start(topic, fn, *args):
    """fn(*args) on a Dask worker, after logging {"key", "worker", "pid"} under `topic` in the
    scheduler's event log. The log call returns once the scheduler holds the event, so the
    client (subscribed to `topic`) knows the job began on this worker before any of its work
    can kill the worker, and can tell a death while it ran from one while it waited."""
    from distributed import get_client, get_worker  # on a worker only; the package loads no Dask
    worker = get_worker()
    get_client().log_event(topic, {"key": worker.get_current_task(), "worker": worker.address,
                                   "pid": os.getpid()})
    return fn(*args)
