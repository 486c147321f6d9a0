"""sailtraj.ephemeris_orbit: the SSO's counterpart in the ephemeris model (docs/ephemeris.md).
The converged orbit's first sample against the Earth-Moon frame built here from
sailtraj.ephemeris's Moon at the epoch; the patch points and the defects; bad input as
ValueError / TypeError naming the field; the plot script on the CSV of the command line."""
import math
import os
import pathlib
import subprocess
import sys

import pytest

import sailtraj

np = pytest.importorskip("numpy")
MU = 0.01215


@pytest.fixture(scope="module")
def eph(sso):
    return sailtraj.ephemeris_orbit(sso, step_hours=3)


def test_converges_from_the_first_full_sun_angle_after_the_date(eph):
    assert eph["converged"], eph["message"]
    assert eph["epoch_utc"].startswith("2027-03-22T10:19")
    assert 0 <= eph["search_days"] < 29.9
    assert eph["patches_km_s"].shape == (33, 6)
    assert eph["max_position_defect_km"] < 1e-3
    assert eph["max_velocity_defect_km_s"] < 1e-8
    assert eph["cone_deg"] == pytest.approx(-35.26, abs=1e-9)
    assert eph["clock_deg"] == 0.0
    n = len(eph["t_s"])
    assert eph["x_km_s"].shape == (n, 6) and eph["synodic"].shape == (n, 6)
    assert np.count_nonzero(eph["patch"] >= 0) == 33
    assert np.all(np.diff(eph["t_s"]) > 0)
    assert np.all(np.diff(eph["sun_advance_deg"]) > 0)  # the true Sun angle only advances
    assert len(eph["period_max_deviation_km"]) == 4
    # The same cone and clock: the normal turns only with the Sun's latitude (D183), up to the
    # Sun's parallax between the barycentre and the sail (< 3.2e-3 rad = 0.19 deg).
    assert np.allclose(eph["normal_offset_deg"], np.abs(eph["sun_latitude_deg"]), atol=0.19)
    assert np.allclose(np.linalg.norm(eph["normal_syn"], axis=1), 1.0, atol=1e-12)


def test_the_first_sample_in_the_frame_of_the_date(eph):
    # The frame of lib/ephemeris_frames.h from the Moon of sailtraj.ephemeris at the epoch.
    e = sailtraj.ephemeris(eph["epoch_utc"], days=1, step_hours=1)
    rm, vm = e["moon_r_km"][0], e["moon_v_km_s"][0]
    l = np.linalg.norm(rm)
    x = rm / l
    z = np.cross(rm, vm)
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    rho = np.array([x, y, z]) @ (eph["x_km_s"][0, :3] - MU * rm) / l
    assert np.allclose(rho, eph["synodic"][0, :3], atol=1e-7)
    # The Sun at the epoch is on the -x axis of the frame (theta_s0 = pi: [cos, -sin, 0]).
    s = np.array([x, y, z]) @ (e["sun_r_km"][0] - MU * rm)
    assert abs(math.remainder(math.atan2(-s[1], s[0]) - math.pi, 2 * math.pi)) < 1e-6
    # The deviation column is the distance to the CR3BP orbit at the same Sun angle.
    d = np.linalg.norm(eph["synodic"][:, :3] - eph["cr3bp_r"], axis=1) * eph["earth_moon_km"]
    assert np.allclose(d, eph["deviation_km"], rtol=1e-12, atol=1e-9)
    assert np.max(eph["deviation_km"]) == pytest.approx(np.max(eph["period_max_deviation_km"]))


def test_bad_input_names_the_field(sso):
    with pytest.raises(ValueError) as e:
        sailtraj.ephemeris_orbit(sso, epoch="2027-02-30T00:00:00")
    assert str(e.value).startswith('ephemeris_orbit.epoch: value "2027-02-30T00:00:00" has day 30')
    with pytest.raises(ValueError) as e:
        sailtraj.ephemeris_orbit(sso, epoch="2099-11-01T00:00:00")
    assert str(e.value).startswith("ephemeris_orbit.epoch: ")
    with pytest.raises(TypeError):
        sailtraj.ephemeris_orbit("sso.json")


def test_the_plot_script_draws_the_csv(sso, tmp_path, source_dir):
    pytest.importorskip("matplotlib")
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set")
    orbit = tmp_path / "sso.json"
    sso.save(str(orbit))
    csv = tmp_path / "eph.csv"
    r = subprocess.run([binary, "ephemeris-orbit", "--sso", str(orbit), "--step-hours", "6",
                        "--out", str(csv)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    png = tmp_path / "eph.png"
    tool = pathlib.Path(source_dir) / "tools" / "plot_ephemeris_orbit.py"
    p = subprocess.run([sys.executable, str(tool), str(csv), "--out", str(png)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert png.read_bytes().startswith(b"\x89PNG")
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    p = subprocess.run([sys.executable, str(tool), str(bad), "--out", str(png)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "bad.csv" in p.stderr and "Traceback" not in p.stderr


def test_patch_epochs_at_the_cr3bp_times(sso):
    e = sailtraj.ephemeris_orbit(sso, patch_epochs="time", step_hours=6)
    assert e["converged"], e["message"]
    p_syn_s = 2 * math.pi / 0.9252 * 377500.0
    assert np.allclose(e["patch_t_s"], np.arange(33) * p_syn_s / 8, rtol=0, atol=1e-6)
    assert e["max_position_defect_km"] < 1e-3
