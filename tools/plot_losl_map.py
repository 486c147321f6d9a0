#!/usr/bin/python3
"""Fig. 11-like plot of a LOSL map written by `sailtraj losl-map` (paper Sec. 8).

Usage: /usr/bin/python3 tools/plot_losl_map.py MAP.csv [--distance MAP_distance.csv]
                                               [--out MAP.png] [--window 3pi ...]

Two panels:
  (a) the paper's Fig. 11: arrival phase [P_SSO] against transfer time [days], coloured by
      the Earth distance (grey scale, darker = closer), with the cut-off points (flyby
      closest to GEO within each window) as crosses;
  (b) Earth distance against transfer time, one line per arrival phase, coloured by phase.
Only the standard library, numpy and matplotlib (Debian python3-matplotlib).
"""
import argparse
import csv
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

EM_DISTANCE_KM = 384400.0


def read_map(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    return rows


def read_distance(path, n_samples):
    """Returns a list (per sample) of (days, distance_km) arrays."""
    days = [[] for _ in range(n_samples)]
    dist = [[] for _ in range(n_samples)]
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            k = int(row["sample"])
            days[k].append(float(row["day"]))
            dist[k].append(float(row["earth_distance_km"]))
    return [(np.array(d), np.array(r)) for d, r in zip(days, dist)]


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("map_csv")
    ap.add_argument("--distance", help="daily distance CSV (default MAP_distance.csv)")
    ap.add_argument("--out", help="PNG path (default MAP.png)")
    ap.add_argument("--window", action="append",
                    help="cut-off windows to mark, e.g. 3pi (default: all in the file)")
    ap.add_argument("--title", default="LOSL transfers (backward from the target orbit)")
    args = ap.parse_args()

    base = args.map_csv[:-4] if args.map_csv.endswith(".csv") else args.map_csv
    dist_path = args.distance or base + "_distance.csv"
    out = args.out or base + ".png"
    rows = read_map(args.map_csv)
    n = len(rows)
    phase = np.array([float(r["arrival_phase"]) for r in rows])
    series = read_distance(dist_path, n)
    max_days = max((d[-1] for d, _ in series if len(d)), default=1.0)

    windows = sorted({k[len("cutoff_"):-len("_days")] for k in rows[0]
                      if k.startswith("cutoff_") and k.endswith("_days")},
                     key=lambda w: float(w.replace("pi", "")))
    if args.window:
        windows = [w for w in windows if w in args.window]

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(15, 6.2))

    # (a) Fig. 11: image of the distance over (transfer day, arrival phase).
    ndays = int(np.ceil(max_days)) + 1
    img = np.full((n, ndays), np.nan)
    for k, (d, r) in enumerate(series):
        idx = np.round(d).astype(int)
        img[k, idx[idx < ndays]] = r[idx < ndays] / EM_DISTANCE_KM
    dphase = 1.0 / n
    m = ax1.imshow(img, origin="lower", aspect="auto", cmap="gray", vmin=0.0, vmax=2.0,
                   extent=[-0.5, ndays - 0.5, -dphase / 2, phase[-1] + dphase / 2],
                   interpolation="nearest")
    cb = fig.colorbar(m, ax=ax1)
    cb.set_label("Earth distance [Earth-Moon distances]")
    colors = plt.cm.autumn(np.linspace(0, 1, max(len(windows), 1)))
    for w, c in zip(windows, colors):
        t = np.array([float(r[f"cutoff_{w}_days"]) for r in rows])
        # Mark the 40 arrival phases of the paper's study, or all when the map is small.
        step = max(1, n // 40)
        sel = np.arange(0, n, step)
        ax1.plot(t[sel], phase[sel], "x", color=c, ms=5, mew=1.2,
                 label=f"cut-off, window {w.replace('pi', ' pi')} TU")
    # Stops by reason.
    reason = [r["stop_reason"] for r in rows]
    stop_days = np.array([float(r["stop_days"]) for r in rows])
    for name, marker, col in (("earth-distance", ">", "tab:blue"),
                              ("moon-impact", "o", "tab:green")):
        sel = [i for i in range(n) if reason[i] == name]
        if sel:
            ax1.plot(stop_days[sel], phase[sel], marker, color=col, ms=3, ls="none",
                     label=f"stop: {name}")
    ax1.set_xlabel("transfer time [days] (backward from arrival)")
    ax1.set_ylabel("arrival time on the orbit [P]")
    ax1.set_xlim(-0.5, ndays - 0.5)
    ax1.set_ylim(-dphase / 2, phase[-1] + dphase / 2)
    ax1.legend(loc="upper right", fontsize=7, framealpha=0.8)
    ax1.set_title("(a) Earth distance map (cf. paper Fig. 11)")

    # (b) distance vs time lines coloured by arrival phase.
    # At most ~250 lines, so that single transfers stay visible.
    every = max(1, n // 250)
    keep = [k for k in range(0, n, every) if len(series[k][0]) > 1]
    segs = [np.column_stack([series[k][0], series[k][1] / 1000.0]) for k in keep]
    cols = [phase[k] for k in keep]
    lc = LineCollection(segs, cmap="viridis", linewidths=0.5, alpha=0.7)
    lc.set_array(np.array(cols))
    lc.set_clim(0, 1)
    ax2.add_collection(lc)
    ax2.set_xlim(0, max_days)
    ax2.set_ylim(0, 2.05 * EM_DISTANCE_KM / 1000.0)
    ax2.axhline((6378.137 + 35786.0) / 1000.0, color="k", lw=0.8, ls="--")
    ax2.text(max_days * 0.99, 42.164 + 8, "GEO radius", ha="right", fontsize=8)
    cb2 = fig.colorbar(lc, ax=ax2)
    cb2.set_label("arrival time on the orbit [P]")
    ax2.set_xlabel("transfer time [days]")
    ax2.set_ylabel("Earth distance [1000 km]")
    ax2.set_title("(b) Earth distance once a day, coloured by arrival phase" +
                  (f" (every {every}th)" if every > 1 else ""))

    counts = {k: reason.count(k) for k in sorted(set(reason))}
    fig.suptitle(f"{args.title}: {n} arrival phases; " +
                 ", ".join(f"{k} {v}" for k, v in counts.items()), fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
