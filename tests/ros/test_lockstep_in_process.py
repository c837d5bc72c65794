"""All nodes in one process, in lockstep: the same numbers as the headless driver, bit for bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.bag import read_run
from fodiff_bringup.launch import run_in_process
from fodiff_testing.runs import assert_identical, headless, short

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("intra_process", [True, False], ids=["local bus", "dds"])
@pytest.mark.parametrize("name", ["static", "moving"])
def test_graph_in_one_process_equals_headless_driver(name: str, intra_process: bool) -> None:
    outcome = run_in_process(short(name), wall_timeout=120.0, intra_process=intra_process)
    assert outcome.complete, outcome.failures
    assert outcome.failures == []
    assert_identical(outcome.result, headless(name))


@pytest.mark.parametrize("intra_process", [True, False], ids=["local bus", "dds"])
def test_metrics_only_monitor_records_the_field_metrics_alone(intra_process: bool) -> None:
    # What run_system uses: the field's metrics bit for bit, no robot rows.
    outcome = run_in_process(
        short("static"), wall_timeout=120.0, intra_process=intra_process, metrics_only=True
    )
    assert outcome.complete, outcome.failures
    reference = headless("static")
    for series in ("t", "amount", "l2_norm_nodal", "l2_norm", "peak", "wasted"):
        assert np.array_equal(getattr(outcome.result, series), getattr(reference, series))
    for series in ("positions", "centroids", "spray_rates"):
        assert np.isnan(getattr(outcome.result, series)).all()
    assert outcome.result.samples() == reference.samples()


def test_control_moves_robots_and_sprays_in_the_graph() -> None:
    # Guards the identity tests against a graph (and a driver) that only relay zeros.
    outcome = run_in_process(short("static"), wall_timeout=120.0)
    assert outcome.complete, outcome.failures
    result, k_on = outcome.result, 250  # control starts at t_on = 1 s
    assert np.all(result.spray_rates[:k_on] == 0)
    assert np.all(result.spray_rates[k_on + 1 :] < 0)  # every robot sprays
    moved = np.linalg.norm(result.positions[-1] - result.positions[0], axis=-1)
    assert moved.shape == (4,)
    assert np.all(moved > 0.01)  # every robot left its start


def test_bag_replays_into_the_same_time_series(tmp_path: Path) -> None:
    # On the local bus (the default) the nodes still publish every message the recorder takes.
    bag = tmp_path / "static_bag"
    outcome = run_in_process(short("static"), bag=bag, wall_timeout=120.0)
    assert outcome.complete, outcome.failures
    assert (bag / "metadata.yaml").is_file()
    assert_identical(read_run(bag, short("static")), headless("static"))


def test_recorder_refuses_to_overwrite_a_bag(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "keep.txt").write_text("user data")
    with pytest.raises(Exception, match="exists already"):
        run_in_process(short("static"), bag=bag, wall_timeout=30.0)
    assert (bag / "keep.txt").read_text() == "user data"
