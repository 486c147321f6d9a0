"""sailtraj.optimize on the provided no-rate-limit HEO transfer (tests/data): a shorter transfer
that still verifies, and ValueError for every unusable input."""
import pytest

import sailtraj


@pytest.fixture(scope="module")
def transfer(source_dir):
    return sailtraj.Solution.load(str(source_dir / "tests/data/verify_heo_0125_w1.json"))


@pytest.fixture(scope="module")
def target(source_dir):
    return sailtraj.Orbit.load(str(source_dir / "tests/data/verify_sso_theta0.json"))


@pytest.fixture(scope="module")
def no_rate(tmp_path_factory):
    path = tmp_path_factory.mktemp("mission") / "no-rate.json"
    path.write_text('{"format": "sailtraj.mission.v1", "name": "no-rate",'
                    ' "path_constraints": {"rate_limit": false}}')
    return sailtraj.Mission.load(str(path))


@pytest.fixture(scope="module")
def min_time(transfer, target, no_rate):
    # The continuation alone (max_iterations=0: no NLP), a few seconds.
    return sailtraj.optimize(transfer, target, mission=no_rate, max_iterations=0)


def test_min_time_shortens_the_transfer_and_it_still_verifies(min_time, target, no_rate):
    r = min_time
    assert r["ok"], r["reason"]
    assert r["verified"]
    assert r["days_before"] == pytest.approx(53.6903, abs=1e-3)
    # Measured 51.50 days (D72); the bound leaves room for step-control changes, and a
    # continuation that did nothing would fail it.
    assert r["days_after"] < r["days_before"] - 1.0
    sol = r["solution"]
    assert sol.transfer_days == pytest.approx(r["days_after"], abs=1e-9)
    assert sol.design["optimization"]["objective"] == "min-time"
    assert sol.design["optimization"]["kkt_certified"] is False
    # The provided file has no design block, so the new one holds only the optimisation's
    # record, which describes the new file.
    assert set(sol.design) == {"optimization"}
    assert sol.design["optimization"]["days_after"] == pytest.approx(r["days_after"], abs=1e-9)
    assert sol.design["optimization"]["apogee_altitude_after_km"] == pytest.approx(
        r["apogee_altitude_after_km"], rel=1e-12)
    # The file re-propagates as the design's files do.
    report = sailtraj.verify(sol, target, mission=no_rate)
    assert report["passed"]
    assert report["max_mismatch_du"] < 1e-9


def test_unusable_inputs_raise_value_error(transfer, target, no_rate):
    with pytest.raises(ValueError, match='optimize.objective: value "fastest" is not one of'):
        sailtraj.optimize(transfer, target, objective="fastest", mission=no_rate)
    with pytest.raises(ValueError, match='hessian: value "bfgs" is not one of'):
        sailtraj.optimize(transfer, target, hessian="bfgs", mission=no_rate)
    with pytest.raises(ValueError, match="max_iterations: value -1"):
        sailtraj.optimize(transfer, target, max_iterations=-1, mission=no_rate)
    # The paper's rate limit: the provided transfer (276 deg/day) is not feasible for it.
    with pytest.raises(ValueError, match="not feasible.*rotation_rate"):
        sailtraj.optimize(transfer, target)


def test_the_pair_departs_at_one_epoch_no_later_than_either_alone(transfer, target, no_rate,
                                                                   min_time):
    pair = sailtraj.design_pair(target, transfer, mission=no_rate)
    assert pair["converged"], pair["reason"]
    sc2 = pair["solution"]
    r = sailtraj.optimize_pair(transfer, sc2, target, mission=no_rate, max_iterations=0)
    assert r["ok"], r["reason"]
    s1, s2 = r["sc1"], r["sc2"]
    assert s1["verified"] and s2["verified"]
    # One launch: the same departure epoch (the arrivals are fixed, so both transfers are
    # shortened by the same time, the departure's shift).
    t1 = s1["solution"].phases[0]["t"][0]
    t2 = s2["solution"].phases[0]["t"][0]
    assert t1 == pytest.approx(t2, abs=1e-9)
    shift = r["departure_shift_days"]
    assert s1["days_before"] - s1["days_after"] == pytest.approx(shift, abs=1e-9)
    assert s2["days_before"] - s2["days_after"] == pytest.approx(shift, abs=1e-9)
    assert shift > 0.1
    # Spacecraft 1 alone is what `optimize` gives for it (the same computation, another entry).
    assert r["sc1_alone_days"] == pytest.approx(min_time["days_after"], abs=1e-9)
    shift1 = min_time["days_before"] - min_time["days_after"]
    assert r["sc1_alone_shift_days"] == pytest.approx(shift1, abs=1e-9)
    # The pair's departure is feasible for both, so it is no later than either optimum alone;
    # with one bounded run it is the earlier of the two.
    shift2 = r["sc2_alone_shift_days"]
    assert s2["days_before"] - r["sc2_alone_days"] == pytest.approx(shift2, abs=1e-9)
    assert shift <= min(shift1, shift2) + 1e-9
    assert shift == pytest.approx(min(shift1, shift2), abs=1e-9) or r["bounded_runs"] > 1
    pair_record = s2["solution"].design["optimization"]["pair"]
    assert pair_record["role"] == "spacecraft 2"
    assert pair_record["departure_shift_days"] == pytest.approx(shift, abs=1e-12)


def test_pair_inputs_raise_value_error(transfer, target, no_rate):
    with pytest.raises(ValueError, match='hessian: value "bfgs" is not one of'):
        sailtraj.optimize_pair(transfer, transfer, target, hessian="bfgs", mission=no_rate)
    with pytest.raises(TypeError, match="sc2_time_offset: expected a number"):
        sailtraj.optimize_pair(transfer, transfer, target, mission=no_rate,
                               sc2_time_offset="half")
    with pytest.raises(ValueError, match=r"optimize.max_meshes: value 101 is outside \[1, 100\]"):
        sailtraj.optimize_pair(transfer, transfer, target, mission=no_rate, max_meshes=101)


def test_without_a_verified_optimum_the_verified_start_is_partial(transfer, target, no_rate):
    """The NLP's contract (D130): ok with a verified optimum, or not ok with partial True and
    the best verified point as the solution. 30 IPOPT iterations per trust box (the optimum
    needs 67 in one box, D133) do not certify an optimum of this transfer, so the partial
    branch runs (and its solution is checked)."""
    r = sailtraj.optimize(transfer, target, mission=no_rate, max_iterations=30)
    assert r["partial"] == (not r["ok"])
    if not r["ok"]:
        assert "no verified optimum" in r["reason"]
        # Every trust box's solve stopped at 30 iterations (the radius halved after each).
        assert r["meshes"] and r["meshes"][0]["iterations"] >= 30
    sol = r["solution"]
    assert sol is not None
    assert sol.design.get("partial", False) == r["partial"]
    assert sol.transfer_days < r["days_before"] - 1.0
    report = sailtraj.verify(sol, target, mission=no_rate)
    assert report["passed"]
