#!/usr/bin/env python3
"""Compares two sailtraj outputs with their wall-clock timings left out; exits 1 on any difference.

Each input is a results.jsonl of `sailtraj batch` (one JSON record per line) or a single JSON
document (a solution or orbit file of `sailtraj sso` / `sailtraj transfer`, a solver summary).
Keys that hold wall-clock times are dropped at every depth before comparing: wall_s, time_s,
stage_s, cumulative_time, keys starting with "time_" and keys ending in "_time" (add more with
--drop). Everything else must be equal: numbers as parsed from the files (the digits written),
strings, lists and key sets. Batch records are matched by their "guess" id when every record
has one, else by line.

  python3 tools/compare_records.py before/results.jsonl after/results.jsonl
  python3 tools/compare_records.py before/t52.json after/t52.json --drop some_key
"""
import argparse
import json
import sys

TIMING_KEYS = {"wall_s", "time_s", "stage_s", "cumulative_time"}


def is_timing(key, extra):
    return key in TIMING_KEYS or key in extra or key.startswith("time_") or key.endswith("_time")


def strip(value, extra, dropped):
    """value without its timing keys (recursively); counts the dropped keys in dropped."""
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if is_timing(k, extra):
                dropped[k] = dropped.get(k, 0) + 1
            else:
                out[k] = strip(v, extra, dropped)
        return out
    if isinstance(value, list):
        return [strip(v, extra, dropped) for v in value]
    return value


def load(path):
    """The list of records of a .jsonl file, or [document] for a JSON file."""
    with open(path) as f:
        text = f.read()
    try:
        return [json.loads(text)]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def diff(a, b, path, out):
    """Appends 'path: a != b' lines for every difference between a and b."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            p = f"{path}.{k}" if path else k
            if k not in a:
                out.append(f"{p}: only in the second")
            elif k not in b:
                out.append(f"{p}: only in the first")
            else:
                diff(a[k], b[k], p, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} != {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{path}[{i}]", out)
    elif type(a) is not type(b) or a != b:
        if not (a != a and b != b):  # NaN == NaN here
            out.append(f"{path}: {json.dumps(a)[:120]} != {json.dumps(b)[:120]}")


def keyed(records):
    """Records by guess id when all have one (batch output), else by position."""
    if records and all(isinstance(r, dict) and "guess" in r for r in records):
        return {f"guess {r['guess']}": r for r in records}
    return {f"record {i}": r for i, r in enumerate(records)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("first")
    ap.add_argument("second")
    ap.add_argument("--drop", action="append", default=[], help="another key to leave out")
    ap.add_argument("--max-report", type=int, default=40, help="differences printed at most")
    args = ap.parse_args()
    extra = set(args.drop)
    dropped = {}
    a = keyed([strip(r, extra, dropped) for r in load(args.first)])
    b = keyed([strip(r, extra, dropped) for r in load(args.second)])
    out = []
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            out.append(f"{name}: only in the {'second' if name not in a else 'first'}")
        else:
            diff(a[name], b[name], name, out)
    for line in out[:args.max_report]:
        print(line)
    if len(out) > args.max_report:
        print(f"... {len(out) - args.max_report} more")
    left_out = ", ".join(f"{k} x{n}" for k, n in sorted(dropped.items())) or "none"
    print(f"compare_records: {len(a)} vs {len(b)} records, {len(out)} differences "
          f"(timing keys left out: {left_out})")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
