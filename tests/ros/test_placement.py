"""The launcher deals node processes out over the CPUs round robin, unless FODIFF_PINNING=none."""

from __future__ import annotations

import os

import pytest
from fodiff_ros.errors import TuningError
from fodiff_ros.graph import node_names
from fodiff_ros.tuning import (
    NONE,
    PINNING_ENV,
    ROUND_ROBIN,
    Tuning,
    bind,
    cpu_plan,
    node_cpus,
)
from fodiff_testing.processes import run_script

NODES = node_names(range(4))


def test_two_cpus_put_the_serial_phases_apart_and_split_the_robots() -> None:
    assert cpu_plan(NODES, [1, 0]) == {
        "field": 0,
        "coordinator": 1,
        "actuator_0": 0,
        "actuator_1": 1,
        "actuator_2": 0,
        "actuator_3": 1,
    }


def test_enough_cpus_give_every_node_its_own_and_one_cpu_takes_all() -> None:
    assert sorted(cpu_plan(NODES, range(2, 10)).values()) == [2, 3, 4, 5, 6, 7]
    assert set(cpu_plan(NODES, [5]).values()) == {5}
    with pytest.raises(TuningError, match="at least one CPU"):
        cpu_plan(NODES, [])


def test_the_environment_chooses_round_robin_by_default_or_none() -> None:
    assert Tuning.from_environment({}).pinning == ROUND_ROBIN
    assert node_cpus(NODES, Tuning.from_environment({PINNING_ENV: NONE})) == {}
    default = Tuning.from_environment({})
    assert node_cpus(NODES, default) == cpu_plan(NODES, sorted(os.sched_getaffinity(0)))
    with pytest.raises(TuningError, match=f"{PINNING_ENV} = 'all'.*round-robin, none"):
        Tuning.from_environment({PINNING_ENV: "all"})


def test_a_refused_binding_warns_and_leaves_the_process_as_it_was(
    capsys: pytest.CaptureFixture[str],
) -> None:
    before = os.sched_getaffinity(0)
    assert not bind(os.getpid(), 4095)  # no such CPU here
    assert os.sched_getaffinity(0) == before
    assert "not bound to CPU 4095" in capsys.readouterr().err


@pytest.mark.ros
def test_run_system_refuses_an_unknown_pinning_before_starting_anything(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(PINNING_ENV, "all")
    completed = run_script("run_system.py", "--processes", "--duration", "0.4", timeout=60.0)
    assert completed.returncode == 2
    assert f"run_system: {PINNING_ENV} = 'all': allowed values are round-robin, none" in (
        completed.stderr
    )
