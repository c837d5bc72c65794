"""scripts/run_system.py: the main job, its outputs, and Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from fodiff_bringup.bag import messages, read_run
from fodiff_ros.graph import FIELD_STATE_TOPIC
from fodiff_testing.processes import NODE_PROCESSES, SCRIPTS, Lines, process_table, run_script
from fodiff_testing.runs import SHORT_DURATION, assert_identical, headless, short

pytestmark = pytest.mark.ros

RUN_SYSTEM = str(SCRIPTS / "run_system.py")


def run_system(*args: str) -> subprocess.CompletedProcess[str]:
    return run_script(
        "run_system.py", "--scenario", "static", "--duration", str(SHORT_DURATION), *args
    )


def test_main_job_prints_the_table_and_writes_json_and_bag(tmp_path: Path) -> None:
    summary, bag = tmp_path / "run.json", tmp_path / "bag"
    completed = run_system("--summary-json", str(summary), "--bag", str(bag))
    assert completed.returncode == 0, completed.stderr
    reference = headless("static")
    row = next(line for line in completed.stdout.splitlines() if line.strip().startswith("1.0"))
    expected = [f"{reference.amount[250]:.6f}", f"{reference.l2_norm_nodal[250]:.6f}"]
    assert row.split() == ["1.0", *expected]
    document = json.loads(summary.read_text())
    assert document["scenario"] == "static"
    assert document["control"] is True
    assert [sample["t"] for sample in document["samples"]] == pytest.approx(
        [0.2 * i for i in range(8)], abs=1e-12
    )
    assert document["samples"] == reference.samples()
    assert_identical(read_run(bag, short("static")), reference)


@NODE_PROCESSES
def test_headless_and_processes_layouts_write_the_same_json(tmp_path: Path) -> None:
    outputs = {}
    for layout in ("--headless", "--processes"):
        target = tmp_path / f"{layout.strip('-')}.json"
        completed = run_system(layout, "--summary-json", str(target))
        assert completed.returncode == 0, completed.stderr
        outputs[layout] = json.loads(target.read_text())
    assert outputs["--headless"] == outputs["--processes"]
    assert outputs["--headless"]["samples"] == headless("static").samples()


def test_existing_outputs_are_never_overwritten(tmp_path: Path) -> None:
    summary = tmp_path / "run.json"
    summary.write_text("keep me")
    completed = run_system("--headless", "--summary-json", str(summary))
    assert completed.returncode == 2
    assert "exists already" in completed.stderr
    assert summary.read_text() == "keep me"


def test_a_source_leaving_the_square_is_refused_before_anything_starts(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    completed = run_script(
        "run_system.py", "--scenario", "moving", "--duration", "32", "--bag", str(bag)
    )
    assert completed.returncode == 2
    assert "leaves the unit square at t = 30.808 s" in completed.stderr
    assert "run.duration <= 30.804 s" in completed.stderr
    assert not bag.exists()


def _group_members(group: int) -> list[int]:
    return [pid for pid, fields in process_table() if int(fields[2]) == group and fields[0] != "Z"]


@pytest.mark.slow
@NODE_PROCESSES
@pytest.mark.parametrize("layout", [["--processes"], []], ids=["processes", "one process"])
def test_ctrl_c_stops_every_node_and_keeps_the_bag_whole(tmp_path: Path, layout: list[str]) -> None:
    bag = tmp_path / "bag"
    # A terminal's Ctrl-C signals the whole foreground process group: do the same.
    process = subprocess.Popen(
        [sys.executable, RUN_SYSTEM, *layout, "--realtime-factor", "0.5", "--bag", str(bag)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=dict(os.environ),
        start_new_session=True,
    )
    try:
        assert process.stderr is not None
        stderr = Lines(process.stderr)
        # wait until a second of simulated time has passed (or two minutes, hung or not)
        stderr.until(lambda line: line.startswith("t =   1.000"), timeout=120.0)
        os.killpg(process.pid, signal.SIGINT)
        process.wait(timeout=60.0)
        errors = stderr.text(timeout=10.0)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=10.0)
    assert process.returncode == 130, errors
    assert "interrupted" in errors
    assert _group_members(process.pid) == []  # no node left behind
    assert (bag / "metadata.yaml").is_file()
    # The bag is whole: it reads to its end, and the fields recorded before Ctrl-C are the
    # run's (the field waits for the recorder before step 0, so none of them is missing; the
    # last few may still have been in flight when the monitor showed t = 1 s).
    amounts = {
        message.step: message.amount
        for topic, _, message in messages(bag)
        if topic == FIELD_STATE_TOPIC
    }
    reference = headless("static")
    assert len(amounts) >= 200
    assert [amounts[k] for k in range(200)] == reference.amount[:200].tolist()
