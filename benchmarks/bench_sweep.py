"""Sweep speed: a 16-point sweep on the local Dask cluster against the same points run one
after another in this process, side by side (target: at least 1.8x on 2 cores).

Run: .venv/bin/python benchmarks/bench_sweep.py [duration_s] [workers]. The sweep's time
includes starting and stopping its LocalCluster; the points are the static scenario with
spray.gamma 0.3..1.0 (8 values) x spray.hir 10, 15 (the full 6 s by default). The two
layouts run in the order serial, sweep, sweep, serial, so a change of the host's load
falls on both alike; each time printed is the mean of its two runs.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from collections.abc import Sequence
from typing import NamedTuple

from fodiff_core.scenario import preset, with_run_options
from fodiff_experiments.engine import default_workers, open_client, run_sweep
from fodiff_experiments.points import Point, make_points
from fodiff_experiments.runner import PointDocument, run_point
from fodiff_experiments.specs import grid, parse_axis
from fodiff_experiments.store import SweepStore


class Timing(NamedTuple):
    """Wall seconds, CPU seconds of the processes that ran the points, the documents."""

    wall: float
    cpu: float
    documents: list[PointDocument]


def one_by_one(points: Sequence[Point]) -> Timing:
    """The points run one after another in this process."""
    start, cpu = time.perf_counter(), time.process_time()
    documents = [run_point(point) for point in points]
    return Timing(time.perf_counter() - start, time.process_time() - cpu, documents)


def swept(points: Sequence[Point], workers: int) -> Timing:
    """The sweep on a new LocalCluster (start and stop in the wall time; CPU: the workers')."""
    with tempfile.TemporaryDirectory() as folder:
        store = SweepStore(folder)
        start = time.perf_counter()
        with open_client(workers) as client:
            before = client.run(time.process_time)
            outcome = run_sweep(points, store, client)
            after = client.run(time.process_time)
        seconds = time.perf_counter() - start
        if outcome.failures:
            raise RuntimeError(f"points failed: {outcome.failures}")
        cpu = sum(after[worker] - before[worker] for worker in after)
        return Timing(seconds, cpu, [store.read(point) for point in points])


def main() -> None:
    """Print both wall times, the seconds per point and the speed-up."""
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6.0
    workers = int(sys.argv[2]) if len(sys.argv) > 2 else default_workers()
    axes = [parse_axis("spray.gamma=0.3:1.0:0.1"), parse_axis("spray.hir=10,15")]
    points = make_points(with_run_options(preset("static"), duration=duration), grid(axes))
    runs = {"serial a": one_by_one(points)}
    runs["sweep a"] = swept(points, workers)
    runs["sweep b"] = swept(points, workers)
    runs["serial b"] = one_by_one(points)
    same = all(timing.documents == runs["serial a"].documents for timing in runs.values())
    print(f"{len(points)} points, {duration} s each, {workers} workers; results equal: {same}")
    for name, label in (("serial", "one after another in one process"),
                        ("sweep", "sweep on the local Dask cluster")):
        pair = [runs[f"{name} a"], runs[f"{name} b"]]
        wall = statistics.mean(t.wall for t in pair)
        cpu = statistics.mean(t.cpu for t in pair)
        print(f"{label + ':':<34} {wall:6.2f} s wall ({pair[0].wall:.2f}, {pair[1].wall:.2f}), "
              f"{cpu:6.2f} s CPU, {cpu / wall:.2f} CPUs busy on average")
    serial = statistics.mean([runs["serial a"].wall, runs["serial b"].wall])
    sweep = statistics.mean([runs["sweep a"].wall, runs["sweep b"].wall])
    print(f"speed-up: {serial / sweep:.2f}x")


if __name__ == "__main__":
    main()
