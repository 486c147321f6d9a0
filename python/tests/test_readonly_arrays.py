"""Arrays that copy an object's data are read-only (a write would be lost, so it raises), the
monodromy eigenvalues are a complex array, and `export` gives times from departure beside the
orbit's clock."""
import os

import numpy as np
import pytest

import sailtraj

SOURCE = os.environ.get("SAILTRAJ_SOURCE_DIR", ".")
SOLUTION = os.path.join(SOURCE, "tests", "data", "verify_heo_0125_w1.json")


@pytest.fixture(scope="module")
def orbit():
    return sailtraj.sso()


def test_orbit_arrays_are_read_only_copies(orbit):
    for name in ("t", "x"):
        a = getattr(orbit, name)
        assert not a.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            a[0] = 1.0
        b = a.copy()  # a copy the caller owns is writable
        b[0] = 1.0


def test_monodromy_eigenvalues_are_a_complex_array(orbit):
    e = orbit.monodromy_eigenvalues
    assert isinstance(e, np.ndarray) and e.dtype == np.complex128 and e.shape == (6,)
    assert not e.flags.writeable
    # The monodromy matrix is symplectic: its eigenvalues come in reciprocal pairs, and
    # their product is 1 (to the accuracy of the propagation).
    assert abs(np.prod(e) - 1.0) < 1e-6


def test_solution_phases_are_read_only_and_export_counts_days_from_departure():
    sol = sailtraj.Solution.load(SOLUTION)
    for p in sol.phases:
        for key in ("t", "x", "u", "udot"):
            assert not p[key].flags.writeable, key
    e = sol.export(step_days=0.5)
    d = e["days_from_departure"]
    assert d[0] == 0.0
    assert np.allclose(d, e["t_days"] - e["t_days"][0], rtol=0, atol=1e-12)
    assert np.all(np.diff(d) > 0)
    # The last row is the arrival: the file's transfer time.
    assert d[-1] == pytest.approx(sol.transfer_days, abs=1e-9)
