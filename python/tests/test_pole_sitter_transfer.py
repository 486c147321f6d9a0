"""sailtraj.pole_sitter_transfer: the thesis's Ch. 7 north-to-south pole-sitter transfer, the
same validation messages as `sailtraj pole-sitter-transfer` (the field table), and one short
transfer with the coarse refinement of the C++ test."""
import math

import pytest

import sailtraj


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(window="medium"), ValueError,
     r'pole_sitter_transfer\.window: value "medium" is not one of short, long'),
    (dict(window=1), TypeError, r"pole_sitter_transfer\.window"),
    (dict(beta0=1.5), ValueError, r"beta0: value 1\.5"),
    (dict(beta0=0.05), ValueError, r"beta0: value 0\.05: the hybrid"),
    (dict(t_max_n=0), ValueError, r"pole_sitter_transfer\.t_max_n: value 0"),
    (dict(t_max_n=-0.24), ValueError, r"pole_sitter_transfer\.t_max_n: value -0\.24"),
    (dict(weight=-1), ValueError, r"pole_sitter_transfer\.weight: value -1"),
    (dict(segments=1.5), TypeError, "segments"),
    (dict(segments=3), ValueError, "segments: value 3"),
    (dict(no_such_option=1), TypeError, "no_such_option"),
])
def test_bad_input(kwargs, error, text):
    with pytest.raises(error, match=text):
        sailtraj.pole_sitter_transfer(**kwargs)


def test_short_transfer_is_verified():
    r = sailtraj.pole_sitter_transfer(window="short", objective_tolerance=1e-4,
                                      switch_resolution=1e-2)
    assert r["converged"] and r["format"] == "sailtraj.pole_sitter_transfer.v1"
    s = r["summary"]
    assert s["verified"] and s["max_segment_error"] <= 1e-9
    assert s["start_error"] <= 1e-9 and s["end_error"] <= 1e-9
    assert math.pi - 1e-9 <= s["t0_tu"] <= 1.5 * math.pi + 1e-9
    assert 1.5 * math.pi - 1e-9 <= s["tf_tu"] <= 2 * math.pi + 1e-9
    h = r["history"]
    assert h["thrust_n"].max() <= 0.240 * (1 + 1e-8)
    assert h["mass_kg"][0] - h["mass_kg"][-1] == pytest.approx(s["propellant_kg"], abs=1e-9)
