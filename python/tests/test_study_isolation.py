"""A worker death is charged only to the task it ran: on a real LocalCluster of two worker
processes, the same worker (the nanny's slot 0) is killed with SIGKILL three times, each time
while it runs a different task; no task is recorded failed, every record equals an undisturbed
run's (timing keys aside), and attempts / retries name exactly the runs that were killed. On a
scheduler that gives up at the first death, a job failed while it only waited is sent again
and not charged. The accounting rule itself (dask_runner._charged) is checked without a
cluster."""
import functools
import os
import pathlib
import signal
import threading
import time

import pytest

from sailtraj import study as st
from sailtraj.study import dask_runner

# Fast designs of the paper's mission (1-2 s each on the loaded shared 2-core machine,
# all ending before the perigee stage); each is its own job through the task= hook.
GUESSES = [3, 4, 44, 124]
TIMING = {"time_s", "stage_s", "wall_s"}
KILLS = 3
SLOT = 0  # the worker killed: the nanny of this name restarts it each time
HOLD_S = {0: 1.6, 1: 12.0}  # slot 1 holds its first task while slot 0 runs the other three
KILL_AFTER_S = 0.8  # into a run's hold: surely running, surely not done


def held_task(orbit, mission, guess, *args, marks, holds=HOLD_S):
    """run_task after a hold (by worker name), leaving a mark 'GUESS-PID-NS' when it starts:
    the killer's view of which task each worker process runs."""
    from distributed import get_worker
    (pathlib.Path(marks) / f"{guess}-{os.getpid()}-{time.time_ns()}").touch()
    time.sleep(holds[get_worker().name])
    return st.run_task(orbit, mission, guess, *args)


def slot_worker(client, slot):
    for address, info in client.scheduler_info()["workers"].items():
        if info.get("name") == slot:
            return address
    return None


def kill_slot_while_running(client, marks, killed, stop):
    """Kills (SIGKILL) the process of worker `SLOT` KILLS times, each time KILL_AFTER_S into
    a run of a task it has not killed before; waits for the nanny's new process in between."""
    while len(killed) < KILLS and not stop.is_set():
        address = slot_worker(client, SLOT)
        if address is None or address in {k["worker"] for k in killed}:
            time.sleep(0.1)
            continue
        pid = client.run(os.getpid, workers=[address])[address]
        while not stop.is_set():
            runs = []
            for p in pathlib.Path(marks).iterdir():
                guess, run_pid, ns = map(int, p.name.split("-"))
                if run_pid == pid:
                    runs.append((ns, guess))
            if runs:
                ns, guess = max(runs)
                age = time.time() - ns / 1e9
                done = {k["guess"] for k in killed}
                if guess not in done and KILL_AFTER_S <= age < HOLD_S[SLOT] - 0.3:
                    held = client.processing([address]).get(address, ())
                    os.kill(pid, signal.SIGKILL)
                    killed.append({"guess": guess, "worker": address, "pid": pid, "age": age,
                                   "held": len(held)})
                    break
            time.sleep(0.02)


def test_three_deaths_of_one_worker_charge_only_the_tasks_it_ran(client, tmp_path):
    marks = tmp_path / "marks"
    marks.mkdir()
    study = st.make_study(guesses=GUESSES)
    killed, stop, lines = [], threading.Event(), []
    killer = threading.Thread(target=kill_slot_while_running,
                              args=(client, str(marks), killed, stop))
    t0 = time.monotonic()
    killer.start()
    try:
        st.run(study, tmp_path / "killed", client=client, progress=False, log=lines.append,
               task=functools.partial(held_task, marks=str(marks)))
    finally:
        stop.set()
        killer.join()
    disturbed_s = time.monotonic() - t0
    client.wait_for_workers(2, timeout=180)
    st.run(study, tmp_path / "calm", client=client, progress=False, log=lambda line: None,
           task=st.run_task)
    got = {r["task"]: r for r in st.read_records(tmp_path / "killed" / "results.jsonl")}
    calm = {r["task"]: r for r in st.read_records(tmp_path / "calm" / "results.jsonl")}
    stages = sorted(r.get("stage") for r in got.values())
    print(f"\nkills: {killed}\nstages: {stages}\nattempts: "
          f"{ {r['id']: r.get('attempts') for r in got.values()} }\n"
          f"disturbed run {disturbed_s:.1f} s\n" + "\n".join(lines))
    assert len(killed) == KILLS and len({k["guess"] for k in killed}) == KILLS, killed
    # One job per worker thread in flight: each killed worker held only the task it ran (in
    # 2022.12 the scheduler does not queue a group of at most 2 x threads tasks, and gave all
    # four to one worker).
    assert [k["held"] for k in killed] == [1] * KILLS, killed
    # No task is failed: each died at most once while it ran.
    assert [r["task"] for r in got.values() if r["stage"] in st.NOT_DESIGNED] == [], stages
    assert sorted(got) == sorted(calm) == sorted(t.key for t in study.tasks)

    def design(r):
        return {k: v for k, v in r.items() if k not in TIMING | {"attempts", "retries"}}
    for key, r in got.items():
        assert design(r) == design(calm[key]), key
        assert calm[key]["attempts"] == 1 and calm[key]["retries"] == []
    # attempts / retries: the killed runs, and only those.
    by_guess = {k["guess"]: k for k in killed}
    for r in got.values():
        k = by_guess.get(r["id"])
        if k is None:
            assert r["attempts"] == 1 and r["retries"] == [], r
            continue
        assert r["attempts"] == 2, r
        (retry,) = r["retries"]
        assert retry["reason"] == "worker died while running"
        assert retry["worker"] == k["worker"] and retry["pid"] == k["pid"]
        assert KILL_AFTER_S - 0.3 < retry["after_s"] < HOLD_S[SLOT] + 1.0, retry


def test_a_job_the_scheduler_gives_up_on_while_it_waited_is_sent_again(tmp_path):
    # A scheduler that fails a task at its first worker death (allowed-failures 0). The worker
    # running guess 3 is killed: the scheduler fails it, the client sends it again (one death
    # while it ran), and it waits on the other worker behind guess 4 (the first is not back
    # yet). That one is killed: the scheduler fails both; guess 3 had only waited there, so
    # its count stays 1; guess 4's becomes 1. Both run a second time and end as designed.
    from distributed import Client, LocalCluster
    marks = tmp_path / "marks"
    marks.mkdir()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None, scheduler_kwargs={"allowed_failures": 0})
    lines = []
    try:
        with Client(cluster) as client:
            client.wait_for_workers(2, timeout=180)
            pids = client.run(os.getpid)
            killed = []

            def killer():
                while not any(p.name.startswith("3-") for p in marks.iterdir()):
                    time.sleep(0.02)
                pid = int(next(p for p in marks.iterdir() if p.name.startswith("3-")).name
                          .split("-")[1])
                first = next(a for a, p in pids.items() if p == pid)
                other = next(a for a in pids if a != first)
                os.kill(pid, signal.SIGKILL)
                killed.append((first, pid))
                # guess 3 sent again, and waiting on the other worker behind guess 4
                while len(client.processing().get(other, ())) < 2:
                    time.sleep(0.02)
                os.kill(pids[other], signal.SIGKILL)
                killed.append((other, pids[other]))
            thread = threading.Thread(target=killer)
            thread.start()
            st.run(st.make_study(guesses=[3, 4]), tmp_path / "out", client=client,
                   progress=False, log=lines.append,
                   task=functools.partial(held_task, marks=str(marks), holds={0: 3.0, 1: 6.0}))
            thread.join()
    finally:
        cluster.close()
    recs = {r["id"]: r for r in st.read_records(tmp_path / "out" / "results.jsonl")}
    print("\n".join(lines))
    assert {g: r["stage"] for g, r in recs.items()} == {3: "guess", 4: "guess"}, recs
    for guess, (address, pid) in zip((3, 4), killed):
        assert recs[guess]["attempts"] == 2, recs[guess]
        assert [(r["worker"], r["pid"]) for r in recs[guess]["retries"]] == [(address, pid)]
    assert sum("the scheduler gave up" in line for line in lines) >= 3, lines


class _J:
    def __init__(self, started=()):
        self.started = {s: (1, 0.0) for s in started}


def test_a_death_is_charged_to_the_jobs_that_ran_on_that_worker():
    running, waiting = _J([("a", "w1")]), _J()
    elsewhere = _J([("c", "w2")])
    jobs = {"a": running, "b": waiting, "c": elsewhere}
    # w1 ran a and held b waiting: a is charged, b is not.
    assert dask_runner._charged("w1", ["a", "b"], jobs) == [("a", running)]
    # c started on w2, not w1: a w1 death while c waited there (sent back) is not its.
    assert dask_runner._charged("w1", ["c", "b", "a"], jobs) == [("a", running)]
    # Nothing had reported its start: the worker held only b, so b (it died as b started).
    assert dask_runner._charged("w1", ["b"], jobs) == [("b", waiting)]
    # ... but not when the worker held a task of someone else's, which may have killed it.
    assert dask_runner._charged("w1", ["b", "other-key"], jobs) == []
    assert dask_runner._charged("w1", [], jobs) == []
