#!/usr/bin/env python3
"""Designs, verifies and plots one transfer through the sailtraj Python module.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/design_one.py \
        [--guess 52 | --arrival-phase 0.31 --window 1] [--mission M.json] [--out transfer]

Writes OUT.json (the solution, sailtraj.solution.v1) and OUT.png (the trajectory in the
synodic frame and the sail cone angle). Ctrl-C stops the design.
"""
import argparse
import sys

import numpy as np

import sailtraj


def cone_deg(u):
    """Cone angle of SSF sail normals (n, 3) [deg]: the angle from the Sun line (x_SSF)."""
    norm = np.linalg.norm(u, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.degrees(np.arccos(np.clip(u[:, 0] / norm, -1.0, 1.0)))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--guess", type=int, help="guess K of the mission's grid (paper: 0..159)")
    p.add_argument("--arrival-phase", type=float, help="arrival phase [fraction of the period]")
    p.add_argument("--window", type=int, help="transfer window index (paper: 0..3)")
    p.add_argument("--mission", help="mission file (sailtraj.mission.v1); default: the paper's")
    p.add_argument("--out", default="transfer", help="output name without extension")
    a = p.parse_args()
    if a.guess is None and a.arrival_phase is None:
        a.guess = 52

    mission = sailtraj.Mission.load(a.mission) if a.mission else sailtraj.Mission()
    print("target orbit ...", flush=True)
    sso = mission.target_orbit()

    def progress(step):
        print(f"  {step['stage']:8s} step {step['step']:3d}  iterations {step['iterations']:3d}"
              f"  max|F| {step['max_constraint']:.1e}  {step['wall_s']:.2f} s", flush=True)

    r = sailtraj.design_transfer(sso, mission=mission, guess=a.guess,
                                 arrival_phase=a.arrival_phase, window=a.window,
                                 progress=progress)
    print(f"stage reached: {r['stage']} ({r['reason']})")
    if r["solution"] is None:
        return 1
    sol = r["solution"]
    report = sailtraj.verify(sol, sso, mission=mission, expect_heo=r["stage"] == "heo")
    print(f"transfer {r['transfer_days']:.2f} days, perigee "
          f"{r['departure']['perigee_altitude_km']:.1f} km, apogee "
          f"{r['departure']['apogee_altitude_km']:.0f} km; verification "
          f"{'PASSED' if report['passed'] else 'FAILED'}")
    sol.save(a.out + ".json")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax1.plot(sso.x[:, 0], sso.x[:, 1], lw=0.8, color="0.6", label="target orbit")
    for ph in sol.phases:
        ax1.plot(ph["x"][:, 0], ph["x"][:, 1], label=f"{ph['name']} phase",
                 color="tab:purple" if ph["sail_on"] else "tab:green")
        if ph["sail_on"]:
            days = (ph["t"] - sol.phases[0]["t"][0]) * sailtraj.constants.time_unit_days
            ax2.plot(days, cone_deg(ph["u"]), color="tab:purple", label=ph["name"])
    ax1.plot([-sailtraj.constants.mu], [0], "o", color="tab:blue", label="Earth")
    ax1.set(xlabel="x [DU]", ylabel="y [DU]", title=f"{r['transfer_days']:.2f} days (synodic)")
    ax1.set_aspect("equal")
    ax1.legend(fontsize=7)
    ax2.set(xlabel="time since departure [days]", ylabel="cone angle [deg]",
            title="sail cone angle (sail phase)")
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=110)
    print(f"wrote {a.out}.json, {a.out}.png")
    return 0 if report["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
