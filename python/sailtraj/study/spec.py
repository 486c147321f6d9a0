"""The study spec: a mission and a sweep, validated into a :class:`Study`.

:func:`make_study` checks every field (ValueError naming it) and builds the missions of the
sweep points and their tasks; :func:`load_study` reads a ``sailtraj.study.v1`` file.
"""

import copy
import itertools
import json
import math
import os
import pathlib
import re

from .. import _sailtraj
from .task import Task, point_label

FORMAT = "sailtraj.study.v1"
_SPEC_KEYS = {"format", "mission", "guesses", "sweep", "pair", "time_limit_s"}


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


def _check_sweep_values(key, values):
    """Each value of a swept field through the field table the mission reader, the keywords
    and the command line share: the same ranges and the same message (ValueError, also for a
    wrong type: a study's input is a document)."""
    if key == "guess_grid.windows_pi":  # a list per value: the mission reader checks it
        return
    for v in values:
        try:
            _sailtraj._check_field(key, v)
        except (ValueError, TypeError) as e:
            raise ValueError(f"sweep: {e}") from None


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
        _check_sweep_values(key, values)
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
