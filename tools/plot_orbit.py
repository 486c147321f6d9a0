#!/usr/bin/python3
"""Plots sailtraj target orbits (run with Debian's /usr/bin/python3: python3-matplotlib).

  plot_orbit.py orbit SSO.json [MORE.json ...] --out orbit.png
      The orbit(s) of sailtraj.orbit.v1 files in the x-y, x-z and y-z projections of the
      synodic frame, with the Moon and L2 marked, the northern tip (t = 0) and the state half
      a period later (the second spacecraft of the paper's constellation, Fig. 5).
  plot_orbit.py family FAMILY.csv --out family.png
      A `sailtraj family` CSV: every member re-propagated from its tip (half a period, then
      mirrored by the symmetry x(-t) = M x(t)), coloured by the family parameter, in 3-D and
      the three projections, like the paper's Fig. 4; plus period and stability index.

Units: DU (1 DU = 384,400 km). The dynamics are those of lib/sail_model.h (paper Eqs. 2-13).
"""
import argparse
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MU = 0.01215


def l2_x(mu=MU):
    """x of L2 by Newton's method on dU/dx = 0."""
    x = 1 - mu + (mu / 3) ** (1 / 3)
    for _ in range(50):
        d1, d2 = x + mu, x - 1 + mu
        g = x - (1 - mu) * d1 / abs(d1) ** 3 - mu * d2 / abs(d2) ** 3
        dg = 1 + 2 * (1 - mu) / abs(d1) ** 3 + 2 * mu / abs(d2) ** 3
        x -= g / dg
    return x


def rhs(t, s, mu, a0, omega_s, theta_s0, n_ssf):
    """Sail CR3BP right-hand side (paper Eqs. 2-5, 10, 13), SSF normal n_ssf."""
    x, y, z, vx, vy, vz = s
    r1 = math.sqrt((x + mu) ** 2 + y * y + z * z)
    r2 = math.sqrt((x - 1 + mu) ** 2 + y * y + z * z)
    k1, k2 = (1 - mu) / r1 ** 3, mu / r2 ** 3
    ax = 2 * vy + x - k1 * (x + mu) - k2 * (x - 1 + mu)
    ay = -2 * vx + y - (k1 + k2) * y
    az = -(k1 + k2) * z
    if a0 != 0.0:
        ang = omega_s * t + theta_s0
        c, s_ = math.cos(ang), math.sin(ang)
        # SSF axes in SYN: r43 = -r4, theta = z x r43, phi = z.
        n_syn = (-c * n_ssf[0] - s_ * n_ssf[1], s_ * n_ssf[0] - c * n_ssf[1], n_ssf[2])
        f = a0 * n_ssf[0] ** 2
        ax += f * n_syn[0]
        ay += f * n_syn[1]
        az += f * n_syn[2]
    return np.array([vx, vy, vz, ax, ay, az])


def propagate(s0, t0, t1, steps, **model):
    """Classical RK4 (plotting only; the library's DOP853 makes the orbit files)."""
    h = (t1 - t0) / steps
    out = np.empty((steps + 1, 6))
    out[0] = s = np.array(s0, dtype=float)
    t = t0
    for i in range(steps):
        k1 = rhs(t, s, **model)
        k2 = rhs(t + h / 2, s + h / 2 * k1, **model)
        k3 = rhs(t + h / 2, s + h / 2 * k2, **model)
        k4 = rhs(t + h, s + h * k3, **model)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = t0 + (i + 1) * h
        out[i + 1] = s
    return out


def mark_bodies(ax, i, j):
    moon = np.array([1 - MU, 0.0, 0.0])
    l2 = np.array([l2_x(), 0.0, 0.0])
    ax.plot(moon[i], moon[j], "o", color="0.4", ms=7, label="Moon")
    ax.plot(l2[i], l2[j], "kx", ms=7, label="L2")


PROJECTIONS = [(0, 1, "x [DU]", "y [DU]"), (0, 2, "x [DU]", "z [DU]"),
               (1, 2, "y [DU]", "z [DU]")]


def plot_orbits(files, out):
    orbits = []
    for f in files:
        with open(f) as fh:
            d = json.load(fh)
        orbits.append((f, np.array(d["t"]), np.array(d["x"]), d))
    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    colors = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for k, (name, t, x, d) in enumerate(orbits):
        col = colors[k % len(colors)]
        half = int(np.argmin(abs(t - t[-1] / 2)))
        model = d.get("model", {})
        label = "%s (a0 = %g, theta_s0 = %.4g)" % (name.split("/")[-1], model.get("a0", 0),
                                                    model.get("theta_s0", 0))
        for ax, (i, j, li, lj) in zip(axes, PROJECTIONS):
            ax.plot(x[:, i], x[:, j], color=col, lw=1, label=label)
            ax.plot(x[0, i], x[0, j], "^", color=col, ms=8)
            ax.plot(x[half, i], x[half, j], "v", color=col, ms=8)
    for ax, (i, j, li, lj) in zip(axes, PROJECTIONS):
        mark_bodies(ax, i, j)
        ax.set_xlabel(li)
        ax.set_ylabel(lj)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower left", bbox_to_anchor=(0.0, 1.02), ncol=2)
    fig.suptitle("Target orbit(s), synodic frame: ^ t = 0 (northern tip), v t = T/2 "
                 "(second spacecraft)")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.savefig(out, dpi=120)
    print("wrote", out)


def plot_family(path, out):
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        sys.exit("plot_orbit.py: %s has no members" % path)
    pname = [k for k in rows[0] if k.startswith("param_")][0]
    values = np.array([float(r[pname]) for r in rows])
    norm = plt.Normalize(values.min(), values.max())
    cmap = plt.get_cmap("viridis")
    fig = plt.figure(figsize=(17, 10))
    fig.subplots_adjust(left=0.05, right=0.88, wspace=0.35, hspace=0.3)
    ax3 = fig.add_subplot(2, 3, 1, projection="3d")
    proj = [fig.add_subplot(2, 3, k) for k in (2, 3, 4)]
    ax_p = fig.add_subplot(2, 3, 5)
    ax_n = fig.add_subplot(2, 3, 6)
    mirror = np.array([1, -1, 1, -1, 1, -1])
    for r, v in zip(rows, values):
        tip = [float(r[k]) for k in ("x0", "y0", "z0", "vx0", "vy0", "vz0")]
        period = float(r["period"])
        cone = float(r["cone"])
        model = dict(mu=MU, a0=float(r["a0"]), omega_s=0.9252, theta_s0=float(r["theta_s0"]),
                     n_ssf=(math.cos(cone), 0.0, math.sin(cone)))
        steps = max(400, int(period / 2 / 1e-3))
        first = propagate(tip, 0.0, period / 2, steps, **model)
        x = np.vstack([first, (first[::-1] * mirror)[1:]])  # x(T - s) = M x(s)
        col = cmap(norm(v))
        ax3.plot(x[:, 0], x[:, 1], x[:, 2], color=col, lw=0.8)
        for ax, (i, j, li, lj) in zip(proj, PROJECTIONS):
            ax.plot(x[:, i], x[:, j], color=col, lw=0.8)
    for ax, (i, j, li, lj) in zip(proj, PROJECTIONS):
        mark_bodies(ax, i, j)
        ax.set_xlabel(li)
        ax.set_ylabel(lj)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    ax3.scatter([1 - MU], [0], [0], color="0.4", s=30)
    ax3.scatter([l2_x()], [0], [0], color="k", marker="x", s=30)
    ax3.set_xlabel("x [DU]")
    ax3.set_ylabel("y [DU]")
    ax3.set_zlabel("z [DU]")
    label = pname[len("param_"):]
    ax_p.plot(values, [float(r["period"]) for r in rows], "o-")
    ax_p.set_xlabel(label)
    ax_p.set_ylabel("period [TU]")
    ax_p.grid(alpha=0.3)
    ax_n.semilogy(values, [abs(float(r["nu1"])) for r in rows], "o-", label="|nu1|")
    ax_n.semilogy(values, [max(abs(float(r["nu2"])), 1e-3) for r in rows], "s-", label="|nu2|")
    ax_n.set_xlabel(label)
    ax_n.set_ylabel("stability index")
    ax_n.legend()
    ax_n.grid(alpha=0.3)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, cax=fig.add_axes([0.91, 0.3, 0.015, 0.4]), label=label)
    fig.suptitle("%s: %d members (%s from %g to %g)" % (path.split("/")[-1], len(rows), label,
                                                       values.min(), values.max()))
    fig.savefig(out, dpi=110)
    print("wrote", out)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="what", required=True)
    po = sub.add_parser("orbit", help="orbit file(s) in three projections")
    po.add_argument("files", nargs="+")
    po.add_argument("--out", default="orbit.png")
    pf = sub.add_parser("family", help="a family CSV")
    pf.add_argument("file")
    pf.add_argument("--out", default="family.png")
    a = p.parse_args()
    if a.what == "orbit":
        plot_orbits(a.files, a.out)
    else:
        plot_family(a.file, a.out)


if __name__ == "__main__":
    main()
