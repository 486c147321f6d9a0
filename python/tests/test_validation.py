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
    """docs/mission-format.md lists each field of the table, the mission's and the flags' and
    keywords' that are not (its last section), with the range the entries check."""
    text = (source_dir / "docs" / "mission-format.md").read_text()
    rows = {line.split("|")[1].strip().strip("`"): line for line in text.splitlines()
            if line.startswith("| `")}
    for f in sailtraj._sailtraj._field_table():
        assert f["name"] in rows, f["name"]
        assert f"`{f['allowed']}`" in rows[f["name"]], (f["name"], f["allowed"])


def test_valid_keywords_still_reach_the_design(sso):
    # numpy scalars and ints for numbers are values like any other.
    np = pytest.importorskip("numpy")
    steps = []
    r = sailtraj.design_transfer(sso, guess=np.int64(52), perigee_altitude_km=np.float64(250),
                                 max_iterations=100, progress=lambda s: (steps.append(s), False)[1])
    assert r["stopped_by_callback"] and steps


# Issue 33: the flags and keywords that are not mission fields. Each row: the table's field,
# its kind ("number" / "integer", for the wrong-type message; "choice": a word it does not
# list), the command line (ARGS with "{v}" for the value and "{out}" for the output file; None:
# no flag), the Python call (call(ctx, v); None: no keyword), the bad value and the message
# both entries give.
STATE = "1.132718797987354,0,0,0,-0.063655747270531,0.30"
STATE_ARRAY = [1.132718797987354, 0, 0, 0, -0.063655747270531, 0.30]
OFF_TABLE_CASES = [
    ("family.steps", "integer", ["family", "--steps", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(steps=v), 0, "family.steps: value 0 is outside [1, 100000]"),
    ("family.a0_max", "number", ["family", "--a0-max", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(a0_max=v), -1,
     "family.a0_max: value -1 is outside (0, 10] DU/TU^2"),
    ("family.alpha_deg", "number", ["family", "--a0-max", "0.02", "--alpha-deg", "{v}", "--out",
                                    "{out}"],
     lambda c, v: sailtraj.family(a0_max=0.02, alpha_deg=v), 95,
     "family.alpha_deg: value 95 is outside [-90, 90] deg"),
    ("family.z0_min", "number", ["family", "--z0-min", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(z0_min=v), 0, "family.z0_min: value 0 is outside (0, 10] DU"),
    ("family.z0_max", "number", ["family", "--z0-max", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(z0_max=v), 11, "family.z0_max: value 11 is outside (0, 10] DU"),
    ("family.max_step", "number", ["family", "--max-step", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(max_step=v), 0, "family.max_step: value 0 is outside (0, 10]"),
    ("family.min_step", "number", ["family", "--min-step", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(min_step=v), -1,
     "family.min_step: value -1 is outside (0, 10]"),
    ("family.member", "integer", ["family", "--member", "{v}", "--orbit-out", "{out}.orbit",
                                  "--out", "{out}"],
     None, -1, "family.member: value -1 is outside [0, 100000]"),
    ("family.samples", "integer", None, lambda c, v: sailtraj.family(samples=v), 10,
     "family.samples: value 10 is outside [200, 100000]"),
    ("a0", "number", ["sso", "--a0", "{v}", "--out", "{out}"], lambda c, v: sailtraj.sso(a0=v),
     -0.5, "a0: value -0.5 is outside [0, 10] DU/TU^2"),
    ("target_orbit.sso.pitch_deg", "number", ["sso", "--alpha-deg", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.sso(pitch_deg=v), 91,
     "target_orbit.sso.pitch_deg: value 91 is outside [-90, 90] deg"),
    ("target_orbit.sso.synodic_periods", "integer", ["sso", "--periods", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.sso(synodic_periods=v), 13,
     "target_orbit.sso.synodic_periods: value 13 is outside [1, 12]"),
    ("sso.revolutions", "integer", ["sso", "--revolutions", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.sso(revolutions=v), -1, "sso.revolutions: value -1 is outside [0, 12]"),
    ("target_orbit.sso.samples", "integer", ["sso", "--samples", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.sso(samples=v), 199,
     "target_orbit.sso.samples: value 199 is outside [200, 100000]"),
    ("sso.arcs_per_rev", "integer", ["sso", "--arcs-per-rev", "{v}", "--out", "{out}"], None, 1,
     "sso.arcs_per_rev: value 1 is outside [2, 1000]"),
    ("pole_sitter.refine", "integer", ["pole-sitter", "--beta0", "0.05", "--refine", "{v}",
                                       "--out", "{out}"],
     lambda c, v: sailtraj.pole_sitter(beta0=0.05, refine=[v]), 3000,
     "pole_sitter.refine: value 3000 is outside [2, 2000]"),
    ("pole_sitter.max_iterations", "integer", ["pole-sitter", "--beta0", "0.05",
                                               "--max-iterations", "{v}", "--out", "{out}"],
     None, 0, "pole_sitter.max_iterations: value 0 is outside [1, 1000000]"),
    ("pole_sitter.warm_max_iterations", "integer",
     ["pole-sitter", "--beta0", "0.05", "--warm-max-iterations", "{v}", "--out", "{out}"], None,
     0, "pole_sitter.warm_max_iterations: value 0 is outside [1, 1000000]"),
    ("pole_sitter.refine_max_iterations", "integer",
     ["pole-sitter", "--beta0", "0.05", "--refine-max-iterations", "{v}", "--out", "{out}"],
     None, 0, "pole_sitter.refine_max_iterations: value 0 is outside [1, 1000000]"),
    ("pole_sitter.step_time_limit", "number",
     ["pole-sitter", "--beta0", "0.05", "--step-time-limit", "{v}", "--out", "{out}"], None, 0.5,
     "pole_sitter.step_time_limit: value 0.5 is outside [1, 1e+06] s"),
    ("pole_sitter.d_step", "number",
     ["pole-sitter", "--beta0", "0.05", "--d-step", "{v}", "--out", "{out}"], None, 0.1,
     "pole_sitter.d_step: value 0.1 is outside [1e-05, 0.05] AU"),
    ("pole_sitter.warm_barrier", "number",
     ["pole-sitter", "--beta0", "0.05", "--warm-barrier", "{v}", "--out", "{out}"], None, 2,
     "pole_sitter.warm_barrier: value 2 is outside [1e-12, 1]"),
    ("pole_sitter.max_infeasibility", "number",
     ["pole-sitter", "--beta0", "0.05", "--max-infeasibility", "{v}", "--out", "{out}"], None, 0,
     "pole_sitter.max_infeasibility: value 0 is outside [1e-08, 1e+08]"),
    ("pole_sitter.warm_max_infeasibility", "number",
     ["pole-sitter", "--beta0", "0.05", "--warm-max-infeasibility", "{v}", "--out", "{out}"],
     None, 0, "pole_sitter.warm_max_infeasibility: value 0 is outside [1e-08, 1e+08]"),
    ("pole_sitter.refine_barrier", "number",
     ["pole-sitter", "--beta0", "0.05", "--refine-barrier", "{v}", "--out", "{out}"], None, 0,
     "pole_sitter.refine_barrier: value 0 is outside [1e-12, 1]"),
    ("pole_sitter.direct_max_infeasibility", "number",
     ["pole-sitter", "--beta0", "0.05", "--direct-max-infeasibility", "{v}", "--out", "{out}"],
     None, 0, "pole_sitter.direct_max_infeasibility: value 0 is outside [1e-08, 1e+08]"),
    ("pole_sitter.d_start", "number",
     ["pole-sitter", "--beta0", "0.05", "--d-start", "{v}", "--out", "{out}"], None, 0.06,
     "pole_sitter.d_start: value 0.06 is outside [0.002, 0.05] AU"),
    ("optimize.max_iterations", "integer",
     ["optimize", "{sol}", "--sso", "{orbit}", "--max-iterations", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize(c["sol"], c["orbit"], max_iterations=v), -1,
     "optimize.max_iterations: value -1 is outside [0, 1000000]"),
    ("optimize.max_meshes", "integer",
     ["optimize", "{sol}", "--sso", "{orbit}", "--max-meshes", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize(c["sol"], c["orbit"], max_meshes=v), 0,
     "optimize.max_meshes: value 0 is outside [1, 100]"),
    ("target_time_offset", "number",
     ["optimize", "{sol}", "--sso", "{orbit}", "--target-offset", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize(c["sol"], c["orbit"], target_time_offset=v), -2000000,
     "target_time_offset: value -2000000 is outside [-1e+06, 1e+06] TU"),
    ("target_time_offset", "number",
     ["verify", "{sol}", "--sso", "{orbit}", "--target-offset", "{v}", "--json"],
     lambda c, v: sailtraj.verify(c["sol"], c["orbit"], target_time_offset=v), 2000000,
     "target_time_offset: value 2000000 is outside [-1e+06, 1e+06] TU"),
    ("sc2_time_offset", "number", None,
     lambda c, v: sailtraj.optimize_pair(c["sol"], c["sol"], c["orbit"], sc2_time_offset=v),
     2000000, "sc2_time_offset: value 2000000 is outside [-1e+06, 1e+06] TU"),
    ("verify.propagation_tolerance", "number", None,
     lambda c, v: sailtraj.verify(c["sol"], c["orbit"], propagation_tolerance=v), 0,
     "verify.propagation_tolerance: value 0 is outside (0, 1] DU"),
    ("parking_orbit.perigee_altitude_km", "number", None,
     lambda c, v: sailtraj.verify(c["sol"], c["orbit"], perigee_altitude_km=v), -300,
     "parking_orbit.perigee_altitude_km: value -300 is outside [100, 1e+06] km"),
    ("export.step_days", "number", ["export", "{sol}", "--step-days", "{v}", "--out", "{out}"],
     lambda c, v: c["sol"].export(step_days=v), -2,
     "export.step_days: value -2 is outside (0, 36525] days"),
    ("propagate.rtol", "number",
     ["propagate", "--state", STATE, "--t0", "0", "--tf", "1", "--rtol", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.propagate(STATE_ARRAY, 0, 1, rtol=v), 0,
     "propagate.rtol: value 0 is outside (0, 1)"),
    ("propagate.max_steps", "integer",
     ["propagate", "--state", STATE, "--t0", "0", "--tf", "1", "--max-steps", "{v}", "--out",
      "{out}"], None, 0, "propagate.max_steps: value 0 is outside [1, 2000000000]"),
    ("propagate.stop_earth_altitude_km", "number",
     ["propagate", "--state", STATE, "--t0", "0", "--tf", "1", "--stop-earth-altitude", "{v}",
      "--out", "{out}"],
     lambda c, v: sailtraj.propagate(STATE_ARRAY, 0, 1, stop_earth_altitude_km=v), 2000000,
     "propagate.stop_earth_altitude_km: value 2000000 is outside [0, 1e+06] km"),
    ("propagate.max_earth_distance", "number",
     ["propagate", "--state", STATE, "--t0", "0", "--tf", "1", "--max-earth-distance", "{v}",
      "--out", "{out}"],
     lambda c, v: sailtraj.propagate(STATE_ARRAY, 0, 1, max_earth_distance=v), 5000,
     "propagate.max_earth_distance: value 5000 is outside (0, 1000] DU"),
    ("tf", "number", ["propagate", "--state", STATE, "--t0", "0", "--tf", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.propagate(STATE_ARRAY, 0, v), 2000000,
     "tf: value 2000000 is outside [-1e+06, 1e+06] TU"),
    ("a0", "number",
     ["propagate", "--state", STATE, "--t0", "0", "--tf", "1", "--a0", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.propagate(STATE_ARRAY, 0, 1, a0=v), 11,
     "a0: value 11 is outside [0, 10] DU/TU^2"),
    ("collocate.segments", "integer",
     ["collocate", "--state", STATE, "--t0", "0", "--tf", "1", "--segments", "{v}", "--out",
      "{out}"], None, 0, "collocate.segments: value 0 is outside [1, 100000]"),
    ("collocate.refine", "integer",
     ["collocate", "--state", STATE, "--t0", "0", "--tf", "1", "--segments", "4", "--refine",
      "{v}", "--out", "{out}"], None, 101, "collocate.refine: value 101 is outside [0, 100]"),
    ("collocate.tolerance", "number",
     ["collocate", "--state", STATE, "--t0", "0", "--tf", "1", "--segments", "4", "--tolerance",
      "{v}", "--out", "{out}"], None, 0, "collocate.tolerance: value 0 is outside (0, 1)"),
    ("losl_map.transfer_a0", "number",
     ["losl-map", "--sso", "{orbit_file}", "--transfer-a0", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.losl_map(c["orbit"], transfer_a0=v), -1,
     "losl_map.transfer_a0: value -1 is outside [0, 10] DU/TU^2"),
    ("losl_map.tolerance", "number",
     ["losl-map", "--sso", "{orbit_file}", "--tolerance", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.losl_map(c["orbit"], tolerance=v), 0.001,
     "losl_map.tolerance: value 0.001 is outside (0, 0.001)"),
    ("elements.t", "number", ["elements", "--state", STATE, "--t", "{v}"],
     lambda c, v: sailtraj.elements(STATE_ARRAY, t=v), -2000000,
     "elements.t: value -2000000 is outside [-1e+06, 1e+06] TU"),
    ("elements.phi20_deg", "number", ["elements", "--state", STATE, "--phi20", "{v}"],
     lambda c, v: sailtraj.elements(STATE_ARRAY, phi20_deg=v), 400,
     "elements.phi20_deg: value 400 is outside [-360, 360] deg"),
    ("orbit_start.phase", "number",
     ["propagate", "--from-orbit", "{orbit_file}", "--phase", "{v}", "--tf", "1", "--out",
      "{out}"], None, 1, "orbit_start.phase: value 1 is outside [0, 1)"),
    ("mass.sigma_star", "number", ["mass", "--sigma-star", "{v}"], None, 0,
     "mass.sigma_star: value 0 is outside (0, 1e+06] g/m^2"),
    ("mass.sail_loading", "number", ["mass", "--sail-loading", "{v}"], None, -1,
     "mass.sail_loading: value -1 is outside (0, 1e+06] g/m^2"),
    ("mass.cubesat_kg", "number", ["mass", "--cubesat-kg", "{v}"], None, 0,
     "mass.cubesat_kg: value 0 is outside (0, 1e+09] kg"),
    ("mass.apogee_km", "number", ["mass", "--apogee-km", "{v}"], None, -5,
     "mass.apogee_km: value -5 is outside (0, 1e+07] km"),
    ("mass.apogee_tolerance_km", "number", ["mass", "--apogee-tolerance-km", "{v}"], None, -1,
     "mass.apogee_tolerance_km: value -1 is outside [0, 1e+07] km"),
    ("mass.spacecraft_per_launch", "integer", ["mass", "--spacecraft-per-launch", "{v}"], None, 0,
     "mass.spacecraft_per_launch: value 0 is outside [1, 100000]"),
    ("mass.upper_stage_dry_kg", "number", ["mass", "--upper-stage", "333.2,{v}"], None, -1,
     "mass.upper_stage_dry_kg: value -1 is outside [0, 1e+09] kg"),
    ("dgeo.objective_tolerance", "number",
     ["dgeo", "transfer", "--objective-tolerance", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.dgeo_transfer(objective_tolerance=v), 1,
     "dgeo.objective_tolerance: value 1 is outside [1e-12, 0.1]"),
    ("dgeo.switch_resolution", "number",
     ["dgeo", "transfer", "--switch-resolution", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.dgeo_transfer(switch_resolution=v), 0.6,
     "dgeo.switch_resolution: value 0.6 is outside [1e-07, 0.5]"),
    # The commands' choices (D132): a word the table does not list; Python's wrong type is 3.
    ("hessian", "choice",
     ["optimize", "{sol}", "--sso", "{orbit}", "--hessian", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize(c["sol"], c["orbit"], hessian=v), "bfgs",
     'hessian: value "bfgs" is not one of exact, differences, limited-memory'),
    ("hessian", "choice",
     ["pole-sitter", "--beta0", "0.05", "--hessian", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize_pair(c["sol"], c["sol"], c["orbit"], hessian=v), "bfgs",
     'hessian: value "bfgs" is not one of exact, differences, limited-memory'),
    ("pole_sitter.recertify", "choice",
     ["pole-sitter", "--beta0", "0.05", "--recertify", "{v}", "--out", "{out}"], None, "yes",
     'pole_sitter.recertify: value "yes" is not one of on, off'),
    ("pole_sitter.refine_start", "choice",
     ["pole-sitter", "--beta0", "0.05", "--refine-start", "{v}", "--out", "{out}"], None, "both",
     'pole_sitter.refine_start: value "both" is not one of duals, primal'),
    ("optimize.objective", "choice",
     ["optimize", "{sol}", "--sso", "{orbit}", "--objective", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.optimize(c["sol"], c["orbit"], objective=v), "min-fuel",
     'optimize.objective: value "min-fuel" is not one of min-time, min-apogee'),
    ("export.frame", "choice", ["export", "{sol}", "--frame", "{v}", "--out", "{out}"],
     lambda c, v: c["sol"].export(frame=v), "ecef",
     'export.frame: value "ecef" is not one of synodic, eci'),
    ("family.point", "choice", ["family", "--point", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.family(point=v), "L3",
     'family.point: value "L3" is not one of L1, L2'),
    ("family.kind", "choice", ["family", "--kind", "{v}", "--out", "{out}"], None, "halo",
     'family.kind: value "halo" is not one of vertical-lyapunov'),
    ("dgeo.kind", "choice", ["dgeo", "transfer", "--kind", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.dgeo_transfer(kind=v), "up",
     'dgeo.kind: value "up" is not one of geo-to-dgeo, north-to-south, parking-to-dgeo, '
     'dgeo-to-parking'),
    ("ephemeris.days", "number",
     ["ephemeris", "--epoch", "2027-03-15T00:00:00", "--days", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris("2027-03-15T00:00:00", days=v), 0,
     "ephemeris.days: value 0 is outside (0, 36525] days"),
    ("ephemeris.step_hours", "number",
     ["ephemeris", "--epoch", "2027-03-15T00:00:00", "--step-hours", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris("2027-03-15T00:00:00", step_hours=v), -1,
     "ephemeris.step_hours: value -1 is outside (0, 8784] h"),
    ("ephemeris_orbit.periods", "integer",
     ["ephemeris-orbit", "--sso", "{orbit_file}", "--periods", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris_orbit(c["orbit"], periods=v), 3,
     "ephemeris_orbit.periods: value 3 is outside [4, 36]"),
    ("ephemeris_orbit.patches", "integer",
     ["ephemeris-orbit", "--sso", "{orbit_file}", "--patches", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris_orbit(c["orbit"], patches=v), 65,
     "ephemeris_orbit.patches: value 65 is outside [4, 64]"),
    ("ephemeris_orbit.step_hours", "number",
     ["ephemeris-orbit", "--sso", "{orbit_file}", "--step-hours", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris_orbit(c["orbit"], step_hours=v), 0,
     "ephemeris_orbit.step_hours: value 0 is outside (0, 24] h"),
    ("ephemeris_orbit.patch_epochs", "choice",
     ["ephemeris-orbit", "--sso", "{orbit_file}", "--patch-epochs", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris_orbit(c["orbit"], patch_epochs=v), "moon",
     'ephemeris_orbit.patch_epochs: value "moon" is not one of sun-angle, time'),
    ("ephemeris_orbit.member", "choice",
     ["ephemeris-orbit", "--sso", "{orbit_file}", "--member", "{v}", "--out", "{out}"],
     lambda c, v: sailtraj.ephemeris_orbit(c["orbit"], member=v), "best",
     'ephemeris_orbit.member: value "best" is not one of min-norm, nearest'),
    ("collocate.linear_solver", "choice",
     ["collocate", "--state", STATE, "--t0", "0", "--tf", "1", "--segments", "4",
      "--linear-solver", "{v}", "--out", "{out}"], None, "qr",
     'collocate.linear_solver: value "qr" is not one of umfpack, cholmod, spqr, envelope, '
     'dense'),
]
OFF_TABLE_IDS = [f"{c[0]}:{(c[2] or ['python'])[0]}" for c in OFF_TABLE_CASES]


@pytest.fixture(scope="module")
def off_table(sso, source_dir, tmp_path_factory):
    """The files the rows name: a solution with its target orbit, and an orbit file."""
    d = tmp_path_factory.mktemp("off_table")
    orbit_file = str(d / "sso.json")
    sso.save(orbit_file)
    data = source_dir / "tests" / "data"
    return {"sol": sailtraj.Solution.load(str(data / "verify_heo_0125_w1.json")),
            "sol_file": str(data / "verify_heo_0125_w1.json"),
            "orbit": sailtraj.Orbit.load(str(data / "verify_sso_theta0.json")),
            "orbit_file_sso": str(data / "verify_sso_theta0.json"), "orbit_file": orbit_file}


def _off_table_cli(args, value, ctx, out):
    subs = {"{v}": _text(value), "{out}": out, "{sol}": ctx["sol_file"],
            "{orbit}": ctx["orbit_file_sso"], "{orbit_file}": ctx["orbit_file"]}
    line = []
    for a in args:
        for k, s in subs.items():
            a = a.replace(k, s)
        line.append(a)
    return _cli(*line)


@pytest.mark.parametrize("field, kind, args, call, value, message", OFF_TABLE_CASES,
                         ids=OFF_TABLE_IDS)
def test_flags_and_keywords_off_the_mission_check_through_the_table(
        field, kind, args, call, value, message, off_table, tmp_path):
    assert message.startswith(field + ": ")
    assert sailtraj._sailtraj._field_table()  # the row's field is in the table:
    assert field in {f["name"] for f in sailtraj._sailtraj._field_table()}
    wrong = f'{field}: expected {"an integer" if kind == "integer" else "a number"}, got "x"'
    wrong_value = "x"
    if kind == "choice":  # any word is a string: the wrong type is Python's 3
        allowed = message.split(" is not ", 1)[1]
        wrong = f"{field}: value 3 is not {allowed}"
        wrong_value = 3
    if args is not None:
        out = str(tmp_path / "out")
        status, output = _off_table_cli(args, value, off_table, out)
        assert status == 2, output
        assert f"sailtraj: error: {message}\n" in output, output
        if kind != "choice":
            status, output = _off_table_cli(args, "x", off_table, out)
            assert status == 2, output
            assert f"sailtraj: error: {wrong}\n" in output, output
        assert not list(tmp_path.iterdir()), list(tmp_path.iterdir())  # nothing written
    if call is not None:
        with pytest.raises(ValueError) as e:
            call(off_table, value)
        assert str(e.value) == message
        with pytest.raises(TypeError) as e:
            call(off_table, wrong_value)
        assert str(e.value) == wrong


def test_checks_between_off_table_fields_agree(off_table, tmp_path):
    # A finer mesh must be finer than the one before: the same words from both entries.
    message = "pole_sitter.refine: value 40 must be > the previous mesh's 60 segments"
    with pytest.raises(ValueError) as e:
        sailtraj.pole_sitter(beta0=0.05, refine=[60, 40])
    assert str(e.value) == message
    status, output = _cli("pole-sitter", "--beta0", "0.05", "--refine", "60,40", "--out",
                          str(tmp_path / "ps.json"))
    assert status == 2 and f"sailtraj: error: {message}\n" in output, output
    assert not (tmp_path / "ps.json").exists()


def test_valid_off_table_values_still_work(off_table):
    # The Python sentinels that stay: negative altitudes and a distance of 0 turn the stop off.
    r = sailtraj.propagate(STATE_ARRAY, 0, 0.1, stop_earth_altitude_km=-1,
                           max_earth_distance=0, rtol=1e-10, atol=1e-10)
    assert r["status"] == "reached-final-time"
    assert sailtraj.elements(STATE_ARRAY, t=0.5, phi20_deg=-360)["a_km"] > 0
    rows = off_table["sol"].export(step_days=1)
    assert len(rows["t"]) > 2
    # The choices' words as before: the default written out, and --linear-solver in any case.
    assert len(off_table["sol"].export(frame="eci")["t"]) == len(off_table["sol"].export()["t"])


def test_choice_flags_keep_their_words(tmp_path):
    out = tmp_path / "c.json"
    status, output = _cli("collocate", "--state", STATE, "--t0", "0", "--tf", "0.1", "--segments",
                          "4", "--linear-solver", "SPQR", "--out", str(out))
    assert status == 0 and out.exists(), output


# Issue 36: the ephemeris's epoch (a text the table checks as a string, lib/ephemeris.h reads)
# and the span's end: the same message from `sailtraj ephemeris` (exit 2, nothing written) and
# sailtraj.ephemeris (ValueError).
EPOCH_CASES = [
    ("2027-13-01T00:00:00", 1,
     'ephemeris.epoch: value "2027-13-01T00:00:00" has month 13 outside [1, 12]'),
    ("2027-02-29T00:00:00", 1,
     'ephemeris.epoch: value "2027-02-29T00:00:00" has day 29 outside [1, 28]'),
    ("15/03/2027", 1, 'ephemeris.epoch: value "15/03/2027" is not a UTC date '
     'YYYY-MM-DDThh:mm:ss[.fff] (e.g. 2027-03-15T00:00:00)'),
    ("1959-12-31T00:00:00", 1, 'ephemeris.epoch: value "1959-12-31T00:00:00" is outside the '
     'ephemeris range [1960-01-01T00:00:00, 2100-01-01T00:00:00) UTC'),
    ("2099-12-31T00:00:00", 2, "ephemeris.days: value 2 ends the table at "
     "2100-01-02T00:00:00.000 UTC, outside the ephemeris range [1960-01-01T00:00:00, "
     "2100-01-01T00:00:00) UTC"),
]


@pytest.mark.parametrize("epoch, days, message", EPOCH_CASES, ids=[c[0] for c in EPOCH_CASES])
def test_ephemeris_epoch_and_span_from_both_entries(epoch, days, message, tmp_path):
    out = tmp_path / "e.csv"
    status, output = _cli("ephemeris", "--epoch", epoch, "--days", str(days), "--out", str(out))
    assert status == 2, output
    assert f"sailtraj: error: {message}\n" in output, output
    assert not list(tmp_path.iterdir())
    with pytest.raises(ValueError) as e:
        sailtraj.ephemeris(epoch, days=days)
    assert str(e.value) == message
    with pytest.raises(TypeError) as e:
        sailtraj.ephemeris(2027)
    assert str(e.value) == "ephemeris.epoch: expected a string, got 2027"


def test_ephemeris_returns_arrays():
    np = pytest.importorskip("numpy")
    r = sailtraj.ephemeris("2027-03-15T00:00:00", days=1, step_hours=6)
    assert r["utc"] == ["2027-03-15T00:00:00.000", "2027-03-15T06:00:00.000",
                        "2027-03-15T12:00:00.000", "2027-03-15T18:00:00.000",
                        "2027-03-16T00:00:00.000"]
    assert r["sun_r_km"].shape == (5, 3) and r["moon_v_km_s"].shape == (5, 3)
    assert np.allclose(np.linalg.norm(r["moon_r_km"], axis=1), r["earth_moon_km"], rtol=1e-14)
    assert np.all((r["sun_distance_au"] > 0.99) & (r["sun_distance_au"] < 1.0))
    # The same numbers as the CLI's CSV (printed to the metre and the micrometre per second).
    status, output = _cli("ephemeris", "--epoch", "2027-03-15T00:00:00", "--days", "1")
    assert status == 0, output
    last = output.strip().splitlines()[-1].split(",")
    assert last[0] == r["utc"][-1]
    assert np.allclose([float(v) for v in last[8:11]], r["moon_r_km"][-1], atol=1e-3)
