"""Mission files through Python: the shipped paper mission, round trips, bad fields, and a
mission's grid and options reaching design_transfer."""
import json

import pytest

import sailtraj


def test_the_shipped_default_mission_is_the_default(source_dir):
    m = sailtraj.Mission.load(str(source_dir / "data" / "default-mission.json"))
    assert m.name == "paper" and m.num_guesses == 160 and m.rate_limit
    assert m.to_json() == sailtraj.Mission().to_json()
    assert sailtraj.Mission.from_json(m.to_json()).to_json() == m.to_json()


def test_the_shipped_paper_mission_differs_only_in_the_method(source_dir):
    paper = json.loads(sailtraj.Mission.load(
        str(source_dir / "data" / "paper-mission.json")).to_json())
    default = json.loads(sailtraj.Mission().to_json())
    assert paper["continuation"]["secant_predictor"] is False
    assert paper["solver"]["globalization"] == "line-search"
    assert paper["solver"]["progress_window"] == 0
    assert paper["solver"]["reuse_factorization_ratio"] == 0
    assert paper["solver"]["refinement_tolerance"] == 0
    assert default["solver"]["reuse_factorization_ratio"] == 0.1
    for section, key in (("continuation", "secant_predictor"), ("solver", "globalization"),
                         ("solver", "progress_window"), ("solver", "reuse_factorization_ratio"),
                         ("solver", "refinement_tolerance")):
        del paper[section][key], default[section][key]
    assert paper == default


@pytest.mark.parametrize("text, field", [
    ('{"format": "sailtraj.mission.v1", "parking_orbit": {"inclination": 6}}',
     "parking_orbit.inclination"),
    ('{"format": "sailtraj.mission.v1", "earth_gm": 3}', "earth_gm"),
    ('{"format": "sailtraj.mission.v1", "guess_grid": {"arrival_phases": 0}}',
     "guess_grid.arrival_phases"),
    ('{"format": "sailtraj.mission.v0"}', "format"),
])
def test_bad_missions_raise_value_error_naming_the_field(text, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        sailtraj.Mission.from_json(text)


def test_the_missions_grid_and_options_reach_the_design(sso, tmp_path):
    path = tmp_path / "m.json"
    path.write_text('{"format": "sailtraj.mission.v1", "guess_grid": {"arrival_phases": 10},'
                    ' "path_constraints": {"rate_limit": false}}')
    m = sailtraj.Mission.load(str(path))
    assert m.num_guesses == 40 and not m.rate_limit
    with pytest.raises(ValueError, match=r"guess: value 40 is outside \[0, 39\]"):
        sailtraj.design_transfer(sso, mission=m, guess=40)
    # A path works as well as a Mission; the first step's record shows no rate stage (the
    # mission turned the rate limit off) and the caller stops the design there.
    steps = []
    r = sailtraj.design_transfer(sso, mission=str(path), guess=12,
                                 progress=lambda s: (steps.append(s), False)[1])
    assert r["arrival_phase"] == pytest.approx(0.2) and r["window"] == 1
    assert steps and steps[0]["stage"] != "rate"
    with pytest.raises(ValueError, match="give the target orbit"):
        sailtraj.design_transfer(guess=1)
