"""The local cluster's workers: forked from a single-threaded process, from the fork server
otherwise; the same numbers either way, a point that kills its worker reported, Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Any, cast

import pytest
from distributed import LocalCluster
from fodiff_core import driver
from fodiff_core.scenario import preset, with_run_options
from fodiff_experiments import forked
from fodiff_experiments.engine import open_client
from fodiff_experiments.forked import can_fork
from fodiff_experiments.metrics import summarise
from fodiff_testing.processes import SCRIPTS, process_table, run_python, run_script, stop

DURATION = 1.6
GAMMAS = (0.5, 0.9)

# A sweep of two points in a fresh interpreter (one thread: the workers are forked), which
# prints what it saw of its workers while they ran.
FORKED_SWEEP = """
import json, os, sys
from pathlib import Path
import psutil
from fodiff_core.scenario import preset, with_run_options
from fodiff_experiments.engine import open_client, run_sweep
from fodiff_experiments.forked import can_fork
from fodiff_experiments.points import make_points
from fodiff_experiments.store import SweepStore

scenario = with_run_options(preset("static"), duration={duration})
points = make_points(scenario, [{{"spray.gamma": g}} for g in {gammas}])
forks = can_fork()
with open_client(2) as client:
    running = client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.running))
    outcome = run_sweep(points, SweepStore({out!r}), client)
    executed = sorted(client.run(lambda dask_worker: dask_worker.state.executed_count).values())
    nannies = [w["nanny"] for w in client.scheduler_info()["workers"].values()]
    workers = list(client.run(os.getpid).values())
    keepers = list(client.run(os.getppid).values())
    listening = sorted({{c.laddr.ip for w in workers for c in psutil.Process(w).net_connections()
                        if c.status == psutil.CONN_LISTEN}})
    scheduler = [list(c.laddr) for c in psutil.Process().net_connections()
                 if c.status == psutil.CONN_LISTEN]
    keepers_parents = [int(Path(f"/proc/{{k}}/stat").read_text().rpartition(")")[2].split()[1])
                       for k in keepers]
print(json.dumps({{"forks": forks, "running": running, "executed": executed,
                  "ran": len(outcome.ran), "nannies": nannies,
                  "workers": workers, "keepers": keepers, "keepers_parents": keepers_parents,
                  "me": os.getpid(), "listening": listening, "scheduler": scheduler}}))
"""


def stored_documents(folder: Path) -> dict[float, dict[str, Any]]:
    """The point JSON files of a sweep folder by their gamma."""
    documents = [json.loads(p.read_text()) for p in sorted((folder / "points").glob("*.json"))]
    return {document["parameters"]["spray.gamma"]: document for document in documents}


def driver_numbers(gamma: float) -> tuple[object, object]:
    """The samples and the summary of a direct driver.run of the point with ``gamma``."""
    scenario = with_run_options(preset("static"), duration=DURATION)
    scenario = scenario.from_parameters({**scenario.to_parameters(), "spray.gamma": gamma})
    result = driver.run(scenario)
    return json.loads(json.dumps(result.samples(0.2))), summarise(result)


def alive(pid: int) -> bool:
    return any(number == pid for number, _ in process_table())


def test_a_single_threaded_process_forks_its_workers_with_the_driver_numbers(
    tmp_path: Path,
) -> None:
    out = tmp_path / "forked"
    done = run_python(FORKED_SWEEP.format(duration=DURATION, gammas=GAMMAS, out=str(out)),
                      timeout=180.0)
    assert done.returncode == 0, done.stderr
    seen = json.loads(done.stdout.splitlines()[-1])
    assert seen["forks"] is True
    # Both workers run when the client is handed over, so each gets a point: the first
    # worker to run takes two tasks at once, so before the wait it ran both.
    assert seen["running"] == 2
    assert seen["executed"] == [1, 1]
    assert seen["ran"] == 2
    assert seen["nannies"] == [None, None]  # no nanny: forked by the keepers
    assert seen["keepers_parents"] == [seen["me"], seen["me"]]
    assert len(set(seen["workers"])) == 2
    # Both workers' sockets (Dask's comm, the HTTP routes) on the loopback only; the
    # scheduler's too, and its HTTP routes not on Dask's dashboard port.
    assert seen["listening"] == ["127.0.0.1"]
    assert len(seen["scheduler"]) == 2
    assert {host for host, _ in seen["scheduler"]} == {"127.0.0.1"}
    assert 8787 not in {port for _, port in seen["scheduler"]}
    assert not any(alive(pid) for pid in [*seen["workers"], *seen["keepers"]])
    documents = stored_documents(out)
    assert sorted(documents) == list(GAMMAS)
    for gamma in GAMMAS:
        samples, summary = driver_numbers(gamma)
        assert documents[gamma]["samples"] == samples
        assert documents[gamma]["summary"] == summary


def test_a_process_running_threads_gets_its_workers_from_the_fork_server() -> None:
    release = threading.Event()
    thread = threading.Thread(target=release.wait, daemon=True)
    thread.start()
    try:
        assert not can_fork()
        with open_client(1) as client:
            nannies = [w["nanny"] for w in client.scheduler_info()["workers"].values()]
            environs = list(client.run(lambda: dict(os.environ)).values())
    finally:
        release.set()
        thread.join(timeout=10)
    assert len(nannies) == 1
    assert nannies[0] is not None
    # As a plain process: one BLAS thread, glibc's own mmap threshold.
    assert environs[0]["OPENBLAS_NUM_THREADS"] == "1"
    assert "MALLOC_TRIM_THRESHOLD_" not in environs[0]


def test_workers_that_do_not_run_in_time_end_the_wait_with_a_clear_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(forked, "CONNECT_TIMEOUT", 0.05)
    one_running = cast(LocalCluster, SimpleNamespace(scheduler=SimpleNamespace(running={"a"})))
    with pytest.raises(TimeoutError, match=r"1 of the local cluster's 2 workers are running "
                                           r"after 0\.05 s"):
        forked.wait_until_running(one_running, 2)
    forked.wait_until_running(one_running, 1)  # returns at once


CRASHING_SWEEP = """
import os, sys
from fodiff_core import driver
from fodiff_experiments import sweep_cli

real_run = driver.run

def crashing(scenario, *args, **kwargs):
    if scenario.spray.gamma == 0.5:
        os._exit(3)  # as a segfault or the OOM killer would end the worker
    return real_run(scenario, *args, **kwargs)

driver.run = crashing
sys.exit(sweep_cli.main(["static", "--set", "spray.gamma=0.5,0.9", "--out", {out!r},
                         "--duration", "{duration}"]))
"""


def test_a_point_that_kills_its_worker_is_reported_and_the_others_go_on(tmp_path: Path) -> None:
    out = tmp_path / "crash"
    # One task per worker at a time: the other point is never queued on a dying worker, so
    # only the crashing point uses up Dask's allowed failures (a retry on a new worker each).
    env = {**os.environ, "DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION": "1.0"}
    done = run_python(CRASHING_SWEEP.format(out=str(out), duration=DURATION), env=env,
                      timeout=180.0)
    assert done.returncode == 1, done.stderr
    assert "point spray.gamma=0.5 failed: KilledWorker" in done.stderr
    assert "ran 1, skipped 0 already done, 1 failed" in done.stderr
    assert sorted(stored_documents(out)) == [0.9]


def test_ctrl_c_ends_the_sweep_and_its_workers_and_a_rerun_resumes(tmp_path: Path) -> None:
    out = tmp_path / "interrupted"
    arguments = ["static", "--set", "spray.gamma=0.3:1.0:0.1", "--out", str(out)]  # 8 points
    # Its own process group, as a terminal's foreground job: Ctrl-C signals the whole group.
    sweep = subprocess.Popen([sys.executable, str(SCRIPTS / "sweep.py"), *arguments],
                             start_new_session=True, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120.0
        while not list(out.glob("points/*.json")) and time.monotonic() < deadline:
            time.sleep(0.05)
        group = [pid for pid, fields in process_table() if int(fields[2]) == sweep.pid]
        os.killpg(sweep.pid, signal.SIGINT)
        _, error = sweep.communicate(timeout=60)
    finally:
        stop(sweep)
    assert sweep.returncode == 130, error
    assert "interrupted; finished points are stored" in error
    assert len(group) == 5  # the sweep, two keepers, two workers
    assert not any(alive(pid) for pid in group)
    stored = len(list(out.glob("points/*.json")))
    assert 1 <= stored < 8
    again = run_script("sweep.py", *arguments, timeout=300.0)
    assert again.returncode == 0, again.stderr
    assert f"ran {8 - stored}, skipped {stored} already done, 0 failed" in again.stderr
    assert len(list(out.glob("points/*.json"))) == 8


@pytest.mark.parametrize("threads", [0, 1])
def test_can_fork_counts_the_threads_of_the_process(threads: int) -> None:
    code = ("import threading, time\n"
            "from fodiff_experiments.forked import can_fork\n"
            f"for _ in range({threads}):\n"
            "    threading.Thread(target=time.sleep, args=(5,), daemon=True).start()\n"
            "print(can_fork())\n")
    done = run_python(code)
    assert done.stdout.split() == [str(threads == 0)], done.stderr
