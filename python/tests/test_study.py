"""sailtraj.study on a real Dask LocalCluster of two worker processes: a worker killed during a
sweep (its task runs again elsewhere, every task recorded exactly once, every counted solution
passing verify), a task that kills its worker three times (recorded as failed), a time limit,
an interrupted command-line study resumed on an existing scheduler, and bad studies rejected
before anything runs."""
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import sailtraj
from sailtraj import study as st

# Six designs of the paper's mission that take 3-10 s each here: guess 52 reaches the pair
# stage with and without the rate limit, 12 fails at the perigee stage, 53 at the GEO stage.
GUESSES = "12,52,53"
SWEEP = {"path_constraints.rate_limit": [True, False]}


def stage_rank(stage):
    return st.STAGES.index(stage) if stage in st.STAGES else -1


def assert_recorded_once_and_verified(folder, study, orbit):
    """Every task of `study` has exactly one record in folder/results.jsonl, and every
    solution a counted record names passes verify against its point's mission."""
    records = st.read_records(folder / "results.jsonl")
    keys = [r["task"] for r in records]
    assert sorted(keys) == sorted(t.key for t in study.tasks)
    assert len(set(keys)) == len(keys)
    missions = {st.point_label(p): m for p, m in zip(study.points, study.missions)}
    counted = 0
    for r in records:
        m = missions[st.point_label(r["sweep"])]
        k = stage_rank(r["stage"])
        checks = [("perigee_solution", dict(expect_heo=False), 3),
                  ("heo_solution", {}, 4),
                  ("sc2_solution", dict(target_time_offset=0.5 * orbit.period), 5)]
        for field, kwargs, rank in checks:
            if k >= rank:
                s = sailtraj.Solution.load(str(folder / r[field]))
                report = sailtraj.verify(s, orbit, mission=m, **kwargs)
                assert report["passed"], (r["task"], field, report)
                counted += 1
    return records, counted


def kill_a_worker_mid_task(client, killed, stop):
    """Kills (SIGKILL) the process of the first worker seen running a task for 1.5 s."""
    first_seen = {}
    while not stop.is_set():
        now = time.monotonic()
        for addr, keys in client.processing().items():
            for key in keys:
                if not str(key).startswith(("run_task", "run_problem_task")):
                    continue
                if now - first_seen.setdefault((addr, key), now) > 1.5:
                    pid = client.run(os.getpid, workers=[addr])[addr]
                    os.kill(pid, signal.SIGKILL)
                    killed.update(address=addr, key=key, pid=pid, at=now)
                    return
        time.sleep(0.1)


def test_a_worker_killed_mid_task_loses_nothing_and_duplicates_nothing(client, tmp_path, sso):
    study = st.make_study(guesses=GUESSES, sweep=SWEEP)
    assert len(study.tasks) == 6
    killed, stop = {}, threading.Event()
    killer = threading.Thread(target=kill_a_worker_mid_task, args=(client, killed, stop))
    killer.start()
    lines = []
    try:
        summary = st.run(study, tmp_path, client=client, progress=False, log=lines.append)
    finally:
        stop.set()
        killer.join()
    assert killed, "no worker was killed during the study"
    # The killed worker's task ran again on another (or the restarted) worker: no record says
    # failed, each task is recorded once, and the study's counts are the designs' own.
    records, counted = assert_recorded_once_and_verified(tmp_path, study, sso)
    assert all(r["stage"] not in st.NOT_DESIGNED for r in records), records
    by_task = {r["task"]: r for r in records}
    for rate in ("true", "false"):
        assert by_task[f"path_constraints.rate_limit={rate}/guess=52"]["stage"] == "pair"
        assert stage_rank(by_task[f"path_constraints.rate_limit={rate}/guess=53"]["stage"]) < 3
    assert counted == 6  # guess 52's perigee, HEO and spacecraft-2 files, twice
    assert summary["total"]["pair"] == 2 and summary["duplicates"] == 0
    assert summary["target_orbits"] == 1  # the two points share the paper's orbit
    assert summary["points"]["path_constraints.rate_limit=true"]["heo"] == 1
    # The killed job's records say so: run twice, the lost run on the killed worker.
    retried = [r for r in records if r["attempts"] == 2]
    assert retried and all(r["attempts"] == 1 and r["retries"] == [] for r in records
                           if r not in retried), records
    for r in retried:
        (retry,) = r["retries"]
        assert retry["reason"] == "worker died while running"
        assert (retry["worker"], retry["pid"]) == (killed["address"], killed["pid"])
    # The nanny restarted the killed worker.
    client.wait_for_workers(2, timeout=180)
    assert killed["address"] not in client.scheduler_info()["workers"]


def crash_on_guess_53(orbit, mission, guess, *args):
    """A task function that kills its worker process whenever it runs guess 53."""
    if guess == 53:
        os._exit(17)
    return st.run_task(orbit, mission, guess, *args)


def test_a_task_that_kills_its_worker_three_times_is_recorded_as_failed(client, tmp_path):
    study = st.make_study(guesses=[53])
    st.run(study, tmp_path, client=client, progress=False, task=crash_on_guess_53,
           log=lambda line: None)
    (rec,) = st.read_records(tmp_path / "results.jsonl")
    assert rec["task"] == "guess=53" and rec["stage"] == "failed"
    assert "died 3 times" in rec["reason"] and "KilledWorker" in rec["reason"]
    assert rec["attempts"] == 3 and len(rec["retries"]) == 3
    assert {r["reason"] for r in rec["retries"]} == {"worker died while running"}
    assert len({r["worker"] for r in rec["retries"]}) == 3  # three worker processes
    client.wait_for_workers(2, timeout=180)


def test_a_task_past_its_time_limit_is_recorded_as_a_timeout(client, tmp_path, source_dir):
    # The paper's method (data/paper-mission.json): the default designs guess 52's HEO-stage
    # transfer in about 0.7 s, the paper's continuation in about 2 s.
    study = st.make_study(mission=str(source_dir / "data" / "paper-mission.json"), guesses=[52],
                          time_limit_s=1.0)
    st.run(study, tmp_path, client=client, progress=False, log=lambda line: None)
    (rec,) = st.read_records(tmp_path / "results.jsonl")
    assert rec["stage"] == "timeout", rec
    assert rec["reason"].startswith("time limit of 1 s reached")
    # Unhindered the design takes about 3 s to spacecraft 2: stopped after 1 s it has not
    # reached the HEO, and no pair was attempted.
    assert rec["stage_reached"] in ("none", "guess", "geo", "perigee"), rec
    assert "heo_solution" not in rec and "pair_reason" not in rec


def test_an_interrupted_study_resumes_on_an_existing_scheduler(cluster, tmp_path, sso):
    out = tmp_path / "study"
    cmd = [sys.executable, "-m", "sailtraj.study", "--guesses", GUESSES,
           "--set", "path_constraints.rate_limit=true,false", "--out", str(out)]
    first = subprocess.Popen(cmd + ["--workers", "2", "--quiet"], start_new_session=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    results = out / "results.jsonl"
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and first.poll() is None:
        if results.exists() and results.read_bytes().count(b"\n") >= 2:
            break
        time.sleep(0.2)
    assert first.poll() is None, first.stderr.read().decode()
    os.killpg(first.pid, signal.SIGKILL)  # the client and its cluster's processes
    first.wait()
    first.stderr.close()
    before = st.read_records(results)
    assert 2 <= len(before) < 6
    with open(results, "ab") as f:  # as if the disk had filled mid-line
        f.write(b'{"task": "path_constraints.rate_limit=true/gue')
    # Without --resume the folder is not overwritten.
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert again.returncode == 2 and "--resume" in again.stderr
    r = subprocess.run(cmd + ["--resume", "--scheduler", cluster.scheduler_address],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"{len(before)} already recorded" in r.stderr
    assert "dropping a torn last line" in r.stderr
    study = st.make_study(guesses=GUESSES, sweep=SWEEP)
    records, counted = assert_recorded_once_and_verified(out, study, sso)
    assert records[:len(before)] == before  # the first run's records kept as they were
    assert counted == 6
    assert "path_constraints.rate_limit=true" in r.stdout and "52." in r.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["records"] == 6 and summary["total"]["pair"] == 2
    assert summary["target_orbits"] == 1


def test_the_guesses_of_one_problem_run_as_one_job_recorded_as_the_batch_does(client, tmp_path,
                                                                          sso):
    # Guesses 4, 44 and 84 (arrival phase 0.1, windows 0-2) pose one problem, which fails in
    # the GEO stage in about 0.2 s; 5 is another phase.
    study = st.make_study(guesses=[4, 44, 84, 5], pair=False)
    lines = []
    st.run(study, tmp_path, client=client, progress=False, log=lines.append)
    recs = {r["id"]: r for r in st.read_records(tmp_path / "results.jsonl")}
    assert sorted(recs) == [4, 5, 44, 84]
    assert "same_problem_as" not in recs[4] and "same_problem_as" not in recs[5]
    scratch = sailtraj.run_guess_task(sso, sailtraj.Mission(), 44, pair=False)["record"]
    assert "same_problem_as" not in scratch and scratch["time_s"]["design"] > 0

    def without_times(r):
        return {k: v for k, v in r.items()
                if k not in ("time_s", "stage_s", "wall_s", "same_problem_as", "task", "id",
                             "sweep", "attempts", "retries")}
    for g in (4, 5, 44, 84):
        assert recs[g]["attempts"] == 1 and recs[g]["retries"] == [], recs[g]
    for g in (44, 84):
        assert recs[g]["same_problem_as"] == 4, recs[g]
        assert recs[g]["window"] == g // 40
        assert recs[g]["time_s"]["design"] == 0.0
        assert recs[g]["iterations"] == recs[4]["iterations"]
    assert without_times(recs[44]) == without_times(scratch)
    assert any("(the problem of guess 4)" in line for line in lines), lines


def test_a_worker_started_with_dasks_malloc_setting_keeps_large_blocks_on_the_heap():
    # Dask's nanny sets MALLOC_TRIM_THRESHOLD_=65536, which also fixes glibc's mmap threshold
    # at 128 KiB (D99); the study's tasks undo that in such a process, and only there.
    code = "from sailtraj import _sailtraj; print(_sailtraj._keep_large_blocks_on_the_heap())"
    env = dict(os.environ)
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    plain = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, timeout=60)
    assert plain.returncode == 0 and plain.stdout.strip() == "False", plain.stderr
    env["MALLOC_TRIM_THRESHOLD_"] = "65536"
    dask = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=60)
    assert dask.returncode == 0 and dask.stdout.strip() == "True", dask.stderr


def test_each_distinct_target_orbit_is_made_once(client, tmp_path):
    # Two a0 values x two rate bounds: two orbits for four points (the tasks stop at a 1 s
    # time limit; only the orbits they were given matter here).
    study = st.make_study(guesses=[93], pair=False, time_limit_s=1.0,
                          sweep={"a0": [0.09, 0.1],
                                 "path_constraints.max_rotation_rate_deg_per_day": [20, 25]})
    summary = st.run(study, tmp_path, client=client, progress=False, log=lambda line: None)
    assert summary["records"] == 4 and summary["target_orbits"] == 2
    assert set(summary["by_value"]["a0"]) == {"0.09", "0.1"}
    recs = st.read_records(tmp_path / "results.jsonl")
    assert {(r["a0"], r["path_constraints.max_rotation_rate_deg_per_day"]) for r in recs} == {
        (0.09, 20), (0.09, 25), (0.1, 20), (0.1, 25)}


@pytest.mark.parametrize("kwargs,text", [
    (dict(sweep={"a0_max": [0.1]}), "a0_max"),
    (dict(sweep={"a0": []}), "'a0' has no values"),
    (dict(sweep={"a0": ["fast"]}), "a0"),
    (dict(sweep={"path_constraints.rate_limit": [1]}), "path_constraints.rate_limit"),
    (dict(sweep={"parking_orbit.inclination_deg": [6, 200]}), "inclination_deg"),
    (dict(sweep={"a0": 0.1}), "not a list"),
    (dict(guesses="0-170"), "guess 160 is outside"),
    (dict(guesses="9-3"), "is empty"),
    (dict(guesses=[]), "selects no guess"),
    (dict(time_limit_s=-1), "time_limit_s"),
    (dict(mission="/nonexistent/m.json"), "cannot read"),
])
def test_a_bad_study_raises_value_error_naming_the_field(kwargs, text):
    with pytest.raises(ValueError, match=None) as e:
        st.make_study(**kwargs)
    assert text in str(e.value)


def test_a_bad_study_on_the_command_line_exits_2_and_writes_nothing(tmp_path):
    out = tmp_path / "never"
    for args, text in [(["--set", "path_constraints.rate_limt=true,false"], "rate_limt"),
                       (["--set", "a0="], "'a0' has no values"),
                       (["--guesses", "0-999"], "guesses"),
                       (["--workers", "0"], "--workers")]:
        r = subprocess.run([sys.executable, "-m", "sailtraj.study", *args, "--out", str(out)],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2, (args, r.stderr)
        assert text in r.stderr, (args, r.stderr)
        assert not out.exists()


def test_resume_refuses_a_different_study(tmp_path):
    study = st.make_study(guesses=[93], pair=False)
    (tmp_path / "study.json").write_text(json.dumps(study.spec))
    other = st.make_study(guesses=[93], pair=False, sweep={"a0": [0.09]})
    with pytest.raises(ValueError, match="field 'sweep' differs"):
        st.run(other, tmp_path, resume=True, progress=False)


def test_missions_orbits_and_solutions_pickle_through_their_json(sso, source_dir):
    import pickle
    m = sailtraj.Mission.from_json('{"format": "sailtraj.mission.v1", "a0": 0.09}')
    assert pickle.loads(pickle.dumps(m)).to_json() == m.to_json()
    o = pickle.loads(pickle.dumps(sso))
    assert (o.x == sso.x).all() and o.period == sso.period
    s = sailtraj.Solution.load(str(source_dir / "tests" / "data" / "verify_heo_0125_w1.json"))
    assert pickle.loads(pickle.dumps(s)).to_json() == s.to_json()


def test_a_task_is_the_batch_record_of_its_guess(sso):
    # Guess 93 fails at the rate stage in under a second (the rate bound stops at 83 deg/day).
    r = sailtraj.run_guess_task(sso, sailtraj.Mission(), 93, pair=False, file_prefix="p/")
    rec = r["record"]
    assert rec["stage"] == "guess" and r["files"] == []
    assert rec["arrival_phase"] == pytest.approx(13 / 40) and rec["window"] == 2
    assert "failed at rate stage" in r["outcome"]
    assert set(rec["time_s"]) >= {"guess", "jacobian", "design", "verify"}
    with pytest.raises(ValueError, match="160"):
        sailtraj.run_guess_task(sso, sailtraj.Mission(), 160)
