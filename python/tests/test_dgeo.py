"""sailtraj.dgeo_steady and sailtraj.dgeo_budget (the thesis's displaced GEO, Ch. 3): the
published figures through the Python entry, the arrays against Eq. 3.29, the same numbers as
`sailtraj dgeo steady` in its own process, the errors of the one validation path, and
tools/plot_dgeo.py on what the Python call returns."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import sailtraj


@pytest.fixture(scope="module")
def season05():
    return sailtraj.dgeo_steady(beta0=0.05, seasonal_switch=True)


def test_table_3_1_and_the_year_with_the_switch(season05):
    o = season05["orbit"]
    assert o["rho_km"] == pytest.approx(42164.165, abs=1e-3)
    assert o["pitch_deg"] == pytest.approx(0.0476, abs=5e-5)
    assert o["acceleration_mm_s2"] == pytest.approx(0.1861, abs=5e-5)
    s = season05["summary"]
    # Fig. 3.11: 129 kg saved over SEP in the first year (1.5 kg: our constants, see
    # tests/scenarios/dgeo/dgeo_steady_test.cc); SEP lifetime 3.7 years (Eq. 3.11).
    assert s["propellant_saved_kg"] == pytest.approx(129, abs=1.5)
    assert s["sep_lifetime_years"] == pytest.approx(3.7, abs=0.05)
    assert s["max_m0_kg"] == pytest.approx(1729, rel=0.005)


def test_history_follows_equation_3_29(season05):
    h = season05["history"]
    n = len(h["t_days"])
    assert n == 73051
    assert all(len(v) == n for v in h.values())
    dm = h["thrust_n"][:-1] / (3200 * 9.80665) * 0.005 * 86400
    np.testing.assert_allclose(h["mass_kg"][:-1] - h["mass_kg"][1:], dm, rtol=0, atol=1e-9)
    # The seasonal switch: south between the spring and autumn equinoxes.
    south = h["t_days"][h["side"] < 0]
    assert south[0] == pytest.approx(365.25 / 4, abs=0.01)
    assert south[-1] == pytest.approx(3 * 365.25 / 4, abs=0.01)
    # The sail never faces away from the Sun.
    assert h["sail_cone_deg"].max() <= 90 + 1e-9


def test_the_cli_gives_the_same_numbers(season05, tmp_path):
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set (ctest sets it)")
    out = tmp_path / "run.json"
    subprocess.run([binary, "dgeo", "steady", "--beta0", "0.05", "--seasonal-switch", "--quiet",
                    "--out", str(out)], check=True, capture_output=True)
    cli = json.loads(out.read_text())
    for key in ("propellant_kg", "max_thrust_n", "max_m0_kg", "lifetime_years"):
        assert cli["summary"][key] == season05["summary"][key], key
    assert cli["history"]["mass_kg"][-1] == season05["history"]["mass_kg"][-1]


def test_budget_column_of_table_3_2():
    b = sailtraj.dgeo_budget(h_km=35, beta0=0.05, lifetime_years=15)
    assert b["m0_kg"] == pytest.approx(1729, rel=0.003)
    assert b["m_pay_kg"] == pytest.approx(155.3, abs=0.6)
    assert b["sail_side_m"] == pytest.approx(237.8, abs=0.3)
    assert b["feasible"]
    sep = sailtraj.dgeo_budget(h_km=150, beta0=0, lifetime_years=15)
    assert not sep["feasible"] and "no payload" in sep["message"]


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(h_km=-35), ValueError, "dgeo.h_km: value -35"),
    (dict(beta0=1.5), ValueError, "beta0: value 1.5"),
    (dict(dt_days=0), ValueError, "dgeo.dt_days: value 0"),
    (dict(mass_fraction=1.0), ValueError, "dgeo.mass_fraction: value 1"),
    (dict(beta0="0.05"), TypeError, "beta0: expected a number"),
    (dict(south=1), TypeError, "dgeo.south: expected true or false"),
    (dict(south=True, seasonal_switch=True), ValueError, "south"),
])
def test_bad_input_names_the_field(kwargs, error, text):
    with pytest.raises(error, match=text.replace(".", r"\.")):
        sailtraj.dgeo_steady(**kwargs)


def test_budget_bad_input():
    with pytest.raises(ValueError, match=r"dgeo\.t_max_n: value 0"):
        sailtraj.dgeo_budget(t_max_n=0)
    with pytest.raises(ValueError, match=r"dgeo\.eps_new: value 0\.5"):
        sailtraj.dgeo_budget(eps_new=0.5)
    with pytest.raises(TypeError):
        sailtraj.dgeo_budget(lifetime_years="5")


def test_plot_script_reads_the_python_result(tmp_path, source_dir):
    pytest.importorskip("matplotlib")
    r = sailtraj.dgeo_steady(beta0=0.1, days=30)
    r["history"] = {k: v.tolist() for k, v in r["history"].items()}
    path = tmp_path / "run.json"
    path.write_text(json.dumps(r))
    proc = subprocess.run([sys.executable, str(source_dir / "tools" / "plot_dgeo.py"), str(path),
                           "--out", str(tmp_path / "fig")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "fig.png").read_bytes().startswith(b"\x89PNG")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "sailtraj.dgeo_steady.v1", "options": {}}))
    proc = subprocess.run([sys.executable, str(source_dir / "tools" / "plot_dgeo.py"), str(bad),
                           "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert proc.returncode == 2 and "history" in proc.stderr


def test_transfer_of_table_4_1_at_150_km():
    # A coarse refinement (about 10 s): the two-burn optimum, below the thesis's one-burn
    # 184.2 g and above the impulsive plane change.
    r = sailtraj.dgeo_transfer(h_km=150, objective_tolerance=1e-4, switch_resolution=1e-2)
    assert r["converged"], r["summary"]["message"]
    s = r["summary"]
    assert s["impulsive_bound_g"] < s["propellant_g"] < 184.2
    assert s["propellant_g"] == pytest.approx(157.1, abs=0.5)
    assert s["max_segment_error"] <= 1e-9 and s["second_order_certified"]
    h = r["history"]
    assert h["thrust_n"].max() <= 0.2 * (1 + 1e-8)
    assert h["mass_kg"][0] - h["mass_kg"][-1] == pytest.approx(s["propellant_g"] * 1e-3, abs=1e-12)


def test_hybrid_transfer_of_fig_4_10_needs_no_propellant():
    # Fig. 4.10: GEO to 35 km in winter at beta0 = 0.04 needs no SEP propellant (about a
    # minute: one continuation step from the SEP optimum, the coarse refinement of the docs).
    r = sailtraj.dgeo_transfer(h_km=35, m0_kg=2912, beta0=0.04, beta0_step=0.04,
                               objective_tolerance=1e-3, switch_resolution=1e-2)
    assert r["converged"], r["summary"]["message"]
    assert r["summary"]["propellant_g"] < 1e-3
    steps = r["continuation"]
    assert [c["beta0"] for c in steps] == [0.0, 0.04]
    assert steps[0]["propellant_g"] == pytest.approx(260.5, rel=5e-3)  # Table 4.1, SEP
    h = r["history"]
    assert h["sail_cone_deg"].max() <= 90 + 1e-7
    assert len(h["sail_r"]) == len(h["t_days"])


@pytest.mark.parametrize("kwargs, error, text", [
    (dict(h_km=0), ValueError, r"dgeo\.h_km: value 0"),
    (dict(segments=1.5), TypeError, "segments"),
    (dict(guess_days=20), ValueError, "guess_days"),
    (dict(kind="sideways"), ValueError, r'dgeo\.kind: value "sideways" is not one of geo-to-dgeo'),
    (dict(kind=3), TypeError, r"dgeo\.kind: value 3 is not one of"),
    (dict(keep_out_km=200), ValueError, "keep_out_km: value 200"),
    (dict(beta0=1.5), ValueError, r"beta0: value 1\.5 is outside \[0, 1\]"),
    (dict(beta0="0.02"), TypeError, "beta0"),
    (dict(beta0=0.02, kind="north-to-south"), ValueError, "not solved for north-to-south"),
    (dict(beta0=0.02, sun_elevation_deg=100), ValueError,
     r"dgeo\.sun_elevation_deg: value 100"),
    (dict(beta0=0.02, beta0_step=0), ValueError, r"dgeo\.beta0_step: value 0"),
])
def test_transfer_bad_input(kwargs, error, text):
    with pytest.raises(error, match=text):
        sailtraj.dgeo_transfer(**kwargs)


def test_plot_script_draws_a_transfer(tmp_path, source_dir):
    pytest.importorskip("matplotlib")
    n = 5
    history = {k: [0.0] * n for k in ("dr_km", "theta_deg", "phi_deg", "thrust_r_n",
                                      "thrust_theta_n", "thrust_phi_n", "thrust_n")}
    history["t_days"] = [0.1 * i for i in range(n)]
    history["mass_kg"] = [436.0 - 0.01 * i for i in range(n)]
    doc = {"format": "sailtraj.dgeo_transfer.v1", "options": {"kind": "geo-to-dgeo", "h_km": 150},
           "summary": {"switch_days": [0.15]}, "history": history}
    path = tmp_path / "t.json"
    path.write_text(json.dumps(doc))
    script = str(source_dir / "tools" / "plot_dgeo.py")
    proc = subprocess.run([sys.executable, script, str(path), "--out", str(tmp_path / "t")],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "t.png").read_bytes().startswith(b"\x89PNG")
    history.pop("thrust_n")
    path.write_text(json.dumps(doc))
    proc = subprocess.run([sys.executable, script, str(path), "--out", str(tmp_path / "u")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "history.thrust_n" in proc.stderr
