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

from fodiff_core.scenario import preset
from fodiff_experiments.engine import default_workers, open_client, run_sweep
from fodiff_experiments.points import Point, base_scenario, make_points
from fodiff_experiments.runner import PointDocument, run_point
from fodiff_experiments.specs import grid, parse_axis
from fodiff_experiments.store import SweepStore


def one_by_one(points: Sequence[Point]) -> tuple[float, list[PointDocument]]:
    """Seconds to run the points one after another here, and their documents."""
    start = time.perf_counter()
    documents = [run_point(point) for point in points]
    return time.perf_counter() - start, documents


def swept(points: Sequence[Point], workers: int) -> tuple[float, list[PointDocument]]:
    """Seconds for the sweep on a new LocalCluster (start and stop included), and documents."""
    with tempfile.TemporaryDirectory() as folder:
        store = SweepStore(folder)
        start = time.perf_counter()
        with open_client(workers) as client:
            outcome = run_sweep(points, store, client)
        seconds = time.perf_counter() - start
        if outcome.failures:
            raise RuntimeError(f"points failed: {outcome.failures}")
        return seconds, [store.read(point) for point in points]


def main() -> None:
    """Print both wall times, the seconds per point and the speed-up."""
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6.0
    workers = int(sys.argv[2]) if len(sys.argv) > 2 else default_workers()
    axes = [parse_axis("spray.gamma=0.3:1.0:0.1"), parse_axis("spray.hir=10,15")]
    points = make_points(base_scenario(preset("static"), duration=duration), grid(axes))
    serial_a, reference = one_by_one(points)
    sweep_a, first = swept(points, workers)
    sweep_b, second = swept(points, workers)
    serial_b, _ = one_by_one(points)
    serial = statistics.mean([serial_a, serial_b])
    sweep = statistics.mean([sweep_a, sweep_b])
    same = first == reference and second == reference
    print(f"{len(points)} points, {duration} s each, {workers} workers; results equal: {same}")
    print(f"one after another in one process: {serial:6.2f} s ({serial_a:.2f}, {serial_b:.2f}; "
          f"{serial / len(points):.2f} s a point)")
    print(f"sweep on the local Dask cluster:  {sweep:6.2f} s ({sweep_a:.2f}, {sweep_b:.2f}; "
          f"cluster start and stop included)")
    print(f"speed-up: {serial / sweep:.2f}x")


if __name__ == "__main__":
    main()
