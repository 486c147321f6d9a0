"""The Python surface (sailtraj/api.py): signatures, docstring examples, __version__ and
the Mission helpers."""
import doctest
import inspect
import json
import re
import time

import pytest

import sailtraj
import sailtraj.api
from sailtraj import _sailtraj

ENTRY_POINTS = ["design_transfer", "design_pair", "verify", "optimize", "sso", "losl_map",
                "mass_budget", "pole_sitter", "dgeo_steady", "dgeo_budget", "dgeo_transfer",
                "pole_sitter_transfer"]


# Every docstring example of the package's modules runs (examples that take longer than
# 2 s are marked +SKIP with the reason beside the directive), each within 2 s.
@pytest.mark.parametrize("module", [sailtraj, sailtraj.api], ids=lambda m: m.__name__)
def test_docstring_examples(module):
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    tests = finder.find(module, module.__name__,
                        extraglobs={"sailtraj": sailtraj, "json": json})
    assert sum(len(t.examples) for t in tests) > 0
    for t in tests:
        start = time.perf_counter()
        runner.run(t)
        assert time.perf_counter() - start < 2 * max(1, len(t.examples)), t.name
    assert runner.failures == 0


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_signature_and_docstring(name):
    f = getattr(sailtraj, name)
    assert f is getattr(sailtraj.api, name)
    sig = inspect.signature(f)
    assert len(sig.parameters) > 0
    doc = inspect.getdoc(f)
    assert "Parameters\n----------" in doc and "Returns\n-------" in doc
    for p in sig.parameters.values():
        if p.kind is not p.VAR_KEYWORD:
            assert re.search(rf"\b{p.name}\b", doc), (name, p.name)


def _binding_parameters(name):
    """name -> default text of the compiled function's own parameters (its first line)."""
    line = getattr(_sailtraj, name).__doc__.splitlines()[0]
    params = {}
    for part in line[line.index("(") + 1:line.rindex(") ->")].split(", "):
        if part in ("*", "**kwargs"):
            continue
        key = part.split(":")[0]
        params[key] = part.split(" = ")[1] if " = " in part else None
    return params


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_binding_parameters_kept(name):
    # The compiled function's explicit parameters, with their defaults.
    sig = inspect.signature(getattr(sailtraj, name))
    for key, default in _binding_parameters(name).items():
        assert key in sig.parameters, (name, key)
        d = sig.parameters[key].default
        if default is None:
            assert d is inspect.Parameter.empty, (name, key)
        elif default == "[]":
            assert d == (), (name, key)
        else:
            assert repr(d) == default, (name, key, d, default)


def _known_options(call):
    with pytest.raises(ValueError, match="unknown option") as e:
        call()
    return set(re.search(r"\(known: (.*)\)", str(e.value)).group(1).split(", "))


def test_keyword_options_match_the_cpp(sso):
    # The keyword options each wrapper names are exactly those the C++ accepts (its
    # "unknown option ... (known: ...)" message lists them).
    cases = {
        "design_transfer": lambda: sailtraj.design_transfer(sso, guess=0, no_such_option=1),
        "sso": lambda: sailtraj.sso(no_such_option=1),
        "losl_map": lambda: sailtraj.losl_map(sso, no_such_option=1),
        "dgeo_steady": lambda: _sailtraj.dgeo_steady(no_such_option=1),
        "dgeo_budget": lambda: _sailtraj.dgeo_budget(no_such_option=1),
        "dgeo_transfer": lambda: _sailtraj.dgeo_transfer(no_such_option=1),
        "pole_sitter_transfer": lambda: _sailtraj.pole_sitter_transfer(no_such_option=1),
    }
    for name, call in cases.items():
        sig = inspect.signature(getattr(sailtraj, name))
        named = {p.name for p in sig.parameters.values() if p.default is sailtraj.DEFAULT}
        assert named == _known_options(call), name
    # design_pair: the transfer options plus turn_nodes and departure_steps.
    pair = {p.name for p in inspect.signature(sailtraj.design_pair).parameters.values()
            if p.default is sailtraj.DEFAULT}
    transfer = {p.name for p in inspect.signature(sailtraj.design_transfer).parameters.values()
                if p.default is sailtraj.DEFAULT}
    assert pair == transfer | {"turn_nodes", "departure_steps"}


def test_same_errors_as_the_binding(sso):
    for call in (lambda f: f(sso, guess=52, perigee_altitude_km=-300),
                 lambda f: f(sso, guess=52, perigee_altitude_kms=250),
                 lambda f: f(sso, guess=52, rate_limit=1),
                 lambda f: f(sso, guess=999),
                 lambda f: f(sso)):
        errors = []
        for f in (sailtraj.design_transfer, _sailtraj.design_transfer):
            with pytest.raises(Exception) as e:
                call(f)
            errors.append((type(e.value), str(e.value)))
        assert errors[0] == errors[1]
    for kw in (dict(pitch_deg=100), dict(samples="x"), dict(a_0=1)):
        errors = []
        for f in (sailtraj.sso, _sailtraj.sso):
            with pytest.raises(Exception) as e:
                f(**kw)
            errors.append((type(e.value), str(e.value)))
        assert errors[0] == errors[1]


def test_same_results_as_the_binding():
    assert sailtraj.mass_budget(0.2, 900.0) == _sailtraj.mass_budget(0.2, 900.0)
    a = sailtraj.sso(samples=200, a0=0.05)
    b = _sailtraj.sso(samples=200, a0=0.05)
    assert a.period == b.period
    ma = sailtraj.losl_map(a, samples=10, max_days=50)
    mb = _sailtraj.losl_map(b, samples=10, max_days=50)
    assert ma["quickest_days"] == mb["quickest_days"]
    assert (ma["stop_days"] == mb["stop_days"]).all()


def test_version_matches_cmake(source_dir):
    text = (source_dir / "CMakeLists.txt").read_text()
    m = re.search(r"project\(\s*sailtraj\s+VERSION\s+([0-9.]+)", text)
    assert m and sailtraj.__version__ == m.group(1)


def test_mission_keywords_and_paths():
    m = sailtraj.mission(name="t", perigee_altitude_km=300,
                         **{"solver.max_iterations": 50, "guess_grid.windows_pi": [3, 4]})
    d = json.loads(m.to_json())
    assert m.name == "t"
    assert d["parking_orbit"]["perigee_altitude_km"] == 300
    assert d["solver"]["max_iterations"] == 50
    assert m.num_guesses == 80
    assert sailtraj.mission().to_json() == sailtraj.Mission().to_json()
    # Every keyword of the field table lands on its path.
    for f in _sailtraj._field_table():
        if f["in_mission"] and f["keyword"] != "a0":
            assert sailtraj.api._path_of(f["keyword"]) == f["name"]


def test_mission_keyword_constructor():
    # Mission(**fields) is sailtraj.mission(**fields): the same reader, the same errors.
    m = sailtraj.Mission(name="k", perigee_altitude_km=300, **{"solver.max_iterations": 50})
    assert m.to_json() == sailtraj.mission(name="k", perigee_altitude_km=300,
                                           **{"solver.max_iterations": 50}).to_json()
    assert json.loads(m.to_json())["parking_orbit"]["perigee_altitude_km"] == 300
    assert sailtraj.Mission().to_json() == sailtraj.mission().to_json()
    with pytest.raises(ValueError, match=r"parking_orbit\.inclination_deg: value 200"):
        sailtraj.Mission(inclination_deg=200)
    with pytest.raises(ValueError, match=r"parking_orbit\.perigee_altitude_km"):
        sailtraj.Mission(perigee_altitude_km=-100)  # a perigee inside the Earth


def test_mission_a0_moves_the_generated_orbit():
    d = json.loads(sailtraj.mission(a0=0.2).to_json())
    assert d["a0"] == 0.2 and d["target_orbit"]["sso"]["a0"] == 0.2
    d = json.loads(sailtraj.Mission().replace(a0=0.2).to_json())
    assert d["a0"] == 0.2 and d["target_orbit"]["sso"]["a0"] == 0.2


def test_mission_replace():
    base = sailtraj.mission(name="base", min_earth_altitude_km=5000)
    m = base.replace(rate_limit=False)
    assert m.rate_limit is False and base.rate_limit is True
    d = json.loads(m.to_json())
    assert d["path_constraints"]["min_earth_altitude_km"] == 5000 and m.name == "base"
    assert base.replace().to_json() == base.to_json()


def test_mission_errors_come_from_the_reader():
    with pytest.raises(ValueError, match=r"parking_orbit\.inclination_deg: value 200 is "
                                         r"outside \[0, 180\] deg"):
        sailtraj.mission(inclination_deg=200)
    with pytest.raises(ValueError, match="no_such_field: unknown field"):
        sailtraj.mission(no_such_field=1)
    with pytest.raises(ValueError, match="solver.max_iterations"):
        sailtraj.Mission().replace(max_iterations="many")


def test_solution_properties_documented():
    for name in ("phases", "departure", "transfer_days"):
        doc = getattr(sailtraj.Solution, name).__doc__
        assert doc and "[" in doc, name


def test_help_page():
    doc = sailtraj.__doc__
    for part in ("Units", "Example", "Where next", "1 DU = 384,400 km"):
        assert part in doc
