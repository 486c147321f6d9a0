"""One validation path: a bad value gets the same message from every entry.

The same bad values go through a mission file (read by Python and by the CLI's --mission), a
Python keyword of design_transfer, the CLI's `--set KEY=VALUE` and a study sweep (make_study
and `python3 -m sailtraj.study --set`); each entry must report the field table's message
(scenarios/formats/field_reader.h): field, value as typed, allowed range. None of these starts
a design: every value is refused before the target orbit is made.
"""
import json
import os
import pathlib
import subprocess
import sys

import pytest

import sailtraj
from sailtraj.study import make_study

# (canonical field, keyword, the bad value, the message every entry gives)
CASES = [
    ("parking_orbit.perigee_altitude_km", "perigee_altitude_km", -300,
     "parking_orbit.perigee_altitude_km: value -300 is outside [100, 1e+06] km"),
    ("parking_orbit.inclination_deg", "inclination_deg", 200,
     "parking_orbit.inclination_deg: value 200 is outside [0, 180] deg"),
    ("parking_orbit.argp_deg", "argp_deg", 400.5,
     "parking_orbit.argp_deg: value 400.5 is outside [-360, 360] deg"),
    ("path_constraints.max_rotation_rate_deg_per_day", "max_rotation_rate_deg_per_day", 0,
     "path_constraints.max_rotation_rate_deg_per_day: value 0 is outside [0.001, 1e+06] "
     "deg/day"),
    ("ballistic_days", "ballistic_days", -0.1,
     "ballistic_days: value -0.1 is outside [0.001, 100] days"),
    ("continuation.geo_steps", "geo_steps", 0,
     "continuation.geo_steps: value 0 is outside [1, 1000]"),
    ("continuation.geo_steps", "geo_steps", 2.5,
     "continuation.geo_steps: expected an integer, got 2.5"),
    ("continuation.fold_lengthen_days", "fold_lengthen_days", 31,
     "continuation.fold_lengthen_days: value 31 is outside [0, 30] days"),
    ("solver.max_iterations", "max_iterations", 0,
     "solver.max_iterations: value 0 is outside [1, 100000]"),
    ("solver.progress_min_reduction", "progress_min_reduction", 1,
     "solver.progress_min_reduction: value 1 is outside [1.000001, 1e+12]"),
    ("solver.reuse_factorization_ratio", "reuse_factorization_ratio", 1.0,
     "solver.reuse_factorization_ratio: value 1.0 is outside [0, 0.99]"),
    ("solver.globalization", "globalization", "newton",
     'solver.globalization: value "newton" is not one of line-search, dogleg'),
    ("path_constraints.rate_limit", "rate_limit", "yes",
     'path_constraints.rate_limit: expected true or false, got "yes"'),
]
IDS = [f"{c[1]}={c[2]!r}" for c in CASES]


def _text(value):
    """The value as a flag's text: a number or word as the user types it."""
    return value if isinstance(value, str) else json.dumps(value)


def _mission_doc(field, value):
    doc = {"format": "sailtraj.mission.v1"}
    node = doc
    parts = field.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value
    return doc


def _binary():
    binary = os.environ.get("SAILTRAJ_BIN")
    if not binary:
        pytest.skip("SAILTRAJ_BIN not set (ctest sets it)")
    return binary


def _cli(*args):
    r = subprocess.run([_binary(), *args], capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout + r.stderr


@pytest.mark.parametrize("field, keyword, value, message", CASES, ids=IDS)
def test_a_mission_file_gives_the_message(field, keyword, value, message, tmp_path):
    path = tmp_path / "m.json"
    path.write_text(json.dumps(_mission_doc(field, value)))
    with pytest.raises(ValueError) as e:
        sailtraj.Mission.load(str(path))
    assert str(e.value) == f"{path}: {message}"


@pytest.mark.parametrize("field, keyword, value, message", CASES, ids=IDS)
def test_a_python_keyword_gives_the_message(field, keyword, value, message):
    wrong_type = "expected" in message
    with pytest.raises(TypeError if wrong_type else ValueError) as e:
        sailtraj.design_transfer(guess=52, **{keyword: value})
    assert str(e.value) == message
    # A mission given as a Mission, then the keyword: the same.
    with pytest.raises(TypeError if wrong_type else ValueError) as e:
        sailtraj.design_transfer(mission=sailtraj.Mission(), guess=52, **{keyword: value})
    assert str(e.value) == message


@pytest.mark.parametrize("field, keyword, value, message", CASES, ids=IDS)
def test_a_study_sweep_gives_the_message(field, keyword, value, message):
    with pytest.raises(ValueError) as e:
        make_study(sweep={field: [value]}, guesses=[52])
    assert str(e.value) == f"sweep: {message}"


@pytest.mark.parametrize("field, keyword, value, message", CASES, ids=IDS)
def test_the_cli_gives_the_message(field, keyword, value, message, tmp_path):
    out = str(tmp_path / "t.json")
    sso = str(tmp_path / "no-orbit.json")  # never read: the value is refused first
    for key in (field, keyword):  # the dotted path or the keyword: one table maps both
        status, output = _cli("transfer", "--sso", sso, "--guess", "52",
                              "--set", f"{key}={_text(value)}", "--out", out)
        assert status == 2, output
        assert f"sailtraj: error: {message}\n" in output, output
    path = tmp_path / "m.json"
    path.write_text(json.dumps(_mission_doc(field, value)))
    status, output = _cli("transfer", "--mission", str(path), "--guess", "52", "--out", out)
    assert status == 2, output
    assert f"sailtraj: error: --mission: {path}: {message}\n" in output, output
    assert not pathlib.Path(out).exists()


def test_the_study_cli_gives_the_message(tmp_path):
    field, _, value, message = CASES[0]
    r = subprocess.run([sys.executable, "-m", "sailtraj.study", "--set", f"{field}={value}",
                        "--guesses", "52", "--out", str(tmp_path / "study")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stdout + r.stderr
    assert f"error: sweep: {message}\n" in r.stderr
    assert not (tmp_path / "study").exists()


def test_a_check_between_fields_gives_one_message_too(tmp_path):
    message = ("continuation.slow_step_iterations: value 4 must exceed "
               "continuation.fast_step_iterations 9 (or be 0: off)")
    doc = {"format": "sailtraj.mission.v1",
           "continuation": {"fast_step_iterations": 9, "slow_step_iterations": 4}}
    with pytest.raises(ValueError) as e:
        sailtraj.Mission.from_json(json.dumps(doc))
    assert str(e.value) == f"<string>: {message}"
    with pytest.raises(ValueError) as e:
        sailtraj.design_transfer(guess=52, fast_step_iterations=9, slow_step_iterations=4)
    assert str(e.value) == message
    with pytest.raises(ValueError) as e:
        make_study(mission=doc, guesses=[52])
    assert str(e.value) == f"mission: <string>: {message}"
    status, output = _cli("transfer", "--sso", str(tmp_path / "o.json"), "--guess", "52",
                          "--set", "fast_step_iterations=9", "--set", "slow_step_iterations=4",
                          "--out", str(tmp_path / "t.json"))
    assert status == 2 and f"sailtraj: error: {message}\n" in output, output


# Values that only some entries take (the guess, the design arguments, the mass budget's).
@pytest.mark.parametrize("kwargs, error, message", [
    (dict(guess=200), ValueError, "guess: value 200 is outside [0, 159]"),
    (dict(guess=-1), ValueError, "guess: value -1 is outside [0, 159]"),
    (dict(guess="52"), TypeError, 'guess: expected an integer, got "52"'),
    (dict(guess=52.5), TypeError, "guess: expected an integer, got 52.5"),
    (dict(guess=True), TypeError, "guess: expected an integer, got True"),
    (dict(arrival_phase=1.0, window=0), ValueError, "arrival_phase: value 1.0 is outside [0, 1)"),
    (dict(arrival_phase=float("nan"), window=0), ValueError,
     "arrival_phase: value nan is outside [0, 1)"),
    (dict(arrival_phase=0.5, window=4), ValueError, "window: value 4 is outside [0, 3]"),
    (dict(guess=52, mission=42), TypeError,
     "mission: expected a sailtraj.Mission or a mission file path, got 42"),
    (dict(guess=52, sso="orbit.json"), TypeError,
     "sso: expected a sailtraj.Orbit, got 'orbit.json' (read a file with sailtraj.Orbit.load)"),
])
def test_design_arguments_are_checked_by_the_table(kwargs, error, message):
    with pytest.raises(error) as e:
        sailtraj.design_transfer(**kwargs)
    assert str(e.value) == message


@pytest.mark.parametrize("flags, message", [
    (["--guess", "200"], "guess: value 200 is outside [0, 159]"),
    (["--guess", "52.5"], "guess: expected an integer, got 52.5"),
    (["--guess", "x"], 'guess: expected an integer, got "x"'),
    (["--arrival-phase", "1", "--window", "0"], "arrival_phase: value 1 is outside [0, 1)"),
    (["--arrival-phase", "0.5", "--window", "4"], "window: value 4 is outside [0, 3]"),
    (["--guess", "52", "--set", "guess_grid.nope=3"], "--set: 'guess_grid.nope' is not a "
     "mission field"),
])
def test_design_flags_are_checked_by_the_table(flags, message, tmp_path):
    status, output = _cli("transfer", "--sso", str(tmp_path / "o.json"), *flags,
                          "--out", str(tmp_path / "t.json"))
    assert status == 2, output
    assert f"sailtraj: error: {message}" in output, output


def test_the_mass_budget_quotes_a0_as_typed(tmp_path):
    message = "a0: value -0.1 is outside [0, 10] DU/TU^2"
    with pytest.raises(ValueError) as e:
        sailtraj.mass_budget(a0=-0.1)
    assert str(e.value) == message
    with pytest.raises(ValueError) as e:
        sailtraj.Mission.from_json('{"format": "sailtraj.mission.v1", "a0": -0.1}')
    assert str(e.value) == f"<string>: {message}"
    status, output = _cli("mass", "--a0", "-0.1")
    assert status == 2 and f"sailtraj: error: {message}\n" in output, output
    with pytest.raises(ValueError, match=r"mass_kg: value -5 is outside \(0, 1e\+09\] kg"):
        sailtraj.mass_budget(mass_kg=-5)
    with pytest.raises(TypeError, match="a0: expected a number, got None"):
        sailtraj.mass_budget(a0=None)


# The pole-sitter's problem: Python keyword and CLI flag, one message (the field table's).
POLE_SITTER_CASES = [
    ("beta0", "--beta0", 1.5, "beta0: value 1.5 is outside [0, 1]"),
    ("d_min", "--dmin", 0, "d_min: value 0 is outside [1e-04, 0.1] AU"),
    ("d_max", "--dmax", 0.5, "d_max: value 0.5 is outside [1e-04, 0.1] AU"),
    ("isp_s", "--isp", 0, "isp_s: value 0 is outside [1, 1e+06] s"),
    ("m0_kg", "--m0-kg", -1, "m0_kg: value -1 is outside [0.001, 1e+09] kg"),
    ("segments", "--segments", 1, "segments: value 1 is outside [2, 2000]"),
]


@pytest.mark.parametrize("keyword, flag, value, message", POLE_SITTER_CASES,
                         ids=[c[0] for c in POLE_SITTER_CASES])
def test_the_pole_sitter_checks_python_and_cli_alike(keyword, flag, value, message, tmp_path):
    kwargs = {"beta0": 0.05, keyword: value}
    with pytest.raises(ValueError) as e:
        sailtraj.pole_sitter(**kwargs)
    assert str(e.value) == message
    flags = ["--beta0", "0.05"] if keyword != "beta0" else []
    status, output = _cli("pole-sitter", *flags, flag, json.dumps(value), "--out",
                          str(tmp_path / "ps.json"))
    assert status == 2, output
    assert f"sailtraj: error: {message}" in output, output
    assert not (tmp_path / "ps.json").exists()


@pytest.mark.parametrize("guesses, message", [
    ("200", "guess: value 200 is outside [0, 159]"),
    ("4,x", 'guess: expected an integer, got "x"'),
    ("5-3", "--guesses: '5-3' runs backwards (give it as 3-5)"),
])
def test_batch_guesses_are_checked_as_the_guess_field(guesses, message, tmp_path):
    """`batch --guesses` checks each number as `transfer --guess` and guess= do."""
    status, output = _cli("batch", "--sso", str(tmp_path / "o.json"), "--guesses", guesses,
                          "--out", str(tmp_path / "b"))
    assert status == 2, output
    assert f"sailtraj: error: {message}" in output, output
    assert not (tmp_path / "b").exists()


# The LOSL map: Python keyword and CLI flag, one message.
LOSL_MAP_CASES = [
    ("samples", "--samples", 0, "losl_map.samples: value 0 is outside [1, 1000000]"),
    ("max_days", "--days", -3, "losl_map.max_days: value -3 is outside (0, 10000] days"),
    ("jobs", "--jobs", 0, "losl_map.jobs: value 0 is outside [1, 1024]"),
]


@pytest.mark.parametrize("keyword, flag, value, message", LOSL_MAP_CASES,
                         ids=[c[0] for c in LOSL_MAP_CASES])
def test_the_losl_map_checks_python_and_cli_alike(sso, keyword, flag, value, message, tmp_path):
    with pytest.raises(ValueError) as e:
        sailtraj.losl_map(sso, **{keyword: value})
    assert str(e.value) == message
    orbit = tmp_path / "sso.json"
    sso.save(str(orbit))
    status, output = _cli("losl-map", "--sso", str(orbit), flag, json.dumps(value), "--out",
                          str(tmp_path / "m.csv"))
    assert status == 2, output
    assert f"sailtraj: error: {message}" in output, output
    with pytest.raises(TypeError, match="losl_map.samples: expected an integer"):
        sailtraj.losl_map(sso, samples=2.5)


def test_missing_files_are_file_not_found(tmp_path):
    missing = str(tmp_path / "nope.json")
    for load in (sailtraj.Solution.load, sailtraj.Mission.load, sailtraj.Orbit.load):
        with pytest.raises(FileNotFoundError) as e:
            load(missing)
        assert e.value.filename == missing
    with pytest.raises(FileNotFoundError):
        sailtraj.design_transfer(mission=missing, guess=52)
    with pytest.raises(FileNotFoundError):
        sailtraj.design_transfer(mission=pathlib.Path(missing), guess=52)
    with pytest.raises(TypeError, match="path: expected a file path"):
        sailtraj.Solution.load(42)


def test_state_at_a_non_finite_time_is_a_value_error(sso):
    with pytest.raises(ValueError, match=r"t: value nan is not a finite time \[TU\]"):
        sso.state_at(float("nan"))
    assert sso.state_at(0.25).shape == (6,)


def test_the_docs_give_every_fields_range(source_dir):
    """docs/mission-format.md lists each mission field with the range the reader checks."""
    text = (source_dir / "docs" / "mission-format.md").read_text()
    rows = {line.split("|")[1].strip().strip("`"): line for line in text.splitlines()
            if line.startswith("| `")}
    for f in sailtraj._sailtraj._field_table():
        if not f["in_mission"]:
            continue
        assert f["name"] in rows, f["name"]
        assert f"`{f['allowed']}`" in rows[f["name"]], (f["name"], f["allowed"])


def test_valid_keywords_still_reach_the_design(sso):
    # numpy scalars and ints for numbers are values like any other.
    np = pytest.importorskip("numpy")
    steps = []
    r = sailtraj.design_transfer(sso, guess=np.int64(52), perigee_altitude_km=np.float64(250),
                                 max_iterations=100, progress=lambda s: (steps.append(s), False)[1])
    assert r["stopped_by_callback"] and steps
