#!/usr/bin/python3
"""Fig. 11-like plot of a LOSL map written by `sailtraj losl-map` (paper Sec. 8).

Usage: /usr/bin/python3 tools/plot_losl_map.py MAP.csv [--distance MAP_distance.csv]
                                               [--out MAP.png] [--window 3pi ...]
                                               [--arrival-phases 40] [--guess-windows 3,4,5,6]

P is the period of the target orbit (the SSO): an arrival phase of 0.25 P arrives a quarter
of a period after the orbit file's t = 0 (the northern tip). Three panels:
  (a) the paper's Fig. 11: arrival phase [P] against transfer time [days], coloured by the
      Earth distance (grey scale, darker = closer), with the stops by reason, the cut-off
      points of the design's guesses (flyby closest to GEO within each window; one marker
      shape and colour per window) and the quickest 250-km transfer (star);
  (b) Earth distance against transfer time, one line per arrival phase, coloured by phase;
  (c) a zoom of (a) on the cut-off points, each labelled with the id of its guess
      (`sailtraj transfer --guess ID`); crosses of several windows at the same flyby share
      one label "id1/id2/...".
Guess ids are computed as TransferOptions::Guess does (scenarios/transfer/transfer_pipeline.h;
the map CSV carries no ids): guess K arrives at phase (K mod A) / A within the window
windows_tu[K div A], A = --arrival-phases (40), windows_tu = --guess-windows (3, 4, 5, 6 pi,
as in data/paper-mission.json). The map sample of guess K is the one at phase (K mod A) / A,
exact when the number of samples is a multiple of A (else the nearest; the title says so).
Only the standard library, numpy and matplotlib (Debian python3-matplotlib).
"""
import argparse
import csv
import math
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.patheffects as pe  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import plot_common  # noqa: E402  (same folder: on sys.path when run as a script)

EM_DISTANCE_KM = 384400.0
GEO_RADIUS_KM = 6378.137 + 35786.0
PROG = "plot_losl_map.py"
# One marker per cut-off window (file order): shapes that stay distinguishable when the
# crosses of several windows sit on the same flyby, colours that show on black and white.
WINDOW_STYLES = [("x", "#e41a1c"), ("+", "#ff7f00"), ("s", "#00b4d8"), ("D", "#d100d1"),
                 ("^", "#4daf4a"), ("v", "#a65628")]
OUTLINE = [pe.withStroke(linewidth=3.0, foreground="k")]
TEXT_OUTLINE = [pe.withStroke(linewidth=1.8, foreground="w")]
REQUIRED = ("sample", "arrival_phase", "stop_reason", "stop_days")


def fail(msg):
    plot_common.fail(PROG, msg)


def read_map(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            fields = reader.fieldnames or []
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        fail(f"cannot read {path}: {e}")
    missing = [c for c in REQUIRED if c not in fields]
    if missing:
        fail(f"{path}: not a `sailtraj losl-map` CSV (missing column(s) {', '.join(missing)})")
    if not rows:
        fail(f"{path}: no rows")
    return rows, fields


def column(rows, name, path):
    try:
        return np.array([float(r[name]) for r in rows])
    except (TypeError, ValueError) as e:
        fail(f"{path}: column {name}: {e}")


def read_distance(path, n_samples):
    """Returns a list (per sample) of (days, distance_km) arrays."""
    days = [[] for _ in range(n_samples)]
    dist = [[] for _ in range(n_samples)]
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            for line, row in enumerate(reader, 2):
                try:
                    k = int(row["sample"])
                    d, r = float(row["day"]), float(row["earth_distance_km"])
                except (KeyError, TypeError, ValueError) as e:
                    fail(f"{path}:{line}: expected sample,day,earth_distance_km ({e!r})")
                if not 0 <= k < n_samples:
                    fail(f"{path}:{line}: sample {k} is outside the map's 0..{n_samples - 1}")
                days[k].append(d)
                dist[k].append(r)
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        fail(f"cannot read {path}: {e} (give the daily distance CSV with --distance)")
    return [(np.array(d), np.array(r)) for d, r in zip(days, dist)]


def window_pi(label):
    """'3pi' -> 3.0."""
    return float(label[:-2]) if label.endswith("pi") else float(label)


def guess_ids(phase, windows, arrival_phases, guess_windows_pi):
    """{(window label, sample index): guess id}, as TransferOptions::Guess: guess K arrives at
    phase (K mod A) / A in the window windows_tu[K div A]. Second value: True when every guess
    phase is a map sample (samples a multiple of A)."""
    ids = {}
    exact = True
    n = len(phase)
    for w in windows:
        matches = [i for i, g in enumerate(guess_windows_pi) if abs(g - window_pi(w)) < 1e-6]
        if not matches:
            continue
        wi = matches[0]
        for j in range(arrival_phases):
            target = j / arrival_phases
            # Nearest map sample on the periodic phase axis.
            diff = np.abs((phase - target + 0.5) % 1.0 - 0.5)
            k = int(np.argmin(diff))
            if diff[k] > 1e-9:
                exact = False
            if diff[k] <= 0.5 / n + 1e-12:
                ids[(w, k)] = wi * arrival_phases + j
    return ids, exact


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("map_csv")
    ap.add_argument("--distance", help="daily distance CSV (default MAP_distance.csv)")
    ap.add_argument("--out", help="PNG path (default MAP.png)")
    ap.add_argument("--window", action="append",
                    help="cut-off windows to mark, e.g. 3pi (default: all in the file)")
    ap.add_argument("--arrival-phases", type=int, default=40,
                    help="guess grid: arrival phases A of the design (default 40)")
    ap.add_argument("--guess-windows", default="3,4,5,6",
                    help="guess grid: windows_tu of the design in units of pi, in guess-id "
                    "order (default 3,4,5,6)")
    ap.add_argument("--title", default="LOSL transfers (backward from the target orbit)")
    args = ap.parse_args()
    if args.arrival_phases < 1:
        fail(f"--arrival-phases: {args.arrival_phases} must be >= 1")
    try:
        guess_windows_pi = [float(v) for v in args.guess_windows.split(",")]
    except ValueError:
        fail(f"--guess-windows: '{args.guess_windows}' is not a comma-separated list of numbers")

    base = args.map_csv[:-4] if args.map_csv.endswith(".csv") else args.map_csv
    dist_path = args.distance or base + "_distance.csv"
    out = args.out or base + ".png"
    rows, fields = read_map(args.map_csv)
    n = len(rows)
    phase = column(rows, "arrival_phase", args.map_csv)
    stop_days = column(rows, "stop_days", args.map_csv)
    reason = [r["stop_reason"] for r in rows]
    series = read_distance(dist_path, n)
    max_days = max((d[-1] for d, _ in series if len(d)), default=1.0)
    max_days = max(max_days, 1.0)

    all_windows = [k[len("cutoff_"):-len("_days")] for k in fields
                   if k.startswith("cutoff_") and k.endswith("_days")]
    try:
        all_windows.sort(key=window_pi)
    except ValueError:
        fail(f"{args.map_csv}: cannot read the window of the cut-off columns {all_windows}")
    windows = [w for w in all_windows if not args.window or w in args.window]
    cut = {w: column(rows, f"cutoff_{w}_days", args.map_csv) for w in windows}
    # Ids from the full window list, so that --window does not renumber the guesses.
    ids, exact = guess_ids(phase, all_windows, args.arrival_phases, guess_windows_pi)
    style = {w: WINDOW_STYLES[i % len(WINDOW_STYLES)] for i, w in enumerate(all_windows)}

    fig = plt.figure(figsize=(17, 14))
    gs = fig.add_gridspec(2, 2, width_ratios=[1.15, 1], height_ratios=[1, 1.1])
    ax1 = fig.add_subplot(gs[0, 0])
    ax2 = fig.add_subplot(gs[0, 1])
    ax3 = fig.add_subplot(gs[1, :])

    # Quickest 250-km transfer (as SummarizeLoslMap: the earth-altitude stop of least days).
    alt = [i for i in range(n) if reason[i] == "earth-altitude" and math.isfinite(stop_days[i])]
    quickest = min(alt, key=lambda i: stop_days[i]) if alt else None

    # (a) and (c): image of the distance over (transfer day, arrival phase).
    ndays = int(np.ceil(max_days)) + 1
    img = np.full((n, ndays), np.nan)
    for k, (d, r) in enumerate(series):
        idx = np.round(d).astype(int)
        ok = (idx >= 0) & (idx < ndays)
        img[k, idx[ok]] = r[ok] / EM_DISTANCE_KM
    dphase = 1.0 / n
    ylim = (-dphase / 2, phase[-1] + dphase / 2)
    sel = sorted({k for (_, k) in ids}) or list(range(0, n, max(1, n // 40)))
    for ax in (ax1, ax3):
        m = ax.imshow(img, origin="lower", aspect="auto", cmap="gray", vmin=0.0, vmax=2.0,
                      extent=[-0.5, ndays - 0.5, ylim[0], ylim[1]], interpolation="nearest")
        for w in windows:
            marker, col = style[w]
            filled = marker in "x+"
            ax.plot(cut[w][sel], phase[sel], marker, ls="none", ms=8 if ax is ax1 else 9,
                    mew=2.0 if filled else 1.6, color=col,
                    mfc="none" if not filled else col, zorder=10, path_effects=OUTLINE,
                    label=f"cut-off, window {w.replace('pi', ' pi')} TU "
                          f"({window_pi(w) * math.pi * 0.3775e6 / 86400:.1f} days)")
        if quickest is not None:
            ax.plot(stop_days[quickest], phase[quickest], "*", ms=20, color="gold", mec="k",
                    mew=1.2, zorder=12, ls="none",
                    label=f"quickest 250-km transfer: {phase[quickest]:.4f} P, "
                          f"{stop_days[quickest]:.2f} days")
        ax.set_ylabel("arrival phase [periods of the SSO, P]")
        ax.set_ylim(*ylim)
    cb = fig.colorbar(m, ax=ax1, pad=0.02)
    cb.set_label("Earth distance [Earth-Moon distances]")
    # Stops by reason.
    for name, marker, col in (("earth-distance", ">", "tab:blue"),
                              ("moon-impact", "o", "tab:green"),
                              ("time-limit", "|", "tab:olive"),
                              ("failed", "X", "tab:red")):
        s = [i for i in range(n) if reason[i] == name]
        if s:
            ax1.plot(stop_days[s], phase[s], marker, color=col, ms=4, ls="none", zorder=8,
                     label=f"stop: {name} ({len(s)})")
    if quickest is not None:
        ax1.annotate(f"quickest: {phase[quickest]:.4f} P\n{stop_days[quickest]:.2f} days",
                     (stop_days[quickest], phase[quickest]),
                     xytext=(max_days * 0.35, min(phase[quickest] + 0.12, 0.9)),
                     fontsize=9, color="k", zorder=13, path_effects=TEXT_OUTLINE,
                     bbox=dict(boxstyle="round", fc="gold", alpha=0.9),
                     arrowprops=dict(arrowstyle="->", color="gold", lw=1.8))
    ax1.set_xlabel("transfer time [days] (backward from arrival)")
    ax1.set_xlim(-0.5, ndays - 0.5)
    ax1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8,
               framealpha=0.9)
    ax1.set_title("(a) Earth distance map (cf. paper Fig. 11)")

    # (c) zoom on the cut-off points with the guess ids.
    ax3.set_xlabel("transfer time [days] (backward from arrival)")
    labels = {}  # (sample, rounded days) -> ids, so crosses at one flyby share a label
    for (w, k), gid in ids.items():
        if w not in cut or not math.isfinite(cut[w][k]):
            continue
        labels.setdefault((k, round(float(cut[w][k]), 6)), []).append(gid)
    for (k, day), gids in labels.items():
        ax3.annotate("/".join(str(g) for g in sorted(gids)), (day, phase[k]),
                     xytext=(7, 0), textcoords="offset points", va="center", fontsize=7.5,
                     color="k", zorder=11, path_effects=TEXT_OUTLINE)
    finite = [cut[w][sel][np.isfinite(cut[w][sel])] for w in windows]
    finite = np.concatenate(finite) if finite else np.array([])
    hi = max(finite.max() if finite.size else 0.0,
             stop_days[quickest] if quickest is not None else 0.0)
    ax3.set_xlim(max(-0.5, (finite.min() if finite.size else 0.0) - 3), min(hi + 6, ndays - 0.5))
    if ids:  # the guess phases j / A, with room for the first and last rows
        a_ph = args.arrival_phases
        ax3.set_ylim(-0.6 / a_ph, (a_ph - 1 + 0.6) / a_ph)
    ax3.set_yticks(np.arange(0, 1.0001, 0.05))
    ax3.grid(True, axis="y", lw=0.3, color="0.6")
    ax3.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, framealpha=0.9,
               title="markers", title_fontsize=8)
    ax3.set_title(f"(c) cut-off points of the {len(ids)} guesses, labelled with the guess id "
                  f"(sailtraj transfer --guess ID; id = window index x {args.arrival_phases} "
                  f"+ phase index)" + ("" if exact else
                                       " -- guess phases at the nearest map sample"),
                  fontsize=10)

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
    ax2.axhline(GEO_RADIUS_KM / 1000.0, color="k", lw=0.8, ls="--")
    ax2.text(max_days * 0.99, GEO_RADIUS_KM / 1000.0 + 8, "GEO radius", ha="right", fontsize=8)
    ax2.axhline(EM_DISTANCE_KM / 1000.0, color="0.5", lw=0.6, ls=":")
    ax2.text(max_days * 0.99, EM_DISTANCE_KM / 1000.0 + 8, "Moon distance", ha="right",
             fontsize=8, color="0.3")
    cb2 = fig.colorbar(lc, ax=ax2, pad=0.02)
    cb2.set_label("arrival phase [periods of the SSO, P]")
    ax2.set_xlabel("transfer time [days] (backward from arrival)")
    ax2.set_ylabel("Earth distance [1000 km]")
    ax2.grid(True, lw=0.3)
    ax2.set_title("(b) Earth distance once a day, coloured by arrival phase" +
                  (f" (every {every}th)" if every > 1 else ""))

    counts = {k: reason.count(k) for k in sorted(set(reason))}
    fig.suptitle(f"{args.title}: {n} arrival phases; " +
                 ", ".join(f"{k} {v}" for k, v in counts.items()) +
                 "\nP = period of the target orbit (SSO); phase 0 = its northern tip (t = 0)",
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
