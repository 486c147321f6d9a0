"""bench/study_throughput.py --from on batch folders written in the results.jsonl format of
`sailtraj batch`: the counts are the verified stages, the component, outcome and stage sums
are the records' time_s / stage_s summed, 'other' is what the components leave of the design
time, and bad arguments exit non-zero naming the flag. (The timings themselves are measured
in bench/, never judged in a test.)"""
import json
import os
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(os.environ.get("SAILTRAJ_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2])) \
    / "bench" / "study_throughput.py"


def record(i, stage, wall, times, stage_s, **flags):
    r = {"id": i, "stage": stage, "wall_s": wall, "iterations": {"rate": 10 * i, "geo": i},
         "time_s": times, "stage_s": stage_s, "reason": "completed"}
    r.update(flags)
    return r


def write_study(folder, records):
    folder.mkdir(parents=True)
    with open(folder / "results.jsonl", "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True, timeout=120)


def test_sums_counts_and_splits(tmp_path):
    times = {"guess": 0.5, "jacobian": 2.0, "factorization": 3.0, "linear_solve": 1.0,
             "line_search": 0.25, "refine": 0.25, "trim": 0.0, "altitude_check": 0.0,
             "verify": 0.5, "pair": 0.0, "converged_solves": 5.0, "failed_solves": 1.5,
             "design": 7.5}
    records = [
        record(1, "pair", 10.0, times, {"rate": 2.0, "perigee": 4.5}, perigee_verified=True,
               heo_verified=True, sc2_verified=True, transfer_days=52.7),
        record(2, "perigee", 8.0, times, {"rate": 6.5}, perigee_verified=True,
               transfer_days=43.6),
        record(3, "guess", 2.0, dict(times, jacobian=0.0), {"rate": 1.0}),
        # guess 43 repeats guess 3's problem: counted, its iterations (3's) summed once
        record(43, "pair", 0.0, {k: 0.0 for k in times}, {}, same_problem_as=3,
               perigee_verified=True, heo_verified=True, sc2_verified=True, transfer_days=50.0),
    ]
    write_study(tmp_path / "rate", records)
    write_study(tmp_path / "norate", records[:1])
    out = tmp_path / "t.json"
    r = run("--from", f"{tmp_path / 'rate'},{tmp_path / 'norate'}", "--wall", "12,5",
            "--names", "a,b", "--out-json", out, "--out-md", tmp_path / "t.md")
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    rate, norate = doc["studies"]
    assert rate["mode"] == "a (rate)" and norate["mode"] == "b (no-rate)"
    assert rate["counts"] == {"perigee": 3, "heo": 2, "sc2": 2}
    assert rate["repeats"] == 1
    assert rate["quickest_perigee_days"] == 43.6
    assert rate["wall_s"] == 12.0
    assert rate["iterations"] == 66  # 11 + 22 + 33
    comp = rate["by_component_s"]
    assert comp["jacobian"] == 4.0 and comp["factorization"] == 9.0
    # 'other': the design time (wall_s summed, 20 s) less every component
    assert abs(comp["other"] - (20.0 - sum(v for k, v in comp.items() if k != "other"))) < 1e-12
    assert rate["by_outcome_s"] == {"converged_solves": 15.0, "failed_solves": 4.5}
    assert rate["by_continuation_stage_s"] == {"rate": 9.5, "perigee": 4.5}
    assert rate["by_final_stage"]["perigee"] == {"guesses": 1, "wall_s": 8.0}
    assert rate["by_final_stage"]["pair"] == {"guesses": 2, "wall_s": 10.0}
    assert "| a (rate) | 12 | 3 / 2 / 2 | 43.60 | 66 |" in (tmp_path / "t.md").read_text()


def test_bad_arguments_name_the_flag(tmp_path):
    write_study(tmp_path / "rate", [record(1, "guess", 1.0, {}, {})])
    r = run("--from", tmp_path / "rate", "--wall", "1,2")
    assert r.returncode != 0 and "--wall" in r.stderr
    r = run("--modes", "fast", "--sso", "x.json")
    assert r.returncode != 0 and "--modes" in r.stderr
    r = run("--jobs", "0", "--sso", "x.json")
    assert r.returncode != 0 and "--jobs" in r.stderr
    r = run("--modes", "rate")
    assert r.returncode != 0 and "--sso" in r.stderr
