"""Node processes, and a launcher's thread while it runs a graph, take SCHED_BATCH unless
FODIFF_SCHEDULING=default."""

from __future__ import annotations

import json
import os
import textwrap
import threading
from collections.abc import Callable
from typing import Any

import pytest
from fodiff_ros.errors import TuningError
from fodiff_ros.tuning import SCHEDULING_ENV, Tuning, batch_thread
from fodiff_testing.processes import NODE_PROCESSES, run_python, run_script

pytestmark = [
    pytest.mark.ros,
    NODE_PROCESSES,
    pytest.mark.skipif(
        not hasattr(os, "SCHED_BATCH"),
        reason="the machine has no SCHED_BATCH (Linux scheduling policies)",
    ),
]

# Reports, as JSON, the policy of a thread started before apply_scheduling, of one already
# under SCHED_IDLE, of the main thread and of a thread started afterwards; how many threads
# apply_scheduling moved, and the policies of all threads but the SCHED_IDLE one right after.
PROBE = textwrap.dedent(
    """
    import json, os, threading
    from fodiff_ros.tuning import Tuning, apply_scheduling

    def policy_of_a_new_thread():
        seen = []
        worker = threading.Thread(target=lambda: seen.append(os.sched_getscheduler(0)))
        worker.start()
        worker.join(timeout=10.0)
        return seen[0]

    ready = threading.Barrier(3, timeout=30.0)
    release = threading.Event()
    ids = {}

    def park(name, policy):
        if policy is not None:
            os.sched_setscheduler(0, policy, os.sched_param(0))
        ids[name] = threading.get_native_id()
        ready.wait()
        release.wait(timeout=30.0)

    threads = [threading.Thread(target=park, args=("earlier", None)),
               threading.Thread(target=park, args=("idle", os.SCHED_IDLE))]
    for thread in threads:
        thread.start()
    ready.wait()
    moved = apply_scheduling(Tuning.from_environment())
    others = set()
    for task in os.listdir("/proc/self/task"):
        if int(task) != ids["idle"]:
            try:
                others.add(os.sched_getscheduler(int(task)))
            except OSError:  # a thread that ended meanwhile
                pass
    report = {name: os.sched_getscheduler(tid) for name, tid in ids.items()}
    report["main"] = os.sched_getscheduler(0)
    report["later"] = policy_of_a_new_thread()
    report["moved"] = moved
    report["others"] = sorted(others)
    release.set()
    for thread in threads:
        thread.join(timeout=10.0)
    print(json.dumps(report))
    """
)


def run_probe(scheduling: str | None) -> dict[str, int]:
    env = {key: value for key, value in os.environ.items() if key != SCHEDULING_ENV}
    if scheduling is not None:
        env[SCHEDULING_ENV] = scheduling
    completed = run_python(PROBE, env=env)
    assert completed.returncode == 0, completed.stderr
    report: dict[str, int] = json.loads(completed.stdout)
    return report


@pytest.mark.parametrize("scheduling", [None, "batch"])
def test_batch_moves_every_default_thread_and_the_threads_started_later(
    scheduling: str | None,
) -> None:
    report = run_probe(scheduling)
    assert report["main"] == os.SCHED_BATCH
    assert report["earlier"] == os.SCHED_BATCH
    assert report["later"] == os.SCHED_BATCH  # inherited from the main thread
    assert report["idle"] == os.SCHED_IDLE  # another policy than the default stays
    # every thread but "idle", numpy's BLAS threads too, is under SCHED_BATCH now
    assert report["others"] == [os.SCHED_BATCH]
    assert report["moved"] >= 2


def test_default_keeps_the_system_policy() -> None:
    report = run_probe("default")
    assert report["main"] == os.SCHED_OTHER
    assert report["earlier"] == os.SCHED_OTHER
    assert report["later"] == os.SCHED_OTHER
    assert report["idle"] == os.SCHED_IDLE
    assert report["moved"] == 0
    assert report["others"] == [os.SCHED_OTHER]


@pytest.mark.parametrize("value", ["", "BATCH", "fifo"])
def test_an_unknown_policy_is_refused_naming_the_variable(value: str) -> None:
    with pytest.raises(TuningError, match=f"{SCHEDULING_ENV} = '{value}'.*batch, default"):
        Tuning.from_environment({SCHEDULING_ENV: value})


def test_a_node_process_with_an_unknown_policy_exits_with_code_2(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(SCHEDULING_ENV, "fifo")
    completed = run_script("run_field.py", timeout=60.0)
    assert completed.returncode == 2, completed.stderr
    assert f"bad parameter: {SCHEDULING_ENV} = 'fifo'" in completed.stderr


def _in_a_new_thread(work: Callable[[], Any]) -> Any:
    """``work()`` run in a thread of its own, so this one keeps its policy whatever happens."""
    results: list[Any] = []
    worker = threading.Thread(target=lambda: results.append(work()))
    worker.start()
    worker.join(timeout=30.0)
    return results[0]


def _batch_thread_report(environ: dict[str, str], policy: int | None = None) -> Any:
    """(moved, policy inside, policy of a thread started inside, policy after)."""

    def work() -> Any:
        if policy is not None:
            os.sched_setscheduler(0, policy, os.sched_param(0))
        with batch_thread(Tuning.from_environment(environ)) as moved:
            inside = os.sched_getscheduler(0)
            started_inside = _in_a_new_thread(lambda: os.sched_getscheduler(0))
        return moved, inside, started_inside, os.sched_getscheduler(0)

    return _in_a_new_thread(work)


def test_batch_thread_moves_the_thread_and_what_it_starts_then_restores_it() -> None:
    batch, other = os.SCHED_BATCH, os.SCHED_OTHER
    assert _batch_thread_report({}) == (True, batch, batch, other)


def test_batch_thread_changes_nothing_with_default_scheduling_or_another_policy() -> None:
    other, idle = os.SCHED_OTHER, os.SCHED_IDLE
    assert _batch_thread_report({SCHEDULING_ENV: "default"}) == (False, other, other, other)
    assert _batch_thread_report({}, policy=idle) == (False, idle, idle, idle)
    with (
        pytest.raises(TuningError, match=f"{SCHEDULING_ENV} = 'fifo'"),
        batch_thread(Tuning.from_environment({SCHEDULING_ENV: "fifo"})),
    ):
        pass
