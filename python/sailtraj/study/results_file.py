"""The results file, DIR/results.jsonl: its records, read and appended as whole lines.

:func:`read_records` reads it (dropping a torn last line); ``_ResultsFile`` appends one line
per task with an fsync; ``_write_atomically`` writes the solution files and the study's JSON
beside it; ``_json_safe`` makes a record strict JSON. :data:`STAGES` are a record's stages in
order, :data:`NOT_DESIGNED` those of a task that ended without a design.
"""

import json
import math
import os
import pathlib
import sys

STAGES = ["none", "guess", "geo", "perigee", "heo", "pair"]
NOT_DESIGNED = ("failed", "timeout", "error")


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
