"""Target orbits: the SSO, its file round trip and its periodicity."""
import numpy as np
import pytest

import sailtraj


def test_sso_has_the_papers_period_and_closes(sso):
    # Two synodic periods: 4 pi / 0.9252 = 13.5823 TU = 59.34 days.
    assert sso.period == pytest.approx(4 * np.pi / 0.9252, rel=1e-12)
    assert sso.period_days == pytest.approx(59.34, abs=0.01)
    assert sso.a0 == 0.1 and sso.theta_s0 == pytest.approx(np.pi)
    assert sso.x.shape == (len(sso.t), 6)
    # One period later the table is back at its start (the orbit is periodic).
    assert np.max(np.abs(sso.x[-1] - sso.x[0])) < 1e-8
    # state_at interpolates by propagation: at a tabulated time it gives the table's state.
    k = len(sso.t) // 3
    assert np.max(np.abs(sso.state_at(sso.t[k]) - sso.x[k])) < 1e-10


def test_orbit_files_round_trip(sso, tmp_path):
    path = tmp_path / "sso.json"
    sso.save(str(path))
    back = sailtraj.Orbit.load(str(path))
    assert np.array_equal(back.t, sso.t)
    assert np.array_equal(back.x, sso.x)
    assert back.cone_deg == pytest.approx(sso.cone_deg, abs=1e-12)
    assert sailtraj.Orbit.from_json(sso.to_json()).period == sso.period


def test_a_malformed_orbit_file_raises_value_error_naming_the_field(sso, tmp_path):
    text = sso.to_json().replace('"period"', '"periodd"', 1)
    with pytest.raises(ValueError, match="period"):
        sailtraj.Orbit.from_json(text)
    with pytest.raises(ValueError):
        sailtraj.Orbit.from_json("{not json")


def test_bad_sso_options_raise_value_error():
    with pytest.raises(ValueError, match="samples"):
        sailtraj.sso(samples=-3)
    with pytest.raises(ValueError, match="unknown option 'a_0'"):
        sailtraj.sso(a_0=0.1)
    with pytest.raises(TypeError, match='a0: expected a number, got "fast"'):
        sailtraj.sso(a0="fast")


def test_a_sail_family_member_is_an_orbit_that_saves(tmp_path):
    f = sailtraj.family(a0_max=0.02, steps=2, samples=200)
    assert f["ok"], f["message"]
    assert [m["parameter"] for m in f["members"]] == [0.0, 0.01, 0.02]
    last = f["members"][-1]["orbit"]
    assert last.a0 == 0.02 and len(last.t) == 201
    assert np.max(np.abs(last.x[-1] - last.x[0])) < 1e-8
    last.save(str(tmp_path / "member.json"))
    assert sailtraj.Orbit.load(str(tmp_path / "member.json")).period == last.period
    with pytest.raises(ValueError, match="z0_max"):
        sailtraj.family(z0_min=0.3, z0_max=0.1)
    with pytest.raises(ValueError, match="point"):
        sailtraj.family(point="L3")
