"""sailtraj.pole_sitter and sailtraj.PoleSitterSolution (the hybrid sail/SEP pole-sitter of
Ceriotti & McInnes 2011), and tools/plot_pole_sitter.py on the file it writes.

One real solve: Table 2's nearly flat row (beta0 = 0.05, d_max = 0.012 AU) on 10 segments
(about 10 s), whose paper value is 878.01 kg: measured 878.010 kg (878.007 on 20 segments);
the tolerance, 0.01 kg, is the paper's printed precision. The transcription's mass equals the
re-propagated one (the thrust is magnitude and direction, docs/DECISIONS.md D85).
"""
import json
import os
import pathlib
import pickle
import subprocess
import sys

import numpy as np
import pytest

import sailtraj

TOOLS = pathlib.Path(os.environ.get("SAILTRAJ_SOURCE_DIR",
                                    pathlib.Path(__file__).resolve().parents[2])) / "tools"


@pytest.fixture(scope="module")
def flat_row():
    steps = []
    r = sailtraj.pole_sitter(beta0=0.05, d_max=0.012, segments=10, progress=steps.append)
    return r, steps


@pytest.mark.parametrize("kwargs, field", [
    (dict(beta0=-0.1), "beta0"),
    (dict(beta0=0.05, d_max=0.001), "d_max"),
    (dict(beta0=1.5), r"beta0: value 1.5 is outside \[0, 1\]"),
    (dict(beta0=0.05, isp_s=0.0), "isp_s"),
    (dict(beta0=0.05, m0_kg=-1.0), "m0_kg"),
    (dict(beta0=0.05, segments=1), "segments"),
    (dict(beta0=0.05, refine=[10]),
     "pole_sitter.refine: value 10 must be > the previous mesh's 20 segments"),
    (dict(beta0=0.05, refine=[60, 3000]), r"pole_sitter.refine: value 3000 is outside \[2, 2000\]"),
])
def test_bad_input_raises_value_error_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        sailtraj.pole_sitter(**kwargs)


@pytest.mark.parametrize("kwargs, field", [
    (dict(beta0="0.05"), "beta0"),
    (dict(beta0=0.05, d_max="far"), "d_max"),
    (dict(beta0=0.05, segments=20.5), "segments"),
])
def test_a_wrong_type_raises_type_error_naming_the_field(kwargs, field):
    with pytest.raises(TypeError, match=field):
        sailtraj.pole_sitter(**kwargs)


def test_flat_row_converges_to_the_paper_and_verifies(flat_row):
    r, steps = flat_row
    assert r["converged"], r["message"]
    assert len(steps) == 1 and steps[0]["converged"] and steps[0]["d_max_au"] == 0.012
    assert r["steps"] == steps
    sol = r["solution"]
    assert sol.converged and sol.segments == 10 and sol.d_max_au == 0.012
    assert sol.final_mass_kg == pytest.approx(878.01, abs=0.01)
    assert sol.max_d_au <= 0.012 + 1e-9
    assert sol.peak_thrust_mN == pytest.approx(133.0, abs=1.5)  # Table 2, printed to 1 mN
    assert sol.x.shape == (11, 7) and sol.u.shape == (11, 6) and sol.t.shape == (11,)
    assert sol.t[0] == 0.0 and sol.t[-1] == pytest.approx(2 * np.pi)
    assert np.all(np.diff(sol.mass_kg) <= 1e-9)  # the mass only decreases
    assert np.all((sol.cone_deg >= 0) & (sol.cone_deg <= 90))
    # Flat at the bound: the interior point stops within 2e-8 AU (3 km) of it.
    assert sol.d_au == pytest.approx(np.full(11, 0.012), abs=1e-7)
    v = sol.verify()
    assert v["passed"], v["checks"]
    assert v["final_mass_kg"] == pytest.approx(sol.final_mass_kg, abs=1e-4)


def test_save_read_round_trip_and_bad_files(flat_row, tmp_path):
    sol = flat_row[0]["solution"]
    path = tmp_path / "ps.json"
    sol.save(str(path))
    back = sailtraj.PoleSitterSolution.load(str(path))
    assert np.array_equal(back.x, sol.x) and np.array_equal(back.u, sol.u)
    assert back.final_mass_kg == sol.final_mass_kg
    copy = pickle.loads(pickle.dumps(sol))  # for Dask tasks
    assert np.array_equal(copy.x, sol.x) and np.array_equal(copy.u, sol.u)
    assert copy.final_mass_kg == sol.final_mass_kg and copy.converged
    data = json.loads(path.read_text())
    data["x"] = data["x"][:-1]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="'x'"):
        sailtraj.PoleSitterSolution.load(str(bad))
    # Tampered dynamics fail the verification.
    data = json.loads(path.read_text())
    data["x"][10][6] += 1e-3
    bad.write_text(json.dumps(data))
    assert not sailtraj.PoleSitterSolution.load(str(bad)).verify()["passed"]


def plot(*args):
    return subprocess.run([sys.executable, str(TOOLS / "plot_pole_sitter.py"), *map(str, args)],
                          capture_output=True, text=True)


def test_plot_script_draws_the_file(flat_row, tmp_path):
    path = tmp_path / "ps.json"
    flat_row[0]["solution"].save(str(path))
    r = plot(path, path, "--label", "a", "--label", "b", "--out", tmp_path / "fig")
    assert r.returncode == 0, r.stderr
    png = tmp_path / "fig.png"
    assert png.stat().st_size > 20000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_script_rejects_bad_input_naming_it(flat_row, tmp_path):
    r = plot(tmp_path / "missing.json", "--out", tmp_path / "fig")
    assert r.returncode == 2 and "missing.json" in r.stderr
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"format": "sailtraj.solution.v1"}))
    r = plot(wrong, "--out", tmp_path / "fig")
    assert r.returncode == 2 and "'format'" in r.stderr
    path = tmp_path / "ps.json"
    flat_row[0]["solution"].save(str(path))
    r = plot(path, "--label", "a", "--label", "b", "--out", tmp_path / "fig")
    assert r.returncode == 2 and "--label" in r.stderr
    assert not (tmp_path / "fig.png").exists()
