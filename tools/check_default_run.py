#!/usr/bin/env python3
"""Checks what the README's main command (tools/run_default.sh) left behind.

  bash tools/run_default.sh 2>&1 | tee default.log
  python3 tools/check_default_run.py default.log [--out out]

Passes (exit 0) when:
- out/transfer_52.json holds a transfer of 52.7 +- 0.5 days (the default case, guess 52 with
  the paper's mission, designs 52.70 days; a change of the design process that moves it by
  more than half a day is a change a user must be told about, not noise);
- out/transfer_52_sc2.json exists (spacecraft 2);
- the log holds two `verify` tables and both end in PASSED, none in FAILED;
- the four figures exist and are PNG files: out/sso.png, out/losl_map.png,
  out/transfer_52_trajectory.png and out/transfer_52_control.png.
Prints one line per check and exits 1 naming every check that failed.
"""
import argparse
import json
import os
import sys

EXPECTED_DAYS = 52.7
DAYS_TOLERANCE = 0.5
FIGURES = ["sso.png", "losl_map.png", "transfer_52_trajectory.png", "transfer_52_control.png"]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def check(log_text, out_dir):
    """Returns a list of (name, ok, detail)."""
    results = []
    sol = os.path.join(out_dir, "transfer_52.json")
    try:
        with open(sol) as f:
            days = json.load(f)["design"]["transfer_days"]
        ok = abs(days - EXPECTED_DAYS) <= DAYS_TOLERANCE
        results.append(("transfer time", ok, f"{days:.4f} days (expected {EXPECTED_DAYS} +- "
                                             f"{DAYS_TOLERANCE})"))
    except (OSError, KeyError, ValueError, TypeError) as e:
        results.append(("transfer time", False, f"{sol}: {e}"))
    sc2 = os.path.join(out_dir, "transfer_52_sc2.json")
    results.append(("spacecraft 2 file", os.path.isfile(sc2), sc2))
    verdicts = [line.strip() for line in log_text.splitlines()
                if line.strip() in ("PASSED", "FAILED")]
    results.append(("verify tables", verdicts == ["PASSED", "PASSED"],
                    f"verdicts in the log: {verdicts or 'none'} (expected two PASSED)"))
    for name in FIGURES:
        path = os.path.join(out_dir, name)
        try:
            with open(path, "rb") as f:
                ok = f.read(8) == PNG_MAGIC and os.path.getsize(path) > 1000
            detail = f"{path}, {os.path.getsize(path)} bytes"
        except OSError as e:
            ok, detail = False, str(e)
        results.append((f"figure {name}", ok, detail))
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("log", help="the main command's output (stdout and stderr)")
    ap.add_argument("--out", default="out", help="the folder the main command wrote")
    args = ap.parse_args()
    with open(args.log, errors="replace") as f:
        text = f.read()
    results = check(text, args.out)
    for name, ok, detail in results:
        print(f"check_default_run: {'ok  ' if ok else 'FAIL'} {name}: {detail}")
    failed = [name for name, ok, _ in results if not ok]
    if failed:
        print(f"check_default_run: {len(failed)} check(s) failed: {', '.join(failed)}")
        return 1
    print(f"check_default_run: all {len(results)} checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
