"""The design process through Python: guess 52 end to end, spacecraft 2, verification,
cancellation (a callback and Ctrl-C), bad input, the LOSL map and the mass budget."""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sailtraj


@pytest.fixture(scope="module")
def transfer52(sso):
    steps = []
    r = sailtraj.design_transfer(sso, guess=52, progress=steps.append)
    return r, steps


def test_guess_52_reaches_the_heo_and_verifies(sso, transfer52):
    r, steps = transfer52
    assert r["stage"] == "heo", r["reason"]
    # The CLI's figure for this transfer (README: about 53 days; 52.69 days measured, 52.70
    # with the paper's method before D100).
    assert r["transfer_days"] == pytest.approx(52.69, abs=0.01)
    assert r["departure"]["perigee_altitude_km"] == pytest.approx(250.0, abs=1.0)
    assert r["departure"]["i_deg"] == pytest.approx(6.0, abs=0.01)
    assert {"rate", "geo", "perigee", "heo"} <= {s["stage"] for s in steps}
    report = sailtraj.verify(r["solution"], sso)
    assert report["passed"], [c for c in report["checks"] if not c["pass"]]
    assert report["transfer_days"] == pytest.approx(r["transfer_days"], abs=1e-9)


def test_the_python_design_matches_the_cli_to_1e_9_days(sso, transfer52, tmp_path):
    """`sailtraj transfer --guess 52` in its own process gives the transfer time of the design
    made here, after other work in this process (docs/DECISIONS.md D51, D53)."""
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set (ctest sets it)")
    orbit = tmp_path / "sso.json"
    sso.save(str(orbit))
    out = tmp_path / "t52.json"
    subprocess.run([binary, "transfer", "--sso", str(orbit), "--guess", "52", "--out", str(out)],
                   check=True, capture_output=True)
    cli = sailtraj.Solution.load(str(out)).transfer_days
    assert abs(cli - transfer52[0]["transfer_days"]) < 1e-9


def test_every_stage_record_is_its_own_stage(transfer52):
    # A design that reached the HEO: no stage is partial, and each record gives its own
    # solution's transfer time (the GEO stage's trim ends it at another time).
    r = transfer52[0]
    for stage in ("geo", "perigee", "heo"):
        s = r[stage]
        assert s.design["stage"] == stage and s.design["partial"] is False
        assert s.design["transfer_days"] == pytest.approx(s.transfer_days, abs=1e-12)


def test_solution_files_round_trip(transfer52, tmp_path):
    s = transfer52[0]["solution"]
    # The design block says what made it, and survives the file.
    assert s.design["stage"] == "heo" and s.design["guess"] == 52
    assert s.design["mission"]["parking_orbit"]["inclination_deg"] == 6.0
    path = tmp_path / "s.json"
    s.save(str(path))
    back = sailtraj.Solution.load(str(path))
    for a, b in zip(s.phases, back.phases):
        assert np.array_equal(a["x"], b["x"]) and np.array_equal(a["u"], b["u"])
        assert a["name"] == b["name"] and a["sail_on"] == b["sail_on"]
    assert back.transfer_days == s.transfer_days
    assert back.design == s.design


def test_spacecraft_2_arrives_half_a_period_later_and_verifies(sso, transfer52):
    p = sailtraj.design_pair(sso, transfer52[0]["solution"])
    assert p["converged"], p["reason"]
    assert p["transfer_days"] == pytest.approx(67.52, abs=0.05)  # CLI's figure (paper 67.9)
    report = sailtraj.verify(p["solution"], sso, target_time_offset=p["target_time_offset"])
    assert report["passed"], [c for c in report["checks"] if not c["pass"]]


def test_a_progress_callback_that_returns_false_stops_the_design(sso):
    seen = []

    def stop_after_two(step):
        seen.append(step)
        return len(seen) < 2

    r = sailtraj.design_transfer(sso, guess=52, progress=stop_after_two)
    assert r["stopped_by_callback"]
    assert len(seen) == 2
    assert r["stage"] != "heo"
    assert "stopped by the caller" in r["reason"]


def test_an_exception_in_the_callback_propagates(sso):
    def boom(step):
        raise RuntimeError("boom from the callback")

    with pytest.raises(RuntimeError, match="boom from the callback"):
        sailtraj.design_transfer(sso, guess=52, progress=boom)


def test_ctrl_c_stops_a_running_design_within_a_second(sso):
    """SIGINT arrives while the design runs without the GIL; KeyboardInterrupt is raised."""
    started = threading.Event()
    t_signal = []

    def fire():
        started.wait()
        time.sleep(1.0)
        t_signal.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        # The paper's method (about 2 s; the default takes 0.7 s, too quick to interrupt).
        sailtraj.design_transfer(sso, guess=52, progress=lambda s: started.set(),
                                 secant_predictor=False, globalization="line-search",
                                 progress_window=0)
    elapsed = time.monotonic() - t_signal[0]
    assert elapsed < 1.0, f"stopped {elapsed:.2f} s after SIGINT"


def test_the_gil_is_released_during_a_design(sso):
    # A thread that counts as fast as it can and stamps the time every 1000 counts: while a
    # call holds the GIL the thread cannot run at all, so stamps inside the call's window say
    # it released the GIL. The window's last 6 ms are left out: a thread waiting for the GIL
    # gets it after the 5 ms switch interval, which can fall just before the call's end is
    # timed. (Counting 10 ms sleeps instead depended on how long the calls took: on a fast
    # day they ended after 4 ticks; a C call holding the GIL, list.sort of 500,000 floats for
    # 0.1 s, leaves no stamp in its window, a 0.1 s sleep about 1,500.)
    stamps = []
    done = threading.Event()

    def counter():
        n = 0
        while not done.is_set():
            n += 1
            if n % 1000 == 0:
                stamps.append(time.monotonic())

    th = threading.Thread(target=counter)
    th.start()
    windows = []
    for call in (lambda: sailtraj.design_transfer(sso, guess=52, stop_after_perigee=True,
                                                   perigee_steps=2, geo_steps=2,
                                                   rate_limit=False, progress=lambda s: False),
                 lambda: sailtraj.losl_map(sso, samples=8, max_days=60, jobs=1)):
        t0 = time.monotonic()
        call()
        windows.append((t0, time.monotonic() - 0.006))
    done.set()
    th.join()
    inside = [sum(t0 < t < t1 for t in stamps) for t0, t1 in windows]
    assert min(inside) >= 3, (inside, [t1 - t0 for t0, t1 in windows])


@pytest.mark.parametrize("kwargs, text", [
    (dict(guess=160), "guess: value 160"),
    (dict(guess=-1), "guess"),
    (dict(arrival_phase=1.5, window=0), "arrival_phase"),
    (dict(arrival_phase=0.3, window=7), "window"),
    (dict(arrival_phase=0.3), "give guess, or arrival_phase and window"),
    (dict(guess=3, arrival_phase=0.3, window=1), "not both"),
    (dict(guess=52, perigee_steps=0), "perigee_steps"),
    (dict(guess=52, perigee_altitude_kms=250), "unknown option 'perigee_altitude_kms'"),
    (dict(guess=52, globalization="newton"), 'globalization: value "newton"'),
    (dict(guess=52, spqr_step="qr"), 'spqr_step: value "qr"'),
    (dict(guess=52, linear_solver="superlu"), 'linear_solver: value "superlu"'),
    (dict(guess=52, watchdog_steps=-1), "watchdog_steps"),
    (dict(guess=52, fold_lengthen_days=-1.0), "fold_lengthen_days"),
    (dict(guess=52, max_fold_lengthenings=-2), "max_fold_lengthenings"),
    (dict(guess=52, watchdog_max_increase=0.5), "watchdog_max_increase"),
    (dict(guess=52, reuse_factorization_ratio=1.0), "reuse_factorization_ratio"),
    (dict(guess=52, refinement_tolerance=-1e-8), "refinement_tolerance"),
    (dict(guess=52, fast_step_iterations=9, slow_step_iterations=4), "slow_step_iterations"),
])
def test_bad_design_input_raises_value_error_naming_it(sso, kwargs, text):
    with pytest.raises(ValueError, match=text):
        sailtraj.design_transfer(sso, **kwargs)


def test_a_failed_design_is_a_result(sso):
    # Window 0 (3 pi TU) at phase 0.5: the LOSL arc escapes (paper Fig. 11), no guess exists.
    r = sailtraj.design_transfer(sso, arrival_phase=0.5, window=0)
    assert r["stage"] in ("none", "guess", "geo", "perigee")
    assert r["reason"] and r["reason"] != "completed"


def test_losl_map_finds_the_quickest_transfer(sso):
    m = sailtraj.losl_map(sso, samples=40, max_days=120)
    assert m["arrival_phase"].shape == (40,)
    assert set(m["stop"]) <= {"earth-altitude", "earth-distance", "moon-impact", "time-limit",
                              "failed"}
    assert m["quickest_days"] is not None and 30 < m["quickest_days"] < 120


def test_mass_budget_reproduces_table_5():
    b = sailtraj.mass_budget(0.1, 1160.0)
    assert b["beta0"] == pytest.approx(0.0455, abs=5e-5)
    assert b["sail_side_m"] == pytest.approx(185.71, abs=0.01)
    # 344.88 kg from the paper's stated constants; it prints 344.90 (docs/DECISIONS.md).
    assert b["sail_mass_kg"] == pytest.approx(344.90, abs=0.025)
    assert b["rows_kg"]["Payload"] == pytest.approx(232.89, abs=0.01)
    with pytest.raises(ValueError):
        sailtraj.mass_budget(0.1, -5.0)


def test_the_example_script_designs_verifies_and_plots(source_dir, tmp_path):
    script = source_dir / "examples" / "python" / "design_one.py"
    out = tmp_path / "t52"
    r = subprocess.run([sys.executable, str(script), "--guess", "52", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "verification PASSED" in r.stdout
    assert sailtraj.Solution.load(str(out) + ".json").transfer_days == pytest.approx(52.69, abs=0.01)
    assert (tmp_path / "t52.png").stat().st_size > 10000


def test_solution_export_gives_the_cli_rows_as_arrays(source_dir):
    """Solution.export: the node rows (a phase-boundary node once), NaN controls on the
    sail-off rows, the ECI frame, uniform sampling and bad input (docs/solution-format.md,
    "Export")."""
    s = sailtraj.Solution.load(str(source_dir / "tests/data/verify_heo_0125_w1.json"))
    phases = s.phases
    e = s.export()
    n = len(phases[0]["t"]) + len(phases[1]["t"]) - 1
    assert e["frame"] == "synodic"
    assert e["r_km"].shape == (n, 3) and e["normal"].shape == (n, 3) and e["x_syn"].shape == (n, 6)
    assert np.all(np.diff(e["t"]) > 0)
    assert np.array_equal(e["t"][:len(phases[0]["t"]) - 1], phases[0]["t"][:-1])
    # Synodic: the node states scaled to km (barycentric axes).
    assert np.allclose(e["r_km"][0], phases[0]["x"][0][:3] * 384400.0, rtol=0, atol=1e-9)
    off = ~e["sail_on"]
    assert off.sum() == len(phases[0]["t"]) - 1
    assert np.all(e["phase"][off] == 0) and np.all(e["phase"][~off] == 1)
    assert np.all(np.isnan(e["cone_deg"][off])) and np.all(np.isnan(e["normal"][off]))
    assert np.allclose(np.linalg.norm(e["normal"][~off], axis=1), 1.0, atol=1e-14)
    assert np.all(e["cone_deg"][~off] <= 90.0 + 1e-6)
    # ECI: the same states, Earth-centred inertial; the altitudes do not depend on the frame.
    eci = s.export(frame="eci")
    assert np.allclose(np.linalg.norm(eci["r_km"], axis=1) - 6378.137, eci["earth_altitude_km"],
                       rtol=0, atol=1e-8)
    assert np.array_equal(eci["earth_altitude_km"], e["earth_altitude_km"])
    u = s.export(step_days=0.5)
    assert np.all(np.diff(u["t_days"]) <= 0.5 + 1e-12) and np.all(np.diff(u["t_days"]) > 0)
    assert u["t"][0] == phases[0]["t"][0] and u["t"][-1] == phases[1]["t"][-1]
    assert np.count_nonzero(u["t"] == phases[1]["t"][0]) == 1
    for kwargs, what in [({"frame": "ecliptic"}, "frame"),
                         ({"step_days": 0}, r"export\.step_days: value 0 is outside"),
                         ({"step_days": 1e-13}, "step_days")]:
        with pytest.raises(ValueError, match=what):
            s.export(**kwargs)
    with pytest.raises(TypeError, match='export.step_days: expected a number, got "x"'):
        s.export(step_days="x")
