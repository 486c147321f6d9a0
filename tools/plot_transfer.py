#!/usr/bin/python3
"""Plots a sailtraj transfer solution like the paper's Figs. 14/17 and 15/18.

  plot_transfer.py SOL.json [--sso SSO.json] [--sol2 SOL2.json] --out PREFIX

writes PREFIX_trajectory.png (x-y and y-z projections of the synodic frame with the Earth,
the Moon, L2 and the target orbit; one column per spacecraft) and PREFIX_control.png (the
Cartesian SSF sail normal and the cone/clock angles [deg] against the time since departure
[days]; one column per spacecraft). Run with Debian's /usr/bin/python3 (python3-matplotlib).

Input: sailtraj.solution.v1 files (docs/solution-format.md) and a sailtraj.orbit.v1 file.
The trajectory is drawn through the node and internal collocation states; the control is the
solution's own semilinear normalised law (paper Eq. 31) sampled inside every segment.
Units: DU (1 DU = 384,400 km), time unit 4.36921 days.
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_orbit import l2_x  # noqa: E402  (same folder: on sys.path when run as a script)

TU_DAYS = 0.3775e6 / 86400.0
DU_KM = 384400.0
R_EARTH_KM = 6378.137
R_MOON_KM = 1738.0
SAIL_COLOURS = ["tab:red", "tab:purple", "tab:brown"]


def load(path, fmt):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_transfer.py: cannot read {path}: {e}")
    if data.get("format") != fmt:
        sys.exit(f"plot_transfer.py: {path}: format is {data.get('format')!r}, expected {fmt!r}")
    return data


def trajectory_points(sol):
    """Node and internal states in time order, per phase: list of (name, control, array)."""
    out = []
    for ph in sol["phases"]:
        pts = []
        for i in range(len(ph["t"]) - 1):
            pts.append(ph["x"][i])
            pts.extend(ph["x_internal"][i])
        pts.append(ph["x"][-1])
        out.append((ph["name"], ph["control"], np.array(pts)))
    return out


def control_history(sol, per_segment=8):
    """Times [days since departure] and unit SSF normals (NaN where the sail is off)."""
    t0 = sol["phases"][0]["t"][0]
    ts, ns = [], []
    for ph in sol["phases"]:
        t = ph["t"]
        for i in range(len(t) - 1):
            u = np.array(ph["u"][i])
            ud = np.array(ph["udot"][i])
            for k in range(per_segment + 1):
                tt = t[i] + (t[i + 1] - t[i]) * k / per_segment
                if ph["control"] == "none":
                    n = np.full(3, np.nan)
                else:
                    v = u + (tt - t[i]) * ud  # Eq. 31
                    n = v / np.linalg.norm(v)
                ts.append((tt - t0) * TU_DAYS)
                ns.append(n)
    return np.array(ts), np.array(ns)


def draw_bodies(ax, mu, i, j):
    earth = np.array([-mu, 0, 0])
    moon = np.array([1 - mu, 0, 0])
    l2 = np.array([l2_x(mu), 0, 0])
    ax.add_patch(plt.Circle((earth[i], earth[j]), R_EARTH_KM / DU_KM, color="tab:blue", zorder=5))
    ax.add_patch(plt.Circle((moon[i], moon[j]), R_MOON_KM / DU_KM, color="0.4", zorder=5))
    ax.plot(earth[i], earth[j], "o", ms=6, color="tab:blue", label="Earth", zorder=5)
    ax.plot(moon[i], moon[j], "o", ms=4, color="0.4", label="Moon", zorder=5)
    ax.plot(l2[i], l2[j], "x", ms=5, color="k", label="L2", zorder=5)


def plot_trajectories(sols, labels, sso, out):
    axes_names = "xyz"
    fig, axs = plt.subplots(2, len(sols), figsize=(6.2 * len(sols), 11), squeeze=False)
    for c, (sol, label) in enumerate(zip(sols, labels)):
        mu = sol["model"]["mu"]
        for r, (i, j) in enumerate([(0, 1), (1, 2)]):
            ax = axs[r][c]
            if sso is not None:
                xs = np.array(sso["x"])
                ax.plot(xs[:, i], xs[:, j], color="tab:orange", lw=0.8, label="target orbit")
            for k, (name, control, pts) in enumerate(trajectory_points(sol)):
                if control == "none":  # sail not deployed
                    ax.plot(pts[:, i], pts[:, j], color="tab:green", lw=1.6,
                            label=f"{name} phase (sail off)")
                else:
                    ax.plot(pts[:, i], pts[:, j], lw=0.9, color=SAIL_COLOURS[k % 3],
                            label=f"{name} phase")
            first = np.array(sol["phases"][0]["x"][0])
            last = np.array(sol["phases"][-1]["x"][-1])
            ax.plot(first[i], first[j], "^", color="k", ms=6, label="departure", zorder=6)
            ax.plot(last[i], last[j], "*", color="k", ms=9, label="arrival", zorder=6)
            draw_bodies(ax, mu, i, j)
            ax.set_xlabel(f"{axes_names[i]} [DU]")
            ax.set_ylabel(f"{axes_names[j]} [DU]")
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, lw=0.3)
            days = (sol["phases"][-1]["t"][-1] - sol["phases"][0]["t"][0]) * TU_DAYS
            ax.set_title(f"{label}: ({axes_names[i]}, {axes_names[j]}) SYN, {days:.2f} days")
            if r == 0 and c == 0:
                ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_controls(sols, labels, out):
    fig, axs = plt.subplots(2, len(sols), figsize=(6.5 * len(sols), 8), squeeze=False)
    for c, (sol, label) in enumerate(zip(sols, labels)):
        t, n = control_history(sol)
        ax = axs[0][c]
        for k, (name, col) in enumerate(zip(["n_x", "n_y", "n_z"],
                                            ["tab:blue", "tab:orange", "tab:green"])):
            ax.plot(t, n[:, k], color=col, lw=0.9, label=f"${name[0]}_{name[2]}$ (SSF)")
        ax.set_ylim(-1.05, 1.05)
        ax.set_ylabel("sail normal, SSF [-]")
        ax.set_title(f"{label}: Cartesian control")
        ax.legend(fontsize=8)
        ax.grid(True, lw=0.3)
        ax = axs[1][c]
        cone = np.degrees(np.arccos(np.clip(n[:, 0], -1, 1)))
        clock = np.degrees(np.arctan2(n[:, 1], n[:, 2]))  # n = [cos a, sin a sin d, sin a cos d]
        ax.plot(t, cone, color="tab:purple", lw=0.9, label=r"cone $\alpha$")
        ax.plot(t, clock, ".", color="tab:gray", ms=1.5, label=r"clock $\delta$")
        ax.set_ylim(-185, 185)
        ax.set_yticks(range(-180, 181, 45))
        ax.set_ylabel("angle [deg]")
        ax.set_xlabel("time since departure [days]")
        ax.set_title(f"{label}: cone and clock angles")
        ax.legend(fontsize=8)
        ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("sol", help="solution file (sailtraj.solution.v1), spacecraft 1")
    p.add_argument("--sso", help="target orbit file (sailtraj.orbit.v1)")
    p.add_argument("--sol2", help="second solution (spacecraft 2)")
    p.add_argument("--out", required=True, help="output prefix: PREFIX_trajectory.png, "
                   "PREFIX_control.png")
    a = p.parse_args(argv)
    sols = [load(a.sol, "sailtraj.solution.v1")]
    labels = ["spacecraft 1" if a.sol2 else "transfer"]
    if a.sol2:
        sols.append(load(a.sol2, "sailtraj.solution.v1"))
        labels.append("spacecraft 2")
    sso = load(a.sso, "sailtraj.orbit.v1") if a.sso else None
    plot_trajectories(sols, labels, sso, a.out + "_trajectory.png")
    plot_controls(sols, labels, a.out + "_control.png")
    print(f"wrote {a.out}_trajectory.png, {a.out}_control.png")


if __name__ == "__main__":
    main()
