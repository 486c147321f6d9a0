"""The summary of a study folder: counts per stage, overall, per sweep point and per value of
each sweep key (:func:`summarize`, DIR/summary.json), and their text table
(:func:`format_summary`).
"""

import json
import pathlib

from .results_file import NOT_DESIGNED, STAGES, read_records
from .task import point_label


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
