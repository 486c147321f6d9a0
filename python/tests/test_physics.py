"""Constants, propagation and osculating elements, checked against closed forms and the
library's own conservation laws."""
import math

import numpy as np
import pytest

import sailtraj

MU = sailtraj.constants.mu


def jacobi(x):
    r1 = np.linalg.norm(x[:3] - [-MU, 0, 0])
    r2 = np.linalg.norm(x[:3] - [1 - MU, 0, 0])
    u = 0.5 * (x[0] ** 2 + x[1] ** 2) + (1 - MU) / r1 + MU / r2
    return 2 * u - np.dot(x[3:], x[3:])


def test_constants_are_the_papers():
    c = sailtraj.constants
    assert c.mu == 0.01215
    assert c.length_unit_km == 384400.0
    assert c.time_unit_days == pytest.approx(4.36921, abs=1e-5)
    assert c.geo_radius_km == pytest.approx(42164.137)


def test_ballistic_propagation_conserves_the_jacobi_constant():
    x0 = np.array([1.15, 0.0, 0.1, 0.0, -0.01, 0.0])
    r = sailtraj.propagate(x0, 0.0, 3.0, a0=0.0, steering="off")
    assert r["status"] == "reached-final-time"
    assert r["x"].shape == (len(r["t"]), 6)
    assert r["t"][-1] == pytest.approx(3.0)
    # DOP853 at rtol 1e-12: C conserved to ~1e-11 over 3 TU of an L2 orbit.
    assert abs(jacobi(r["x"][-1]) - jacobi(x0)) < 1e-10


def test_backward_losl_propagation_stops_at_the_altitude_event():
    r = sailtraj.propagate([1.15, 0, 0.1, 0, -0.01, 0], 0.0, -80.0, steering="losl",
                           stop_earth_altitude_km=250.0, max_earth_distance=3.0)
    assert r["status"] == "event"
    assert r["t"][-1] < 0
    # Unit sail normals while the sail is on.
    assert np.allclose(np.linalg.norm(r["n_syn"], axis=1), 1.0, atol=1e-12)


def test_the_default_sun_phase_is_pi_as_on_the_command_line():
    x0 = [1.15, 0, 0.1, 0, -0.01, 0]
    default = sailtraj.propagate(x0, 0.0, 1.0, steering="cone-clock:30,0")
    at_pi = sailtraj.propagate(x0, 0.0, 1.0, steering="cone-clock:30,0", theta_s0=math.pi)
    at_0 = sailtraj.propagate(x0, 0.0, 1.0, steering="cone-clock:30,0", theta_s0=0.0)
    assert np.array_equal(default["x"][-1], at_pi["x"][-1])
    # A sail at 30 deg cone accelerates by ~0.1 DU/TU^2 * cos^2: the Sun's side matters.
    assert np.max(np.abs(default["x"][-1] - at_0["x"][-1])) > 1e-3


def test_cone_clock_and_table_steering_agree_for_a_constant_normal():
    x0 = np.array([1.15, 0.0, 0.1, 0.0, -0.01, 0.0])
    a = sailtraj.propagate(x0, 0.0, 1.0, steering="cone-clock:30,0")
    n = np.array([math.cos(math.radians(30)), 0.0, math.sin(math.radians(30))])
    table = (np.array([0.0, 1.0]), np.array([n, n]), np.zeros((2, 3)))
    b = sailtraj.propagate(x0, 0.0, 1.0, steering="table", table=table)
    assert np.max(np.abs(a["x"][-1] - b["x"][-1])) < 1e-12


def test_elements_of_a_circular_geo_orbit():
    # A point on the GEO radius moving at circular speed in the Earth-centred inertial
    # frame, expressed in the synodic frame at t = 0: e ~ 0, a = r (CR3BP GM).
    r_du = sailtraj.constants.geo_radius_km / sailtraj.constants.length_unit_km
    gm = sailtraj.constants.mu_earth_cr3bp_km3_s2
    v_kms = math.sqrt(gm / sailtraj.constants.geo_radius_km)
    v_du = v_kms / sailtraj.constants.velocity_unit_km_s
    # Inertial speed v along +y at x = r from the Earth; synodic velocity subtracts w x r.
    x = np.array([r_du - MU, 0.0, 0.0, 0.0, v_du - r_du, 0.0])
    e = sailtraj.elements(x)
    assert e["e"] < 1e-9
    assert e["a_km"] == pytest.approx(sailtraj.constants.geo_radius_km, rel=1e-9)
    std = sailtraj.elements(x, standard_gm=True)
    assert std["mu_km3_s2"] == 398600.4418 and std["e"] > e["e"]


@pytest.mark.parametrize("kwargs, text", [
    (dict(state=[1, 2, 3], t0=0, tf=1), "state"),
    (dict(state=[1, 0, 0, 0, float("nan"), 0], t0=0, tf=1), "state[4]"),
    (dict(state=[1.15, 0, 0, 0, 0, 0], t0=0, tf=1, steering="sideways"), "sideways"),
    (dict(state=[1.15, 0, 0, 0, 0, 0], t0=0, tf=1, a0=-1), "a0"),
    (dict(state=[1.15, 0, 0, 0, 0, 0], t0=0, tf=1, rtol=0), "rtol"),
    (dict(state=[1.15, 0, 0, 0, 0, 0], t0=0, tf=1, steering="table"), "table"),
])
def test_bad_propagation_input_raises_value_error_naming_it(kwargs, text):
    with pytest.raises(ValueError, match=text.replace("[", r"\[").replace("]", r"\]")):
        sailtraj.propagate(**kwargs)


def test_signatures_and_docstrings_show_in_help():
    for f in (sailtraj.propagate, sailtraj.elements, sailtraj.sso, sailtraj.design_transfer,
              sailtraj.design_pair, sailtraj.verify, sailtraj.losl_map, sailtraj.mass_budget):
        assert f.__doc__ and len(f.__doc__) > 80, f.__name__
    assert "steering" in sailtraj.propagate.__doc__
    assert "guess" in sailtraj.design_transfer.__doc__
