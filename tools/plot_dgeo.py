#!/usr/bin/python3
"""Plots displaced-GEO steady-state runs like the thesis's Figs. 3.10-3.11.

  plot_dgeo.py RUN.json [RUN2.json ...] [--label TEXT ...] --out PREFIX

writes PREFIX.png, one curve per run (e.g. beta0 = 0.01, 0.05, 0.1, 0.2 as Fig. 3.11):
  (a) the sail pitch (solid) and the SEP thrust pitch (dotted) from z_E [deg] (Fig. 3.10a);
  (b) the mass [kg] (Fig. 3.11a);
  (c) the SEP thrust [N] (Fig. 3.11b);
  (d) the side of the equator, +1 north and -1 south (the seasonal switch).
The abscissa is the time since the northern winter solstice [days]. Labels default to
"beta0 = B" (and "switch" with the seasonal switch). Run with Debian's /usr/bin/python3
(python3-matplotlib).

Input: sailtraj.dgeo_steady.v1 files written by `sailtraj dgeo steady --out RUN.json` or by
json.dump of sailtraj.dgeo_steady(...) with its arrays as lists (docs/dgeo.md). Exit 2 when a
file is unreadable or not of that format (the message names it and the field).
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import plot_common  # noqa: E402  (same folder: on sys.path when run as a script)

PROG = "plot_dgeo.py"
FORMAT = "sailtraj.dgeo_steady.v1"
COLUMNS = ("t_days", "sail_pitch_deg", "sep_pitch_deg", "mass_kg", "thrust_n", "side")


def fail(msg):
    plot_common.fail(PROG, msg)


def load(path):
    data = plot_common.read_json(path, PROG, FORMAT)
    for key in ("options", "history"):
        if not isinstance(data.get(key), dict):
            fail(f"{path}: field '{key}': missing")
    h = data["history"]
    for key in COLUMNS:
        if not isinstance(h.get(key), list):
            fail(f"{path}: field 'history.{key}': missing")
    n = len(h["t_days"])
    if n < 2:
        fail(f"{path}: field 'history.t_days': expected at least 2 nodes, got {n}")
    for key in COLUMNS[1:]:
        if len(h[key]) != n:
            fail(f"{path}: field 'history.{key}': expected {n} entries, got {len(h[key])}")
    return data


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="sailtraj.dgeo_steady.v1 files")
    p.add_argument("--label", action="append", default=[], help="one per run, in order")
    p.add_argument("--out", required=True, help="output prefix: writes PREFIX.png")
    a = p.parse_args(argv)
    if a.label and len(a.label) != len(a.runs):
        fail(f"--label: {len(a.label)} labels for {len(a.runs)} runs")
    runs = [load(path) for path in a.runs]
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for i, run in enumerate(runs):
        o, h = run["options"], run["history"]
        label = a.label[i] if a.label else \
            f"beta0 = {o['beta0']:g}" + (", switch" if o.get("seasonal_switch") else "")
        t = h["t_days"]
        line, = ax[0, 0].plot(t, h["sail_pitch_deg"], label=label)
        ax[0, 0].plot(t, h["sep_pitch_deg"], ":", color=line.get_color())
        ax[0, 1].plot(t, h["mass_kg"], label=label)
        ax[1, 0].plot(t, h["thrust_n"], label=label)
        ax[1, 1].plot(t, h["side"], label=label)
    titles = ("(a) sail pitch (solid), SEP pitch (dotted) [deg]", "(b) mass [kg]",
              "(c) SEP thrust [N]", "(d) side: +1 north, -1 south")
    for axis, title in zip(ax.flat, titles):
        axis.set_title(title, fontsize=10)
        axis.set_xlabel("days since the northern winter solstice")
        axis.grid(True, alpha=0.3)
    ax[0, 1].legend(fontsize=8)
    fig.tight_layout()
    out = a.out + ".png"
    try:
        fig.savefig(out, dpi=110)
    except OSError as e:
        fail(f"--out: cannot write {out}: {e}")
    print(f"{PROG}: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
