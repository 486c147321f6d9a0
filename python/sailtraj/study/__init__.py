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

Faults: a task whose worker process dies while running it runs again on another worker; one
whose worker dies three times while running it is recorded with stage ``"failed"`` and the
reason (a death while a task only waited on that worker does not count; every record says how
many times it ran, ``attempts``, and why, ``retries``); a task past ``time_limit_s``
stops at its next solver iteration and is recorded with stage ``"timeout"``; a task that raises
is recorded with stage ``"error"``. A bad study (unknown field, empty range, wrong type, a guess
outside the grid) raises ValueError naming the field before any task is sent.

Command line: ``python3 -m sailtraj.study --help``.
"""

# The package's modules, each importing only those before it: task (a task and what runs on
# the workers) <- spec (the study) <- results_file <- summary <- dask_runner <- cli.
from .task import Task, make_orbit, point_folder, point_label, problem_groups, \
    run_problem_task, run_reporting_start, run_task
from .spec import FORMAT, Study, load_study, make_study, parse_guesses
from .results_file import NOT_DESIGNED, STAGES, read_records
from .summary import format_summary, summarize
from .dask_runner import WORKER_DEATHS, embedded_cluster, run
from .cli import main

# The private helpers, by their former names here (each module's own is the one to import).
from .spec import _SPEC_KEYS, _apply_point, _mission_doc, _set_field  # noqa: F401
from .results_file import _json_safe, _ResultsFile, _write_atomically  # noqa: F401
from .summary import _counts, _rank  # noqa: F401
from .dask_runner import _failure_reason, _progress_bar  # noqa: F401
from .cli import _parse_values, _parser  # noqa: F401

__all__ = [
    "FORMAT",
    "NOT_DESIGNED",
    "STAGES",
    "WORKER_DEATHS",
    "Study",
    "Task",
    "embedded_cluster",
    "format_summary",
    "load_study",
    "main",
    "make_orbit",
    "make_study",
    "parse_guesses",
    "point_folder",
    "point_label",
    "problem_groups",
    "read_records",
    "run",
    "run_problem_task",
    "run_reporting_start",
    "run_task",
    "summarize",
]
