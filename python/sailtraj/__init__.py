"""sailtraj: solar-sail trajectory design in the Earth-Moon system.

What it does
------------
Designs transfers of a solar sail from a highly elliptical parking orbit (HEO) to a
sail-displaced orbit near the Earth-Moon L2 point: the circular restricted three-body
problem with an ideal sail, a 12th-order Gauss-Lobatto transcription solved by
minimum-norm Gauss-Newton, and the design process of van den Oever & Heiligers (2018)
(LOSL initial guess, then rate, GEO, perigee and HEO continuation stages). It verifies
designs by re-propagation, optimizes them (IPOPT: minimum time or minimum apogee) and
designs a second spacecraft sharing the launch.

Units
-----
The paper's dimensionless units unless a name carries a unit (``_km``, ``_deg``,
``_days``, ``_s``, ``_kg``): 1 DU = 384,400 km, 1 TU = 377,500 s = 4.369 days; states
are [DU, DU/TU], accelerations [DU/TU^2] (a0 = 0.1 is the paper's sail).

Example
-------
>>> import sailtraj
>>> orbit = sailtraj.sso()                               # the paper's target orbit, 0.1 s
>>> r = sailtraj.design_transfer(orbit, guess=52)        # skipped: a design: ~10 s  # doctest: +SKIP
>>> r["stage"], r["transfer_days"]                       # doctest: +SKIP
>>> report = sailtraj.verify(r["solution"])              # skipped: re-propagation  # doctest: +SKIP
>>> r["solution"].save("transfer_52.json")               # doctest: +SKIP
>>> best = sailtraj.optimize(r["solution"], orbit)       # skipped: minimum time  # doctest: +SKIP
>>> m = sailtraj.mission(perigee_altitude_km=300)        # a mission, by keyword
>>> m.replace(rate_limit=False).rate_limit
False
>>> sailtraj.__version__
'0.2.0'

Bad input raises ValueError naming the option, its value and the allowed values
(TypeError for a wrong type); a design that does not converge is a result (its "stage"
and "reason" say how far it got), not an exception. Every entry point has an explicit
signature (``help(sailtraj.design_transfer)``); keyword options shown as ``<default>``
take the mission's value (docs/mission-format.md lists every field, unit and range).

The second mission, the hybrid solar-sail / SEP pole-sitter of Ceriotti & McInnes (2011) in
the Sun-Earth system (units AU, kg, mN): ``sailtraj.pole_sitter(beta0=0.05, d_max=0.016)``
(docs/pole-sitter.md; tools/plot_pole_sitter.py draws a saved solution).

The displaced geostationary orbits of Heiligers' thesis (Ch. 3; units km, kg, N, days):
``sailtraj.dgeo_steady(beta0=0.05, seasonal_switch=True)`` marches the hybrid sail/SEP
steering over a year, ``sailtraj.dgeo_budget(...)`` gives a column of its Table 3.2
(docs/dgeo.md).

Where next
----------
- ``help(sailtraj.design_transfer)``, ``verify``, ``optimize``, ``design_pair``: the
  design process; ``sso``, ``family``, ``losl_map``: orbits and guesses.
- ``sailtraj.mission(**fields)``, ``Mission.load(path)``, ``Mission.replace``: missions
  (docs/mission-format.md); ``Solution`` (docs/solution-format.md): results, saved
  with ``save`` and read by the ``sailtraj`` command line.
- ``sailtraj.study`` and ``python3 -m sailtraj.study --help``: parameter sweeps of many
  designs on Dask distributed (imported on first use, as it loads Dask).
"""

__version__ = "0.2.0"  # = CMakeLists.txt's project(sailtraj VERSION ...) (test_api.py)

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
    ephemeris,
    ephemeris_orbit,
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
from .api import (  # noqa: F401  (Python signatures over the compiled functions)
    DEFAULT,
    dgeo_budget,
    dgeo_steady,
    dgeo_transfer,
    design_pair,
    design_transfer,
    losl_map,
    mass_budget,
    mission,
    optimize,
    pole_sitter,
    pole_sitter_transfer,
    sso,
    verify,
)
from .api import _replace

Mission.replace = _replace
del _replace

# Docstrings (with units) of the Solution properties that have none in the bindings.
for _name, _doc in {
    "phases": "The phases as a list of dicts: name, control, sail_on, t (n,) [TU], "
              "x (n, 6) [DU, DU/TU], u (n, 3) SSF sail normals, udot (n, 3) [1/TU].",
    "departure": "The osculating departure elements (Earth-centred, at the first node) as "
                 "a dict: a_km [km], e, i_deg, raan_deg, argp_deg, ta_deg [deg], "
                 "perigee_altitude_km, apogee_altitude_km [km].",
    "transfer_days": "Transfer time [days]: the last phase's final node time minus the "
                     "first phase's initial one (ballistic phase included).",
    "phi20_deg": "phi_2,0 of the HEO stage [deg].",
    "a0": "The model's characteristic acceleration [DU/TU^2].",
    "theta_s0": "The model's Sun angle at the start [rad].",
    "converged": "True when the solver's summary says converged.",
}.items():
    _prop = getattr(Solution, _name)
    if not _prop.__doc__:
        setattr(Solution, _name, property(_prop.fget, doc=_doc))
del _name, _doc, _prop

__all__ = [
    "__version__",
    "DEFAULT",
    "GuessDesign",
    "Mission",
    "Orbit",
    "PoleSitterSolution",
    "Solution",
    "constants",
    "design_pair",
    "dgeo_budget",
    "dgeo_steady",
    "dgeo_transfer",
    "design_transfer",
    "elements",
    "ephemeris",
    "ephemeris_orbit",
    "family",
    "losl_map",
    "mass_budget",
    "mission",
    "optimize",
    "optimize_pair",
    "pole_sitter",
    "pole_sitter_transfer",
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
