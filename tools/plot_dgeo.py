#!/usr/bin/python3
"""Plots displaced-GEO runs like the thesis's Figs. 3.10-3.11 and its transfers like Figs. 4.5-4.9.

  plot_dgeo.py RUN.json [RUN2.json ...] [--label TEXT ...] --out PREFIX

The files are all steady-state runs (sailtraj.dgeo_steady.v1) or all transfers
(sailtraj.dgeo_transfer.v1). For steady-state runs it writes PREFIX.png, one curve per run
(e.g. beta0 = 0.01, 0.05, 0.1, 0.2 as Fig. 3.11):
  (a) the sail pitch (solid) and the SEP thrust pitch (dotted) from z_E [deg] (Fig. 3.10a);
  (b) the mass [kg] (Fig. 3.11a);
  (c) the SEP thrust [N] (Fig. 3.11b);
  (d) the side of the equator, +1 north and -1 south (the seasonal switch).
The abscissa is the time since the northern winter solstice [days]. Labels default to
"beta0 = B" (and "switch" with the seasonal switch).

For transfers (`sailtraj dgeo transfer --out T.json`) PREFIX.png has, per transfer:
  (a) the height above the equatorial plane, r sin(phi) [km], against the in-plane angle theta
      [deg] (the transfer of Figs. 4.5a, 4.9a);
  (b) r - r_GEO [km];
  (c) the thrust magnitude [N] and its (r, theta, phi) components (dotted; Figs. 4.5b, 4.7,
      4.9b), with the switches marked;
  (d) the propellant used, m0 - m [g];
and for hybrid transfers (`--beta0`, Fig. 4.10) a third row:
  (e) the sail's cone angle acos(n.r_s) [deg] (its attitude against the fixed Sun line);
  (f) the sail's acceleration [mm/s^2].
The abscissa of (b)-(f) is the time [days]. Labels default to "KIND, h = H km".

Run with Debian's /usr/bin/python3 (python3-matplotlib). Input files are written by `sailtraj
dgeo steady|transfer --out F.json` or by json.dump of sailtraj.dgeo_steady(...) /
dgeo_transfer(...) with their arrays as lists (docs/dgeo.md). Exit 2 when a file is unreadable
or of another format (the message names it and the field).
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import plot_common  # noqa: E402  (same folder: on sys.path when run as a script)

PROG = "plot_dgeo.py"
FORMAT = "sailtraj.dgeo_steady.v1"
TRANSFER_FORMAT = "sailtraj.dgeo_transfer.v1"
COLUMNS = ("t_days", "sail_pitch_deg", "sep_pitch_deg", "mass_kg", "thrust_n", "side")
TRANSFER_COLUMNS = ("t_days", "dr_km", "theta_deg", "phi_deg", "thrust_r_n", "thrust_theta_n",
                    "thrust_phi_n", "thrust_n", "mass_kg")
R_GEO_KM = 42164.1696


def fail(msg):
    plot_common.fail(PROG, msg)


def load(path):
    data = plot_common.read_json(path, PROG)
    fmt = data.get("format") if isinstance(data, dict) else None
    if fmt not in (FORMAT, TRANSFER_FORMAT):
        fail(f"{path}: field 'format': expected {FORMAT!r} or {TRANSFER_FORMAT!r}, got {fmt!r}")
    for key in ("options", "history"):
        if not isinstance(data.get(key), dict):
            fail(f"{path}: field '{key}': missing")
    h = data["history"]
    columns = COLUMNS if fmt == FORMAT else TRANSFER_COLUMNS
    for key in columns:
        if not isinstance(h.get(key), list):
            fail(f"{path}: field 'history.{key}': missing")
    n = len(h["t_days"])
    if n < 2:
        fail(f"{path}: field 'history.t_days': expected at least 2 nodes, got {n}")
    for key in columns[1:]:
        if len(h[key]) != n:
            fail(f"{path}: field 'history.{key}': expected {n} entries, got {len(h[key])}")
    return data


def save(fig, out):
    """Writes the figure to `out` (exit 2 naming --out when it cannot); returns 0."""
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=110)
    except OSError as e:
        fail(f"--out: cannot write {out}: {e}")
    print(f"{PROG}: wrote {out}")
    return 0


def plot_transfers(runs, labels, out):
    # Hybrid files (beta0 > 0) carry the sail's attitude: a third row of panels for them.
    hybrid = any("sail_cone_deg" in run["history"] for run in runs)
    fig, ax = plt.subplots(3 if hybrid else 2, 2, figsize=(11, 12 if hybrid else 8))
    for i, run in enumerate(runs):
        o, h = run["options"], run["history"]
        label = labels[i] if labels else f"{o.get('kind', 'transfer')}, h = {o['h_km']:g} km"
        z = [(R_GEO_KM + dr) * math.sin(math.radians(p)) for dr, p in zip(h["dr_km"],
                                                                          h["phi_deg"])]
        ax[0, 0].plot(h["theta_deg"], z, label=label)
        ax[0, 1].plot(h["t_days"], h["dr_km"], label=label)
        line, = ax[1, 0].plot(h["t_days"], h["thrust_n"], label=label)
        for key in ("thrust_r_n", "thrust_theta_n", "thrust_phi_n"):
            ax[1, 0].plot(h["t_days"], h[key], ":", color=line.get_color(), linewidth=0.8)
        for t in run.get("summary", {}).get("switch_days", []):
            ax[1, 0].axvline(t, color=line.get_color(), alpha=0.3, linewidth=0.6)
        ax[1, 1].plot(h["t_days"], [1e3 * (h["mass_kg"][0] - m) for m in h["mass_kg"]],
                      label=label)
        if hybrid and "sail_cone_deg" in h:
            ax[2, 0].plot(h["t_days"], h["sail_cone_deg"], label=label)
            ax[2, 1].plot(h["t_days"], h["sail_accel_mm_s2"], label=label)
    titles = ("(a) height above the equator [km] against theta [deg]", "(b) r - r_GEO [km]",
              "(c) SEP thrust [N]: |T| (solid), r / theta / phi (dotted)",
              "(d) propellant used [g]", "(e) sail cone angle acos(n.r_s) [deg]",
              "(f) sail acceleration [mm/s^2]")
    for axis, title in zip(ax.flat, titles):
        axis.set_title(title, fontsize=10)
        axis.grid(True, alpha=0.3)
    ax[0, 0].set_xlabel("theta [deg]")
    for axis in list(ax.flat)[1:]:
        axis.set_xlabel("time [days]")
    ax[0, 0].legend(fontsize=8)
    return save(fig, out)


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="sailtraj.dgeo_steady.v1 files")
    p.add_argument("--label", action="append", default=[], help="one per run, in order")
    p.add_argument("--out", required=True, help="output prefix: writes PREFIX.png")
    a = p.parse_args(argv)
    if a.label and len(a.label) != len(a.runs):
        fail(f"--label: {len(a.label)} labels for {len(a.runs)} runs")
    runs = [load(path) for path in a.runs]
    kinds = {run["format"] for run in runs}
    if len(kinds) > 1:
        fail("the files mix steady-state runs and transfers: give one kind")
    if kinds == {TRANSFER_FORMAT}:
        return plot_transfers(runs, a.label, a.out + ".png")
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
    return save(fig, a.out + ".png")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
