"""Bags that outlive their recorder: SIGTERM finishes the bag as Ctrl-C does (exit 130);
after SIGKILL the complete chunks are read by report.py and replay.py and repaired by
bag_repair.py."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.bag import read_run, topic_types
from fodiff_bringup.bag_recovery import CHUNK_SECONDS, finished, recover
from fodiff_core import driver
from fodiff_core.scenario import preset
from fodiff_ros.graph import EVENTS_TOPIC, FIELD_STATE_TOPIC
from fodiff_testing.interrupting import run_and_act
from fodiff_testing.processes import run_script

pytestmark = [pytest.mark.ros, pytest.mark.slow]

DURATION = 4.0
# The run is paced at real time, so about this much is simulated when the signal comes.
SIGNAL_AT = 2.0


def scenario_of_the_run():
    static = preset("static")
    return dataclasses.replace(static, run=dataclasses.replace(static.run, duration=DURATION))


def signalled_run(bag: Path, signal_number: int, *layout: str) -> subprocess.CompletedProcess[str]:
    arguments = [
        *layout, "--duration", str(DURATION), "--realtime-factor", "1", "--bag", str(bag),
    ]
    return run_and_act(
        "run_system.py", arguments, f"t = {SIGNAL_AT:7.3f}",
        lambda process: os.kill(process.pid, signal_number),
    )


def assert_prefix_of_the_headless_run(bag: Path) -> float:
    """The bag's run equals the headless driver's up to where it stops; return that time."""
    scenario = scenario_of_the_run()
    recorded = read_run(bag, scenario)
    reference = driver.run(scenario)
    k = recorded.n_steps
    assert 0 < k < reference.n_steps
    assert np.array_equal(recorded.amount, reference.amount[: k + 1])
    assert np.array_equal(recorded.positions, reference.positions[: k + 1], equal_nan=True)
    return float(recorded.t[-1])


@pytest.mark.parametrize("layout", [(), ("--processes",)], ids=["one process", "processes"])
def test_sigterm_finishes_the_bag_as_ctrl_c_does(tmp_path: Path, layout: tuple[str, ...]) -> None:
    bag = tmp_path / "bag"
    result = signalled_run(bag, signal.SIGTERM, *layout)
    assert result.returncode == 130, result.stderr
    assert "interrupted; every node stopped, the bag is closed" in result.stderr
    assert finished(bag)
    assert not recover(bag).cut  # footer and summary written
    # in one process the recorder may lag the nodes by a few steps when the signal comes
    assert assert_prefix_of_the_headless_run(bag) >= SIGNAL_AT - 0.5


def test_after_sigkill_the_complete_chunks_are_read_reported_and_repaired(
    tmp_path: Path,
) -> None:
    bag = tmp_path / "bag"
    result = signalled_run(bag, signal.SIGKILL)
    assert result.returncode == -signal.SIGKILL
    assert not finished(bag)
    recovered = recover(bag)
    assert recovered.cut
    # a crash loses at most the open chunk: well under 0.5 s of simulated time
    assert recovered.last_time >= SIGNAL_AT - 0.5
    assert CHUNK_SECONDS <= 0.25
    assert {FIELD_STATE_TOPIC, EVENTS_TOPIC} <= set(topic_types(bag))
    last = assert_prefix_of_the_headless_run(bag)
    assert last >= SIGNAL_AT - 0.5
    # report.py reads the cut bag and says how much it recovered
    report = run_script("report.py", str(bag), "--out", str(tmp_path / "report"))
    assert report.returncode == 0, report.stderr
    assert f"recovered {len(recovered.records)} messages of the complete chunks" in report.stderr
    # replay.py plays the cut bag's complete chunks and says so too
    replay = run_script("replay.py", str(bag), "--rate", "0", "--topics", FIELD_STATE_TOPIC)
    assert replay.returncode == 0, replay.stderr
    assert "messages of the complete chunks, up to t = " in replay.stderr
    # bag_repair.py writes a finished bag holding the same run
    repaired = tmp_path / "repaired"
    repair = run_script("bag_repair.py", str(bag), str(repaired))
    assert repair.returncode == 0, repair.stderr
    assert finished(repaired)
    assert assert_prefix_of_the_headless_run(repaired) == last
