"""Python signatures and numpydoc docstrings for sailtraj's entry points.

Each function here forwards to the compiled function of the same name in
``sailtraj._sailtraj``. Keyword options left at ``<default>`` are not passed, so every default,
every range check and every error message stays in the one C++ path (the field table of
``scenarios/formats/field_reader.h``, the same one the mission reader and the command line
use). Results and exceptions are those of the compiled function.
"""

import json as _json

from . import _sailtraj

__all__ = [
    "DEFAULT",
    "dgeo_budget",
    "dgeo_steady",
    "dgeo_transfer",
    "design_pair",
    "design_transfer",
    "losl_map",
    "mass_budget",
    "mission",
    "optimize",
    "pole_sitter",
    "pole_sitter_transfer",
    "sso",
    "verify",
]


class _Default:
    """The value of a keyword option not given: the C++ default applies."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self):
        return "<default>"

    def __reduce__(self):
        return (_Default, ())


#: Marks a keyword option not given (shown as ``<default>`` in signatures); the
#: docstrings give the value the C++ side then uses.
DEFAULT = _Default()


def _given(options):
    return {k: v for k, v in options.items() if v is not DEFAULT}


# The transfer options (design_transfer, design_pair): docs/mission-format.md's fields by
# their keyword (the field's last part), in the order of bind_design.cc's MissionWithKeywords.
_TRANSFER_OPTIONS = """\
rate_limit : bool, default True
    Eq. 45 (the sail's rotation-rate limit) on. Field path_constraints.rate_limit.
max_rotation_rate_deg_per_day : float, default 20 [deg/day]
    Eq. 45 bound, in [0.001, 1e+06].
min_earth_altitude_km : float, default 3000 [km]
    Minimum altitude above the Earth (Eq. 43), in [0, 1e+06].
min_moon_altitude_km : float, default 6952 [km]
    Minimum altitude above the Moon (Eq. 44, four Moon radii), in [0, 1e+06].
rate_steps : int, default 10
    Rate-limit continuation steps (0: at once), in [0, 1000].
geo_steps : int, default 10
    Continuation steps of the departure radius to GEO, in [1, 1000].
perigee_steps : int, default 20
    Continuation steps of the perigee to its target, in [1, 1000].
heo_steps : int, default 1
    Continuation steps of (i, argp) to the HEO's, in [1, 1000].
perigee_altitude_km : float, default 250 [km]
    HEO perigee altitude (Sec. 3.2), in [100, 1e+06].
inclination_deg : float, default 6 [deg]
    HEO inclination (ECI), in [0, 180].
argp_deg : float, default 178 [deg]
    HEO argument of perigee (ECI), in [-360, 360].
ballistic_days : float, default 1 [days]
    Ballistic phase before the sail deploys, in [0.001, 100].
refine_mesh : bool, default True
    Refine the mesh after every continuation step.
max_segments : int, default 1500
    Mesh segments per phase at most, in [10, 100000].
stop_after_perigee : bool, default False
    End the design after the perigee stage (no HEO stage).
max_step_halvings : int, default 6
    Failed continuation steps retried per stage, in [0, 50].
max_iterations : int, default 100
    Gauss-Newton iterations per solve, in [1, 100000].
progress_window : int, default 20
    A solve whose ||F|| falls by less than progress_min_reduction over this many
    iterations stalls (0 = off), in [0, 100000].
progress_min_reduction : float, default 5
    The factor of that rule, in [1.000001, 1e+12].
watchdog_steps : int, default 0 (off)
    Full steps that may raise ||F|| that many times in a row (D103), in [0, 100].
watchdog_max_increase : float, default 100
    The largest rise of ||F|| the watchdog accepts, in [1, 1e+12].
reuse_factorization_ratio : float, default 0.1
    Chord steps after a full step that contracted ||F|| by that ratio (0 = off), in
    [0, 0.99].
refinement_tolerance : float, default 1e-8
    The step's refinement is skipped when its first solve leaves ||J DX + F|| below
    this x ||F|| (D105), in [0, 0.99].
fast_step_iterations : int, default 0 (off)
    A step converged in at most this many iterations doubles the next, in [0, 100000].
slow_step_iterations : int, default 0 (off)
    A step that took more than this many halves the next (must exceed fast), in
    [0, 100000].
secant_predictor : bool, default True
    Start each step after a stage's second from the secant through the last two
    converged steps (False with globalization='line-search' and progress_window=0 is
    the paper's method, data/paper-mission.json).
fold_lengthen_days : float, default 0 (off) [days]
    A stage stopped at a fold moves the departure that much earlier and goes on (D104;
    0.5 in data/lengthen-mission.json), in [0, 30].
max_fold_lengthenings : int, default 8
    Lengthenings in one design at most, in [0, 10000].
globalization : {'dogleg', 'line-search'}, default 'dogleg'
    Dogleg trust region or the paper's line search (Eq. 55).
linear_solver : {'envelope', 'spqr', 'cholmod', 'umfpack', 'dense'}, default 'envelope'
    Backend of the minimum-norm step.
spqr_step : {'semi-normal', 'apply-q'}, default 'semi-normal'
    With linear_solver='spqr': the step from R alone plus one refinement, or by Q."""

_OTHER = """\
**other_options
    Any other keyword is passed on and rejected by the C++ side: ValueError
    "unknown option 'NAME' (known: ...)"."""

_DEFAULTS_NOTE = """\
Every keyword option shown as ``<default>`` in the signature is passed on only when given;
when a mission is given its value is the default, else the value below (the paper's
mission, docs/mission-format.md)."""


def _doc(text, **parts):
    def wrap(f):
        f.__doc__ = text.format(**parts)
        return f

    return wrap


@_doc(
    """Design one transfer from a parking HEO to the target orbit (paper Secs. 7.1-7.3).

The LOSL guess for ``guess`` K (arrival phase (K mod 40)/40 of the orbit's period,
window K div 40), or for ``arrival_phase`` and ``window``, then the rate, GEO, perigee and
HEO continuation stages. Takes several seconds to a minute.

{note}

Parameters
----------
sso : Orbit, optional
    The target orbit (``sailtraj.sso()``). None: the mission's target orbit.
mission : Mission or str or os.PathLike, optional
    A mission or a mission file (docs/mission-format.md): sets every option and the
    guess grid first; the keywords below override it. None: the paper's mission.
guess : int, optional
    Guess K of the mission's grid, in [0, grid size - 1] ([0, 159] for the paper's).
arrival_phase : float, optional
    Arrival phase in [0, 1) of the orbit's period (with ``window``, instead of guess).
window : int, optional
    Maximum-transfer-time window, in [0, 3] for the paper's grid (3, 4, 5, 6 pi TU).
progress : callable, optional
    ``progress(step: dict)`` after every continuation step (stage, step, converged,
    iterations, max_constraint, segments, wall_s and the solve's time split
    jacobian_s, factorization_s, solve_s, line_search_s [s]); returning False stops
    the design, which keeps its last converged work.
{options}
{other}

Returns
-------
dict
    stage (the last stage completed: 'rate', 'geo', 'perigee' or 'heo'), reason,
    completed, stopped_by_callback, arrival_phase, window, transfer_days [days],
    apogee_altitude_km [km], departure (osculating elements: a_km, e, i_deg, raan_deg,
    argp_deg, ta_deg, perigee_altitude_km, apogee_altitude_km), steps (list of dicts),
    wall_s [s], the solutions of the stages reached (geo, perigee, heo; None when not
    reached), solution (the last one) and partial (True when the design stopped short
    of its end with a solution). A design that does not converge is a result, not an
    exception.

Raises
------
ValueError
    A bad option, naming the field, its value and the allowed values; an unknown
    option; neither or both of guess and (arrival_phase, window).
TypeError
    An option of the wrong type.
KeyboardInterrupt
    Ctrl-C during the design.

See Also
--------
verify, optimize, design_pair

Examples
--------
>>> import sailtraj
>>> orbit = sailtraj.sso()
>>> r = sailtraj.design_transfer(orbit, guess=52)  # skipped: about 10 s  # doctest: +SKIP
>>> r["stage"], round(r["transfer_days"])  # doctest: +SKIP
('heo', ...)
>>> sailtraj.design_transfer(orbit, guess=52, perigee_altitude_km=-300)
Traceback (most recent call last):
...
ValueError: parking_orbit.perigee_altitude_km: value -300 is outside [100, 1e+06] km
""",
    note=_DEFAULTS_NOTE,
    options=_TRANSFER_OPTIONS,
    other=_OTHER,
)
def design_transfer(sso=None, *, mission=None, guess=None, arrival_phase=None, window=None,
                    progress=None, rate_limit=DEFAULT, max_rotation_rate_deg_per_day=DEFAULT,
                    min_earth_altitude_km=DEFAULT, min_moon_altitude_km=DEFAULT,
                    rate_steps=DEFAULT, geo_steps=DEFAULT, perigee_steps=DEFAULT,
                    heo_steps=DEFAULT, perigee_altitude_km=DEFAULT, inclination_deg=DEFAULT,
                    argp_deg=DEFAULT, ballistic_days=DEFAULT, refine_mesh=DEFAULT,
                    max_segments=DEFAULT, stop_after_perigee=DEFAULT,
                    max_step_halvings=DEFAULT, max_iterations=DEFAULT,
                    progress_window=DEFAULT, progress_min_reduction=DEFAULT,
                    watchdog_steps=DEFAULT, watchdog_max_increase=DEFAULT,
                    reuse_factorization_ratio=DEFAULT, refinement_tolerance=DEFAULT,
                    fast_step_iterations=DEFAULT, slow_step_iterations=DEFAULT,
                    secant_predictor=DEFAULT, fold_lengthen_days=DEFAULT,
                    max_fold_lengthenings=DEFAULT, globalization=DEFAULT,
                    linear_solver=DEFAULT, spqr_step=DEFAULT, **other_options):
    kw = dict(locals())
    kw.pop("sso")
    kw.update(kw.pop("other_options"))
    return _sailtraj.design_transfer(sso, **_given(kw))


@_doc(
    """Design spacecraft 2 for spacecraft 1's transfer ``sc1`` (paper Sec. 7.4).

The same launch as spacecraft 1 (``departure='same-heo'``: its HEO constraints;
``'same-state'``: its six states), arriving half an orbit period later. Takes tens of
seconds.

{note}

Parameters
----------
sso : Orbit or None
    The target orbit; None: the mission's.
sc1 : Solution
    Spacecraft 1's solution (``design_transfer(...)["solution"]``).
mission : Mission or str or os.PathLike, optional
    As for design_transfer.
departure : {{'same-heo', 'same-state'}}, optional
    What spacecraft 2 shares with spacecraft 1; '' (default): the mission's choice
    ('same-heo' for the paper's).
progress : callable, optional
    As for design_transfer; returning False stops after the current step.
{options}
turn_nodes : int, default 50
    Nodes of the turn phase, in [3, 10000].
departure_steps : int, default 10
    Departure continuation steps, in [1, 1000].
{other}

Returns
-------
dict
    converged, reason, stopped_by_callback, solution (spacecraft 2's; None unless
    converged or partial), transfer_days [days], sc1_departure and sc2_departure
    (osculating elements as in design_transfer), steps, wall_s [s],
    target_time_offset (P/2 [TU]: pass it to verify) and partial.

Raises
------
ValueError, TypeError, KeyboardInterrupt
    As for design_transfer.
""",
    note=_DEFAULTS_NOTE,
    options=_TRANSFER_OPTIONS,
    other=_OTHER,
)
def design_pair(sso, sc1, *, mission=None, departure="", progress=None, rate_limit=DEFAULT,
                max_rotation_rate_deg_per_day=DEFAULT, min_earth_altitude_km=DEFAULT,
                min_moon_altitude_km=DEFAULT, rate_steps=DEFAULT, geo_steps=DEFAULT,
                perigee_steps=DEFAULT, heo_steps=DEFAULT, perigee_altitude_km=DEFAULT,
                inclination_deg=DEFAULT, argp_deg=DEFAULT, ballistic_days=DEFAULT,
                refine_mesh=DEFAULT, max_segments=DEFAULT, stop_after_perigee=DEFAULT,
                max_step_halvings=DEFAULT, max_iterations=DEFAULT, progress_window=DEFAULT,
                progress_min_reduction=DEFAULT, watchdog_steps=DEFAULT,
                watchdog_max_increase=DEFAULT, reuse_factorization_ratio=DEFAULT,
                refinement_tolerance=DEFAULT, fast_step_iterations=DEFAULT,
                slow_step_iterations=DEFAULT, secant_predictor=DEFAULT,
                fold_lengthen_days=DEFAULT, max_fold_lengthenings=DEFAULT,
                globalization=DEFAULT, linear_solver=DEFAULT, spqr_step=DEFAULT,
                turn_nodes=DEFAULT, departure_steps=DEFAULT, **other_options):
    kw = dict(locals())
    kw.pop("sso")
    kw.pop("sc1")
    kw.update(kw.pop("other_options"))
    return _sailtraj.design_pair(sso, sc1, **_given(kw))


@_doc(
    """Verify a solution by re-propagation against the target orbit.

Checks the dynamics, the path constraints, the arrival (at t_f + target_time_offset
[TU]) and the departure, as ``sailtraj verify FILE`` does. The solution's design block
gives the defaults: the target orbit (its file, regenerated from its SSO parameters or
embedded), the mission's constraints and parking orbit, the HEO checks (heo and pair
stages) and the target-time offset; ``target``, ``mission`` and the keywords override
them. Keyword options shown as ``<default>`` are passed on only when given.

Parameters
----------
solution : Solution
    The trajectory to check.
target : Orbit, optional
    The target orbit; None: from the design block.
mission : Mission or str or os.PathLike, optional
    Overrides the design block's mission.
target_time_offset : float [TU], optional
    Arrival at the target's state at t_f + this (a pair's spacecraft 2: P/2).
expect_heo : bool, optional
    Check the departure against the parking HEO.
rate_limit : bool, optional
    Check Eq. 45.
propagation_tolerance : float [DU], optional
    Allowed re-propagation mismatch.
min_earth_altitude_km, min_moon_altitude_km : float [km], optional
    Path-constraint bounds.
max_rotation_rate_deg_per_day : float [deg/day], optional
    Eq. 45 bound.
perigee_altitude_km : float [km], optional
inclination_deg, argp_deg : float [deg], optional
    The parking HEO's.
{other}

Returns
-------
dict
    passed, checks (list of dicts: name, value, bound, tolerance, relation, unit,
    pass, detail), transfer_days [days], max_mismatch_du [DU],
    max_position_mismatch_km [km], min_earth_altitude_km, min_moon_altitude_km [km],
    max_rate_deg_per_day [deg/day], perigee_altitude_km, apogee_altitude_km [km],
    departure (osculating elements) and failure.

Raises
------
ValueError
    What is missing when target is None and the design block cannot give it; a bad or
    unknown option.
TypeError
    An option of the wrong type.

Examples
--------
>>> report = sailtraj.verify(r["solution"])  # skipped: needs a design  # doctest: +SKIP
>>> report["passed"]  # doctest: +SKIP
True
""",
    other=_OTHER,
)
def verify(solution, target=None, *, mission=None, target_time_offset=DEFAULT,
           expect_heo=DEFAULT, rate_limit=DEFAULT, propagation_tolerance=DEFAULT,
           min_earth_altitude_km=DEFAULT, min_moon_altitude_km=DEFAULT,
           max_rotation_rate_deg_per_day=DEFAULT, perigee_altitude_km=DEFAULT,
           inclination_deg=DEFAULT, argp_deg=DEFAULT, **other_options):
    kw = dict(locals())
    kw.pop("solution")
    kw.pop("target")
    kw.update(kw.pop("other_options"))
    return _sailtraj.verify(solution, target, **_given(kw))


def optimize(solution, target=None, *, objective="min-time", mission=None, hessian="exact",
             max_iterations=1000, max_meshes=8, target_time_offset=None, refine_mesh=True,
             progress=None):
    """The optimal version of a feasible transfer, solved by IPOPT.

    On the same Gauss-Lobatto transcription, for a transfer's HEO-stage solution or a
    pair's spacecraft 2. Every constraint of the mission holds as an inequality. IPOPT
    starts from the last continuation point that re-propagates, inside a moving trust box
    (every variable within 0.05 of the box's centre, the box moved until the optimum touches
    no side); where its optimum does not re-propagate to 1e-9 DU, those segments are bisected
    and IPOPT runs again, and a second mesh with every segment bisected checks that the
    objective settled (mesh refinement). The optimum is re-solved by Gauss-Newton and, with a
    target orbit, the altitude back-off runs and the result is verified. Without a verified
    optimum the call is not ok, ``partial`` is True and ``solution`` is the best verified
    point (a coarser mesh's optimum, else the continuation's; as ``design_transfer`` returns
    its last converged step). Takes 15 s to a minute.

    Parameters
    ----------
    solution : Solution
        A feasible transfer (``design_transfer(...)["solution"]``).
    target : Orbit, optional
        The target orbit; None: the file's design block's (or the mission's).
    objective : {'min-time', 'min-apogee'}, default 'min-time'
        Transfer time [TU] (departure epoch free, the one-day ballistic phase and the
        arrival fixed) or the departure orbit's apogee [DU] (the launcher-mass
        objective).
    mission : Mission or str or os.PathLike, optional
        Its constraints; None: the design block's, else the paper's.
    hessian : {'exact', 'differences', 'limited-memory'}, default 'exact'
        The transcription's own second derivatives, central differences of the
        Lagrangian's gradient, or IPOPT's L-BFGS.
    max_iterations : int, default 1000
        IPOPT iterations, in [0, 1000000] (0: the continuation only).
    max_meshes : int, default 8
        Meshes the refinement may solve, in [1, 100]; one stopped there is not ok, and the
        partial ``solution`` is its last optimum that re-propagated when that verifies and
        beats the continuation's point, else the continuation's.
    target_time_offset : float [TU], optional
        None: the design block's (0 for spacecraft 1); else in [-1e+06, 1e+06].
    refine_mesh : bool, default True
        Re-solve on an equidistributed mesh.
    progress : callable, optional
        ``progress(it: dict)`` every NLP iteration; returning False stops the call (ok
        False, no solution).

    Returns
    -------
    dict
        ok, reason, solution (the result when ok; the verified continuation point when
        partial; else None), partial (bool), meshes (per NLP solve:
        segments, iterations, converged, objective, max_mismatch_du [DU],
        flagged_segments, seconds), days_before, days_after [days],
        apogee_altitude_before_km, apogee_altitude_after_km [km], objective_before,
        objective_after [TU or DU], nlp (iterations, kkt_error, constraint_violation,
        dual_infeasibility, time split [s]), restore_iterations, verified, wall_s [s].

    Raises
    ------
    ValueError
        An unusable start (not a transfer, not feasible for the mission) or option.
    KeyboardInterrupt
        Ctrl-C.

    Examples
    --------
    >>> best = sailtraj.optimize(r["solution"], orbit)  # skipped: about a minute  # doctest: +SKIP
    >>> best["ok"], best["days_after"] < best["days_before"]  # doctest: +SKIP
    (True, True)
    """
    return _sailtraj.optimize(solution, target, objective=objective, mission=mission,
                              hessian=hessian, max_iterations=max_iterations,
                              max_meshes=max_meshes, target_time_offset=target_time_offset,
                              refine_mesh=refine_mesh, progress=progress)


def sso(*, a0=DEFAULT, pitch_deg=DEFAULT, theta_s0=DEFAULT, synodic_periods=DEFAULT,
        revolutions=DEFAULT, samples=DEFAULT, **other_options):
    """Generate the paper's target orbit (Sec. 3.1), a sail-displaced L2 orbit.

    The two-synodic-period sail-displaced L2 vertical Lyapunov orbit, continued in a0 from
    the natural three-revolution orbit. Takes about 0.1 s. Keyword options shown as
    ``<default>`` are passed on only when given (the values below are the C++ defaults,
    the mission's target_orbit.sso fields).

    Parameters
    ----------
    a0 : float, default 0.1 [DU/TU^2]
        The sail's characteristic acceleration, in [0, 10].
    pitch_deg : float, default -35.26 [deg]
        Fixed cone angle of the orbit's steering, in [-90, 90].
    theta_s0 : float, default pi [rad]
        Sun angle at the northern tip: 0 or pi.
    synodic_periods : int, default 2
        Period in synodic periods, in [1, 12].
    revolutions : int, default 3
        Revolutions of the natural start, in [0, 12] (0: the fewest that fit, as
        ``sailtraj sso --revolutions 0``).
    samples : int, default 400
        Table intervals, in [200, 100000].
    **other_options
        Rejected by the C++ side: ValueError "unknown option ...".

    Returns
    -------
    Orbit
        The orbit as a table over one period.

    Raises
    ------
    RuntimeError
        The continuation fails.
    ValueError, TypeError
        A bad option (naming the field and the allowed values) or an unknown one.

    Examples
    --------
    >>> orbit = sailtraj.sso()
    >>> isinstance(orbit, sailtraj.Orbit)
    True
    >>> sailtraj.sso(pitch_deg=100)
    Traceback (most recent call last):
    ...
    ValueError: target_orbit.sso.pitch_deg: value 100 is outside [-90, 90] deg
    """
    kw = dict(locals())
    kw.update(kw.pop("other_options"))
    return _sailtraj.sso(**_given(kw))


def losl_map(orbit, *, samples=DEFAULT, max_days=DEFAULT, jobs=DEFAULT,
             stop_earth_altitude_km=DEFAULT, max_earth_distance_du=DEFAULT, transfer_a0=DEFAULT,
             tolerance=DEFAULT, **other_options):
    """The LOSL map (paper Fig. 11): backward locally-optimal steering arcs.

    Arcs from ``samples`` arrival phases of the orbit, integrated backward up to
    ``max_days``. Keyword options shown as ``<default>`` are passed on only when given.

    Parameters
    ----------
    orbit : Orbit
        The target orbit.
    samples : int, default 2000
        Arrival phases, evenly spaced over the period.
    max_days : float, default 365 [days]
        Longest arc.
    jobs : int, default 2
        Threads.
    stop_earth_altitude_km : float, default 250 [km]
        An arc stops when it reaches this altitude above the Earth.
    max_earth_distance_du : float, default 2 [DU]
        An arc stops beyond this distance from the Earth.
    transfer_a0 : float, default the orbit's a0 [DU/TU^2]
        The transfer's characteristic acceleration (``sailtraj losl-map --transfer-a0``).
    tolerance : float, default 1e-12
        DOP853's relative and absolute tolerance (``--tolerance``), in (0, 1e-3).
    **other_options
        Rejected by the C++ side: ValueError "unknown option ...".

    Returns
    -------
    dict
        Arrays per sample: arrival_phase [P], stop_days [days], min_earth_altitude_km
        [km], stop (why each arc stopped); quickest_phase [P] and quickest_days [days] of
        the quickest arc reaching the altitude; wall_s [s].

    Examples
    --------
    >>> m = sailtraj.losl_map(sailtraj.sso(), samples=20, max_days=100)
    >>> len(m["arrival_phase"])
    20
    """
    kw = dict(locals())
    kw.pop("orbit")
    kw.update(kw.pop("other_options"))
    return _sailtraj.losl_map(orbit, **_given(kw))


def mass_budget(a0=0.1, mass_kg=1160.0):
    """The mass budget of paper Tables 4-5.

    Parameters
    ----------
    a0 : float, default 0.1 [DU/TU^2]
        Characteristic acceleration.
    mass_kg : float, default 1160 [kg]
        Spacecraft mass.

    Returns
    -------
    dict
        a0 [DU/TU^2], a0_mm_s2 [mm/s^2], beta0 (lightness number), spacecraft_mass_kg,
        sail_area_m2 [m^2], sail_side_m [m], sail_mass_kg [kg], rows_kg (subsystem masses
        [kg]), feasible and message.

    Examples
    --------
    >>> b = sailtraj.mass_budget()
    >>> round(b["sail_side_m"], 1), round(b["beta0"], 4)
    (185.7, 0.0455)
    """
    return _sailtraj.mass_budget(a0, mass_kg)


def pole_sitter(*, beta0, d_max=None, d_min=0.002, isp_s=3200.0, m0_kg=1000.0, segments=20,
                refine=(), progress=None):
    """The hybrid solar-sail / SEP pole-sitter of maximum final mass over one year.

    Ceriotti & McInnes (2011) in the Sun-Earth system (docs/pole-sitter.md), solved by
    continuation in d_max from the inverse method's flat orbit at 0.012 AU (a step each
    0.2-2 s at 20 segments, 1-15 s at 120, with exact Hessians).

    Parameters
    ----------
    beta0 : float
        The sail lightness number at m0 (required).
    d_max : float [AU], optional
        Bound on the distance from the Earth; None: none.
    d_min : float, default 0.002 [AU]
        Least distance from the Earth.
    isp_s : float, default 3200 [s]
        SEP specific impulse (g0 = 9.81 m/s^2).
    m0_kg : float, default 1000 [kg]
        Initial mass.
    segments : int, default 20
        Segments of the GL7 mesh.
    refine : sequence of int, default ()
        Finer meshes solved after it, each in [2, 2000] and above the one before.
    progress : callable, optional
        ``progress(step: dict)`` sees each solve; returning False stops after it.

    Returns
    -------
    dict
        converged, message, steps (beta0, d_max_au, segments, converged, iterations,
        wall_s, final_mass_kg, ...), iterations, wall_s [s], solution (a
        PoleSitterSolution; None unless converged or partial), partial.

    Raises
    ------
    ValueError
        Bad input, naming the field.
    KeyboardInterrupt
        Ctrl-C.

    Examples
    --------
    >>> r = sailtraj.pole_sitter(beta0=0.05, d_max=0.016)  # skipped: a minute  # doctest: +SKIP
    >>> r["solution"].verify()["passed"]  # doctest: +SKIP
    True
    """
    return _sailtraj.pole_sitter(beta0=beta0, d_max=d_max, d_min=d_min, isp_s=isp_s,
                                 m0_kg=m0_kg, segments=segments, refine=[] if isinstance(refine, tuple) and not refine else refine,
                                 progress=progress)


# Mission(**fields): built on the JSON path (Mission.to_json / Mission.from_json), so the
# C++ reader checks every field and raises its errors.
_NOT_IN_TABLE = {
    "name": "name",
    "format": "format",
    "theta_s0": "target_orbit.sso.theta_s0",
    "target_orbit_file": "target_orbit.file",
}


def _path_of(key):
    """The dotted path of a field given by its path or its keyword (its last part)."""
    if "." in key:
        return key
    if key in _NOT_IN_TABLE:
        return _NOT_IN_TABLE[key]
    for f in _sailtraj._field_table():  # the first entry of a keyword, as FindKeyword
        if f["in_mission"] and f["keyword"] == key:
            return f["name"]
    return key  # not a field: the reader rejects it, naming it


def _with_fields(doc, fields):
    paths = {_path_of(k): v for k, v in fields.items()}
    if "a0" in paths and "target_orbit.sso.a0" not in paths:
        # The reader derives the generated orbit's a0 from the mission's.
        doc.get("target_orbit", {}).get("sso", {}).pop("a0", None)
    for path, value in paths.items():
        *parents, last = path.split(".")
        node = doc
        for p in parents:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"{path}: {p} is not an object")
        node[last] = value
    return doc


def mission(*, base_dir="", **fields):
    """A Mission with the given fields, the paper's values for the rest.

    The keyword form of ``Mission.from_json``: each keyword is a field of
    docs/mission-format.md by its keyword (its last part, as for design_transfer:
    ``perigee_altitude_km=300``) or by its dotted path
    (``**{"solver.max_iterations": 50}``); also ``name``, ``theta_s0`` (0 or "pi") and
    ``target_orbit_file``. The C++ reader checks every field.

    Parameters
    ----------
    base_dir : str, default ''
        A relative target_orbit.file is resolved against it ('': as given).
    **fields
        The mission's fields.

    Returns
    -------
    Mission

    Raises
    ------
    ValueError
        The reader's message: an unknown field, or a value of the wrong type or out of
        its range, naming the field by its path.

    Examples
    --------
    >>> m = sailtraj.mission(name="low-perigee", perigee_altitude_km=200)
    >>> m.name, json.loads(m.to_json())["parking_orbit"]["perigee_altitude_km"]
    ('low-perigee', 200.0)
    >>> sailtraj.mission(inclination_deg=200)
    Traceback (most recent call last):
    ...
    ValueError: <string>: parking_orbit.inclination_deg: value 200 is outside [0, 180] deg
    """
    doc = _with_fields({"format": "sailtraj.mission.v1"}, fields)
    return _sailtraj.Mission.from_json(_json.dumps(doc), base_dir)


def _replace(self, **fields):
    """A copy of this mission with the given fields changed.

    Fields as for ``sailtraj.mission`` (keywords or dotted paths); the C++ reader checks
    the result. Setting ``a0`` alone also moves the generated orbit's a0.

    Examples
    --------
    >>> m = sailtraj.mission(name="base")
    >>> m2 = m.replace(rate_limit=False, **{"solver.max_iterations": 50})
    >>> m2.rate_limit, m.rate_limit, json.loads(m2.to_json())["solver"]["max_iterations"]
    (False, True, 50)
    """
    doc = _with_fields(_json.loads(self.to_json()), fields)
    return _sailtraj.Mission.from_json(_json.dumps(doc))


def dgeo_steady(*, h_km=DEFAULT, beta0=DEFAULT, m0_kg=DEFAULT, isp_s=DEFAULT, days=DEFAULT,
                dt_days=DEFAULT, start_day=DEFAULT, seasonal_switch=DEFAULT, south=DEFAULT,
                mass_fraction=DEFAULT, t_max_n=DEFAULT):
    """Maintain an out-of-plane displaced GEO with SEP or a hybrid sail (thesis Ch. 3).

    The Type I orbit's acceleration mu h / r_GEO^3 (Eq. 3.2) is split between an ideal
    sail at 1 AU, steered at every instant to minimise what the SEP must add (yaw 0, the
    pitch of Eq. 3.26, never facing away from the Sun), and the SEP; the mass is marched by
    Eq. 3.29 from the northern winter solstice. As ``sailtraj dgeo steady``; about 0.1 s
    for a year, plus the lifetime march (up to 50 years, under a second).

    Parameters
    ----------
    h_km : float, default 35 [km]
        Displacement from the equatorial plane, in (0, 10000].
    beta0 : float, default 0.05
        Sail lightness number at m0, in [0, 1]; 0: SEP alone.
    m0_kg : float, default 1500 [kg]
        Initial mass.
    isp_s : float, default 3200 [s]
        SEP specific impulse (g0 = 9.80665 m/s^2).
    days : float, default 365.25 [days]
        Mission duration.
    dt_days : float, default 0.005 [days]
        Time step of Eq. 3.29, in (0, 1].
    start_day : float, default 0 [days]
        Start, days after the northern winter solstice.
    seasonal_switch : bool, default False
        Switch instantly to the orbit below the equator while the Sun is north of it, and
        back (Fig. 3.11, dashed).
    south : bool, default False
        The orbit below the equator all the time (not with seasonal_switch).
    mass_fraction : float, default 0.5
        m_f / m0 that ends the lifetime, in (0, 1).
    t_max_n : float, default 0.2 [N]
        Thrust limit for the maximum initial mass.

    Returns
    -------
    dict
        format ('sailtraj.dgeo_steady.v1'), options, orbit (Table 3.1's row: rho_km,
        pitch_deg, acceleration_mm_s2, type_i_acceleration_mm_s2, type_i_excess_percent),
        summary (propellant_kg, sep_propellant_kg, propellant_saved_kg, max_thrust_n,
        max_thrust_day, cone_at_max_thrust_deg, sep_lifetime_years, lifetime_years (None
        beyond 50 years), max_m0_kg, sep_max_m0_kg, ...) and history (numpy arrays per node:
        t_days, chi_deg, psi_deg, side (+1 north, -1 south), sail_pitch_deg, sail_cone_deg,
        sep_pitch_deg, sep_acceleration_mm_s2, thrust_n, mass_kg).

    Raises
    ------
    ValueError
        A value outside its range (the message names the field and the value).
    TypeError
        A value of the wrong type.

    Examples
    --------
    >>> r = sailtraj.dgeo_steady(beta0=0.05, seasonal_switch=True)
    >>> round(r["orbit"]["rho_km"], 3), round(r["summary"]["propellant_saved_kg"])
    (42164.165, 129)
    >>> sailtraj.dgeo_steady(h_km=-35)
    Traceback (most recent call last):
    ...
    ValueError: dgeo.h_km: value -35 is outside (0, 10000] km
    """
    return _sailtraj.dgeo_steady(**_given(dict(
        h_km=h_km, beta0=beta0, m0_kg=m0_kg, isp_s=isp_s, days=days, dt_days=dt_days,
        start_day=start_day, seasonal_switch=seasonal_switch, south=south,
        mass_fraction=mass_fraction, t_max_n=t_max_n)))


def dgeo_budget(*, h_km=DEFAULT, beta0=DEFAULT, lifetime_years=DEFAULT, t_max_n=DEFAULT,
                isp_s=DEFAULT, dt_days=DEFAULT, seasonal_switch=DEFAULT, f_other=DEFAULT,
                eps_old=DEFAULT, eps_new=DEFAULT):
    """The mass budget of a displaced-GEO spacecraft (thesis Sec. 3.5, Table 3.2).

    m0 is the largest initial mass whose SEP thrust stays within t_max_n over the first
    year; the propellant is marched over the lifetime; the SEP thruster, solar arrays (SEP)
    or thin films on the sail (hybrid), gimbal, sail and payload follow Eqs. 3.31-3.36
    (solar flux 1361 W/m^2). As one column of ``sailtraj dgeo budget``.

    Parameters
    ----------
    h_km : float, default 35 [km]
        Displacement, in (0, 10000].
    beta0 : float, default 0.05
        Lightness number at m0; 0: SEP alone.
    lifetime_years : float, default 5 [years]
        Mission lifetime, in (0, 100].
    t_max_n : float, default 0.2 [N]
        Maximum SEP thrust.
    isp_s : float, default 3200 [s]
        SEP specific impulse.
    dt_days : float, default 0.005 [days]
        Time step of the mass march.
    seasonal_switch : bool, default True
        The north-south switch of the thesis's budget.
    f_other : float, default 0
        Other subsystems as a fraction of the dry mass (Eq. 3.36), in [0, 1].
    eps_old, eps_new : float, default 1
        Margins on proven and on new technology (Eq. 3.36), in [1, 10].

    Returns
    -------
    dict
        m0_kg, m_prop_kg, m_tank_kg, m_sep_kg, m_p_kg, m_gimbal_kg, m_s_kg, m_other_kg,
        m_pay_kg [kg], sail_side_m [m], sail_area_m2, a_tf_m2 [m^2], p_sep_max_w [W],
        gamma_sep_max_deg [deg], feasible (payload >= 0) and message.

    Examples
    --------
    >>> b = sailtraj.dgeo_budget(h_km=150, beta0=0.05, lifetime_years=0.5)
    >>> round(b["m0_kg"]), round(b["m_s_kg"], 1), b["feasible"]
    (316, 51.9, True)
    """
    return _sailtraj.dgeo_budget(**_given(dict(
        h_km=h_km, beta0=beta0, lifetime_years=lifetime_years, t_max_n=t_max_n, isp_s=isp_s,
        dt_days=dt_days, seasonal_switch=seasonal_switch, f_other=f_other, eps_old=eps_old,
        eps_new=eps_new)))


def dgeo_transfer(*, kind=DEFAULT, h_km=DEFAULT, keep_out_km=DEFAULT, m0_kg=DEFAULT,
                  t_max_n=DEFAULT, isp_s=DEFAULT, max_days=DEFAULT, guess_days=DEFAULT,
                  segments=DEFAULT, objective_tolerance=DEFAULT, switch_resolution=DEFAULT,
                  beta0=DEFAULT, sun_elevation_deg=DEFAULT, beta0_step=DEFAULT):
    """A minimum-propellant SEP or hybrid sail + SEP transfer of a displaced GEO (thesis
    Secs. 4.2-4.5).

    Spherical two-body dynamics (Eq. 4.4), the thrust as magnitude (<= t_max_n) and
    direction, t0 = 0, tf <= max_days, theta within [0, 4 pi]; the thesis's straight-line
    guess, a minimum-energy solve, then the thrust-limited solve (IPOPT, exact Hessians)
    refined until every segment re-propagates to 1e-9, each thrust switch sits in a segment
    shorter than switch_resolution of tf and the propellant settles. As ``sailtraj dgeo
    transfer``; 10-100 s. Ctrl-C raises KeyboardInterrupt.

    Parameters
    ----------
    kind : {'geo-to-dgeo', 'north-to-south', 'parking-to-dgeo', 'dgeo-to-parking'}
        From GEO (Sec. 4.2, the default); between the north and south displaced GEOs keeping
        the longitude (Sec. 4.3); from or to the equatorial parking orbit of radius
        r_GEO - h (Sec. 4.4).
    h_km : float, default 150 [km]
        Displacement of the displaced GEO, in (0, 10000].
    keep_out_km : float, default 0 [km]
        Minimum distance from GEO along the transfer (Eq. 4.23), in [0, h_km].
    m0_kg : float, default: the maximum for beta0 = 0.2 (Fig. 3.15b) [kg]
        Initial mass.
    t_max_n : float, default 0.2 [N]
        Maximum SEP thrust.
    isp_s : float, default 3200 [s]
        SEP specific impulse.
    max_days : float, default 1 (north-to-south) or 10 [days]
        Upper bound on tf.
    guess_days : float, default 1 [days]
        tf of the straight-line guess.
    segments : int, default 40
        Segments of the first mesh.
    objective_tolerance : float, default 1e-7
        Relative change of the objective between two meshes that ends the refinement.
    switch_resolution : float, default 1e-4
        Switch segments are bisected down to this fraction of tf.
    beta0 : float, default 0 [-]
        Hybrid sail + SEP (Sec. 4.5, Fig. 4.10): the ideal sail's lightness number at m0, in
        [0, 1]; 0 is SEP alone. Solved by a continuation in beta0 from the SEP optimum; the
        result then has ``continuation`` (one dict per step: beta0, propellant_g, tf_days, ...)
        and the history the sail columns (sail_r, sail_theta, sail_phi, sail_cone_deg,
        sail_accel_mm_s2). Not for kind='north-to-south'.
    sun_elevation_deg : float, default: the thesis's season [deg]
        Hybrid: the Sun line's elevation above the equator, fixed during the transfer, in
        [-90, 90] (23.5, winter, for geo-to-dgeo; 0 for the parking-orbit kinds).
    beta0_step : float, default 0.01 [-]
        Hybrid: the continuation's step in beta0, in (0, 1].

    Returns
    -------
    dict
        converged, options, summary (propellant_g, impulsive_bound_g, tf_days, thetaf_deg,
        segments, iterations, second_order_certified, kkt_error, max_segment_error,
        end_position_error_km, end_velocity_error_m_s, max_thrust_n, switch_days,
        switch_segment_days, wall_s), meshes (one dict per solve) and history (numpy arrays
        per node: t_days, dr_km, theta_deg, phi_deg, thrust_r_n, thrust_theta_n,
        thrust_phi_n, thrust_n, mass_kg).

    Examples
    --------
    >>> r = sailtraj.dgeo_transfer(h_km=150)  # skipped: a minute  # doctest: +SKIP
    >>> round(r["summary"]["propellant_g"], 1)  # doctest: +SKIP
    157.1
    """
    return _sailtraj.dgeo_transfer(**_given(dict(
        kind=kind, h_km=h_km, keep_out_km=keep_out_km, m0_kg=m0_kg, t_max_n=t_max_n, isp_s=isp_s, max_days=max_days,
        guess_days=guess_days, segments=segments, objective_tolerance=objective_tolerance,
        switch_resolution=switch_resolution, beta0=beta0, sun_elevation_deg=sun_elevation_deg,
        beta0_step=beta0_step)))


def pole_sitter_transfer(*, window=DEFAULT, beta0=DEFAULT, weight=DEFAULT, segments=DEFAULT,
                         t_max_n=DEFAULT, isp_s=DEFAULT, m0_kg=DEFAULT,
                         min_earth_distance_au=DEFAULT, objective_tolerance=DEFAULT,
                         switch_resolution=DEFAULT):
    """The minimum-propellant SEP transfer from the North to the South pole-sitter (thesis Ch. 7).

    Sun-Earth CR3BP, constant-altitude pole-sitters at 0.01 AU, the spacecraft injected into the
    North one at the winter solstice; t0 and tf free in the windows of Eq. 7.7; the cubic
    Hermite guess of Sec. 7.3, a minimum-energy solve, then the thrust-limited solve (IPOPT,
    exact Hessians) refined until every segment re-propagates to 1e-9 and each thrust switch
    sits in a short segment. As ``sailtraj pole-sitter-transfer``; 20-120 s. Ctrl-C raises
    KeyboardInterrupt. docs/pole-sitter-transfer.md has the figures.

    Parameters
    ----------
    window : {'short', 'long'}, default 'short'
        Eq. 7.7: short (pi <= t0 <= 3/2 pi, 3/2 pi <= tf <= 2 pi) or long (3/2 pi <= t0 <=
        2 pi, 3 pi <= tf <= 7/2 pi) [TU; 2 pi = one year].
    beta0 : float, default 0
        Sail lightness number, in [0, 1]; only 0 (SEP) is solved so far (ValueError otherwise).
    weight : float, default 0
        w of Eq. 7.14: J = (m_inj - m_f) / m_inj + w (tf - t0) / 2 pi, in [0, 100].
    segments : int, default 40
        Segments of the first mesh.
    t_max_n : float, default 0.240 [N]
        Maximum SEP thrust, > 0.
    isp_s : float, default 3200 [s]
        SEP specific impulse (g0 = 9.80665 m/s^2).
    m0_kg : float, default 1000 [kg]
        Mass injected into the North pole-sitter at the winter solstice.
    min_earth_distance_au : float, default 0.001 [AU]
        The transfer keeps this far from the Earth at the nodes (0: none, as the thesis).
    objective_tolerance : float, default 1e-7 (short), 1e-4 (long)
        Relative change of J between two meshes that ends the refinement.
    switch_resolution : float, default 1e-4 (short), 1e-2 (long)
        Switch segments are bisected down to this fraction of the transfer (the long window's
        finer refinement leaves its optimum for a worse one: docs/pole-sitter-transfer.md).

    Returns
    -------
    dict
        converged, problem, summary (propellant_kg, start_mass_kg, final_mass_kg, t0_tu,
        tf_tu, t0_days, tf_days, transfer_days, observation_days, verified,
        second_order_certified, segments, iterations, switch_days, wall_s, ...), meshes and
        history (numpy arrays per node: t_days, x_au, y_au, z_au, vx, vy, vz, mass_kg,
        thrust_x_n, thrust_y_n, thrust_z_n, thrust_n).

    Examples
    --------
    >>> r = sailtraj.pole_sitter_transfer(window="short")  # skipped: a minute  # doctest: +SKIP
    >>> round(r["summary"]["propellant_kg"], 1)  # doctest: +SKIP
    25.2
    """
    return _sailtraj.pole_sitter_transfer(**_given(dict(
        window=window, beta0=beta0, weight=weight, segments=segments, t_max_n=t_max_n,
        isp_s=isp_s, m0_kg=m0_kg, min_earth_distance_au=min_earth_distance_au,
        objective_tolerance=objective_tolerance, switch_resolution=switch_resolution)))
