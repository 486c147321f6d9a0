"""verify with no target orbit and no options: every solution carries what verification needs
in its design block (its mission, rate-limit mode, parking orbit, target-time offset and the
target orbit: its file, the SSO parameters that regenerate it to the bit, or the table), for
files from design_transfer, design_pair, optimize and a Dask study, read back by Python and by
`sailtraj verify FILE`. What a block lacks is a ValueError naming it."""
import json
import os
import subprocess

import pytest

import sailtraj
from sailtraj import study as st


def cli_verify(path):
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set (ctest sets it)")
    return subprocess.run([binary, "verify", str(path)], capture_output=True, text=True)


def failed(report):
    return [c["name"] for c in report["checks"] if not c["pass"]]


@pytest.fixture(scope="module")
def no_rate(sso):
    return sailtraj.design_transfer(sso, guess=52, rate_limit=False)


@pytest.fixture(scope="module")
def inclined(sso):
    return sailtraj.design_transfer(sso, guess=52, inclination_deg=28.5)


def test_a_no_rate_design_verifies_against_its_own_mission(no_rate, tmp_path):
    assert no_rate["stage"] == "heo", no_rate["reason"]
    sol = no_rate["solution"]
    # The orbit handed over is the mission's SSO to the bit: its parameters, not its table.
    assert set(sol.design["target_orbit"]) == {"sso", "fingerprint"}
    report = sailtraj.verify(sol)
    assert report["passed"], failed(report)
    # Explicit options override the block: with the paper's rate limit it fails that check.
    assert failed(sailtraj.verify(sol, rate_limit=True)) == ["max_rotation_rate"]
    path = tmp_path / "no_rate.json"
    sol.save(str(path))
    assert sailtraj.verify(sailtraj.Solution.load(str(path)))["passed"]
    r = cli_verify(path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "PASSED" in r.stdout and "no rate limit" in r.stderr


def test_a_28_5_deg_design_verifies_against_its_parking_orbit(inclined, tmp_path):
    assert inclined["stage"] == "heo", inclined["reason"]
    sol = inclined["solution"]
    report = sailtraj.verify(sol)
    assert report["passed"], failed(report)
    incl = next(c for c in report["checks"] if c["name"] == "inclination")
    assert incl["bound"] == 28.5
    assert failed(sailtraj.verify(sol, inclination_deg=6.0)) == ["inclination"]
    path = tmp_path / "i285.json"
    sol.save(str(path))
    r = cli_verify(path)
    assert r.returncode == 0, r.stdout + r.stderr


def test_spacecraft_2_and_an_optimised_file_verify_with_no_arguments(sso, no_rate, tmp_path):
    p = sailtraj.design_pair(sso, no_rate["solution"], rate_limit=False)
    assert p["converged"], p["reason"]
    sc2 = p["solution"]
    assert sc2.design["command"] == "pair"
    assert sc2.design["target_time_offset"] == 0.5 * sso.period
    assert sailtraj.verify(sc2)["passed"]
    assert not sailtraj.verify(sc2, target_time_offset=0.0)["passed"]
    sc2.save(str(tmp_path / "sc2.json"))
    assert cli_verify(tmp_path / "sc2.json").returncode == 0
    o = sailtraj.optimize(no_rate["solution"], max_iterations=0)
    assert o["ok"], o["reason"]
    assert sailtraj.verify(o["solution"])["passed"]
    o["solution"].save(str(tmp_path / "opt.json"))
    assert cli_verify(tmp_path / "opt.json").returncode == 0


def test_an_orbit_of_another_origin_is_embedded(tmp_path):
    orbit = sailtraj.sso(samples=300)  # not the mission's tabulation
    r = sailtraj.design_transfer(orbit, guess=52, rate_limit=False)
    assert r["stage"] == "heo", r["reason"]
    sol = r["solution"]
    assert "table" in sol.design["target_orbit"] and "sso" not in sol.design["target_orbit"]
    assert sailtraj.verify(sol)["passed"]
    sol.save(str(tmp_path / "embedded.json"))
    assert cli_verify(tmp_path / "embedded.json").returncode == 0


def test_what_a_solution_lacks_is_a_value_error_naming_it(source_dir, sso, no_rate, tmp_path):
    bare = sailtraj.Solution.load(str(source_dir / "tests/data/verify_heo_0125_w1.json"))
    with pytest.raises(ValueError, match="no design block"):
        sailtraj.verify(bare)
    target = sailtraj.Orbit.load(str(source_dir / "tests/data/verify_sso_theta0.json"))
    assert sailtraj.verify(bare, target, rate_limit=False)["passed"]  # as before
    doc = json.loads(no_rate["solution"].to_json())
    del doc["design"]["target_orbit"]  # a block written before the field existed
    with pytest.raises(ValueError, match="names no target orbit"):
        sailtraj.verify(sailtraj.Solution.from_json(json.dumps(doc)))
    assert sailtraj.verify(sailtraj.Solution.from_json(json.dumps(doc)), sso)["passed"]
    doc = json.loads(no_rate["solution"].to_json())
    del doc["design"]["mission"]
    with pytest.raises(ValueError, match=r"design\.mission"):
        sailtraj.verify(sailtraj.Solution.from_json(json.dumps(doc)))


def test_the_files_of_a_dask_study_verify_with_no_arguments(tmp_path):
    study = st.make_study(guesses="52", sweep={"path_constraints.rate_limit": [False]})
    cluster = st.embedded_cluster(1)
    try:
        from distributed import Client
        with Client(cluster) as client:
            summary = st.run(study, tmp_path, client=client, progress=False, log=lambda _: None)
    finally:
        cluster.close()
    assert summary["total"]["pair"] == 1
    records = st.read_records(tmp_path / "results.jsonl")
    names = [r[f] for r in records for f in ("perigee_solution", "heo_solution", "sc2_solution")]
    assert len(names) == 3
    for name in names:
        sol = sailtraj.Solution.load(str(tmp_path / name))
        assert "sso" in sol.design["target_orbit"], name
        report = sailtraj.verify(sol)
        assert report["passed"], (name, failed(report))
        r = cli_verify(tmp_path / name)
        assert r.returncode == 0, (name, r.stdout + r.stderr)


def test_cli_optimize_finds_the_orbit_the_file_names_from_another_folder(tmp_path):
    """`sailtraj optimize FILE` from another working directory: the design block names the
    orbit file relative to the folder the design ran in; optimize resolves it against the
    solution's folder, as verify does (before, it opened 'sso.json' in the working directory
    and stopped with exit 2)."""
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set (ctest sets it)")
    source = os.environ.get("SAILTRAJ_SOURCE_DIR", ".")
    design_dir, other = tmp_path / "design", tmp_path / "elsewhere"
    design_dir.mkdir()
    other.mkdir()
    run = lambda args, cwd: subprocess.run([os.path.abspath(binary)] + args, cwd=cwd,
                                           capture_output=True, text=True)
    assert run(["sso", "--out", "sso.json"], design_dir).returncode == 0
    r = run(["transfer", "--sso", "sso.json", "--mission",
             os.path.abspath(os.path.join(source, "data", "paper-mission.json")), "--guess",
             "52", "--out", "t.json"], design_dir)
    assert r.returncode == 0, r.stdout + r.stderr
    r = run(["optimize", str(design_dir / "t.json"), "--max-iterations", "0", "--out",
             "fast.json"], other)
    assert r.returncode == 0, r.stdout + r.stderr
    assert cli_verify(other / "fast.json").returncode == 0
