#!/usr/bin/python3
"""Plots the target orbit's counterpart in the ephemeris model (run with Debian's /usr/bin/python3:
python3-matplotlib).

  plot_ephemeris_orbit.py EPH.csv --out eph_orbit.png

EPH.csv is `sailtraj ephemeris-orbit --out`'s CSV. Three projections of the Earth-Moon synodic
frame of each date (x to the Moon, z along its orbital pole; the unit the Earth-Moon distance
of the date, so the Moon stays at x = 1 - mu): the ephemeris orbit coloured by synodic period,
the CR3BP orbit (the CR3BP state at the same true Sun angle, columns cr3bp_*) in black, the
patch points as dots; and the deviation between the two [km] against the days since the epoch.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MU = 0.01215
PROG = "plot_ephemeris_orbit.py"
COLUMNS = ["t_s", "patch", "syn_x", "syn_y", "syn_z", "sun_advance_deg", "cr3bp_x", "cr3bp_y",
           "cr3bp_z", "deviation_km"]


def fail(msg):
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no rows")
    missing = [c for c in COLUMNS if c not in rows[0]]
    if missing:
        fail(f"{path}: missing column(s) {', '.join(missing)}")
    out = {}
    for c in COLUMNS:
        try:
            out[c] = np.array([float(r[c]) for r in rows])
        except (TypeError, ValueError):
            fail(f"{path}: column {c} is not numeric")
    return out


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="sailtraj ephemeris-orbit --out CSV")
    ap.add_argument("--out", default="eph_orbit.png", help="PNG to write")
    a = ap.parse_args()
    d = read(a.csv)
    period = np.floor(d["sun_advance_deg"] / 360.0 + 1e-9).astype(int)
    if np.count_nonzero(period == period.max()) == 1 and period.max() > 0:
        period[period == period.max()] -= 1  # the last patch point closes the last period
    days = d["t_s"] / 86400.0
    fig, axes = plt.subplots(2, 2, figsize=(11, 9))
    for ax, (i, j) in zip([axes[0, 0], axes[0, 1], axes[1, 0]],
                          [("x", "y"), ("x", "z"), ("y", "z")]):
        ax.plot(d["cr3bp_" + i], d["cr3bp_" + j], "k-", lw=1.0, label="CR3BP SSO")
        for p in range(period.max() + 1):
            m = period == p
            ax.plot(d["syn_" + i][m], d["syn_" + j][m], lw=0.9, label=f"ephemeris, period {p + 1}")
        pm = d["patch"] >= 0
        ax.plot(d["syn_" + i][pm], d["syn_" + j][pm], "k.", ms=3)
        moon = {"x": 1 - MU, "y": 0.0, "z": 0.0}
        ax.plot(moon[i], moon[j], "o", color="0.5", ms=5)
        ax.set_xlabel(f"{i} [Earth-Moon distance of the date]")
        ax.set_ylabel(f"{j} [Earth-Moon distance of the date]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    ax = axes[1, 1]
    ax.plot(days, d["deviation_km"] / 1000.0)
    ax.set_xlabel("days since the epoch")
    ax.set_ylabel("deviation from the CR3BP orbit [1000 km]")
    ax.grid(alpha=0.3)
    fig.suptitle("The SSO in the ephemeris model (synodic frame of the date) and in the CR3BP")
    fig.tight_layout()
    try:
        fig.savefig(a.out, dpi=110)
    except OSError as e:
        fail(f"{a.out}: {e.strerror}")
    print(f"{PROG}: {len(days)} samples, max deviation "
          f"{np.max(d['deviation_km']):.0f} km -> {a.out}")


if __name__ == "__main__":
    main()
