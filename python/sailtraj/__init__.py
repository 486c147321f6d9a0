"""sailtraj: solar-sail trajectory design in the Earth-Moon system.

The Earth-Moon circular restricted three-body problem with an ideal solar sail, the
12th-order Gauss-Lobatto transcription solved by minimum-norm Gauss-Newton, and the transfer
design process of van den Oever & Heiligers (2018). Units are the paper's dimensionless ones
unless a name carries a unit: 1 DU = 384,400 km, 1 TU = 377,500 s = 4.369 days.

Typical use::

    import sailtraj
    sso = sailtraj.sso()                                  # the paper's target orbit
    r = sailtraj.design_transfer(sso, guess=52)           # one transfer, a dict
    report = sailtraj.verify(r["solution"], sso)          # re-propagation checks
    r["solution"].save("transfer_52.json")
    best = sailtraj.optimize(r["solution"], sso)          # its minimum-time version

Bad input raises ValueError naming the option and its value; a design that does not converge
is a result (its "stage" and "reason" say how far it got), not an exception.

The second mission, the hybrid solar-sail / SEP pole-sitter of Ceriotti & McInnes (2011) in
the Sun-Earth system (units AU, kg, mN)::

    r = sailtraj.pole_sitter(beta0=0.05, d_max=0.016)     # maximum final mass, a dict
    r["solution"].verify()["passed"], r["solution"].final_mass_kg
    r["solution"].save("pole_sitter.json")                # tools/plot_pole_sitter.py draws it

Studies of many designs (parameter sweeps on Dask distributed): ``sailtraj.study`` and
``python3 -m sailtraj.study --help``; imported on first use, as it loads Dask.
"""

from ._sailtraj import (  # noqa: F401
    GuessDesign,
    Mission,
    Orbit,
    PoleSitterSolution,
    Solution,
    constants,
    design_pair,
    design_transfer,
    elements,
    family,
    losl_map,
    mass_budget,
    optimize,
    optimize_pair,
    pole_sitter,
    propagate,
    run_guess_task,
    same_problem_representatives,
    sso,
    verify,
)

__all__ = [
    "GuessDesign",
    "Mission",
    "Orbit",
    "PoleSitterSolution",
    "Solution",
    "constants",
    "design_pair",
    "design_transfer",
    "elements",
    "family",
    "losl_map",
    "mass_budget",
    "optimize",
    "optimize_pair",
    "pole_sitter",
    "propagate",
    "run_guess_task",
    "same_problem_representatives",
    "sso",
    "verify",
]


def __getattr__(name):
    # sailtraj.study on first use (not at import: it is the only part that needs Dask).
    if name == "study":
        import importlib

        return importlib.import_module(".study", __name__)
    raise AttributeError(f"module 'sailtraj' has no attribute '{name}'")
