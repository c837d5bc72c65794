"""A bag cut short (as by a crash): its complete chunks are read, reported and repaired."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from fodiff_bringup.bag import read_run, records
from fodiff_bringup.bag_recovery import CHUNK_SECONDS, finished, main, mcap_file, recover
from fodiff_ros.graph import FIELD_STATE_TOPIC
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader
from tools_support import Recorded

pytestmark = pytest.mark.ros


def cut_bag(recorded: Recorded, folder: Path, fraction: float) -> Path:
    """A copy of the recorded bag's .mcap cut at ``fraction`` of its bytes, no metadata."""
    data = mcap_file(recorded.bag).read_bytes()
    folder.mkdir()
    (folder / f"{folder.name}.mcap").write_bytes(data[: int(len(data) * fraction)])
    return folder


def test_the_recorder_closes_a_chunk_every_quarter_second_of_simulated_time(
    recorded: Recorded,
) -> None:
    with mcap_file(recorded.bag).open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    chunks = summary.chunk_indexes
    spans = [(chunk.message_end_time - chunk.message_start_time) * 1e-9 for chunk in chunks]
    assert len(chunks) >= recorded.scenario.run.duration / CHUNK_SECONDS
    # a chunk is closed every CHUNK_SECONDS of /clock; a message stamped a step ahead of the
    # clock (a robot's next state) may stretch it a little, never to the 0.5 s a crash may lose
    assert max(spans) < 2 * CHUNK_SECONDS


def test_a_cut_bag_gives_its_complete_chunks_and_the_run_up_to_there(
    recorded: Recorded, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    whole = recover(recorded.bag)
    assert not whole.cut
    cut = cut_bag(recorded, tmp_path / "cut", 0.6)
    assert not finished(cut)
    recovered = recover(cut)
    assert recovered.cut
    n = len(recovered.records)
    assert 0 < n < len(whole.records)
    assert recovered.records == whole.records[:n]  # every complete record, in file order
    # the open chunk is all a crash loses: the cut is within one chunk of the last message
    cut_time = max(t for _, t, _ in whole.records[: n + 1]) * 1e-9
    assert recovered.last_time >= cut_time - CHUNK_SECONDS - 1e-9
    # read_run takes the cut bag, says what it recovered, and gives the steps up to there
    run = read_run(cut, recorded.scenario)
    assert f"recovered {n} messages of the complete chunks, up to t = " in capsys.readouterr().err
    k = run.n_steps
    assert 0 < k < recorded.result.n_steps
    assert np.array_equal(run.amount, recorded.result.amount[: k + 1])
    assert np.array_equal(run.positions, recorded.result.positions[: k + 1], equal_nan=True)


def test_bag_repair_writes_a_finished_bag_of_the_complete_chunks(
    recorded: Recorded, tmp_path: Path
) -> None:
    cut = cut_bag(recorded, tmp_path / "cut", 0.5)
    out = tmp_path / "repaired"
    assert main([str(cut), str(out)]) == 0
    assert finished(out)
    with Reader(out) as reader:  # rosbags reads it as any finished bag
        assert reader.message_count == len(recover(cut).records)
    assert Counter(records(out)) == Counter(recover(cut).records)
    fields = [t for topic, t, _ in records(out) if topic == FIELD_STATE_TOPIC]
    assert fields
    assert main([str(cut), str(out)]) == 2  # never overwritten
