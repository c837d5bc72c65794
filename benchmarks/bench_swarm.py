"""Cost of a step with 4, 16 and 64 robots, headless and with all nodes in one process.

The static scenario for ``--duration`` seconds (default 2, 500 steps), robots started on a
regular grid (``fodiff_core.scenario.swarm``). For each robot count and layout it prints the
wall time per step and its parts, timed around the step objects both layouts run:

* coverage: ``CoordinatorStep.partition`` and ``cover``;
* actuators: the ``ActuatorBatch``'s ``control`` and ``advance`` (all robots as arrays:
  headless, and in one process the actuator nodes' ``SharedBatch``), and any
  ``ActuatorStep``'s; the nodes' ``BatchRow`` calls are left untimed (two dict lookups each,
  where the timer's own cost, 128 calls a step at 64 robots, would weigh on the CPU time);
* field: ``FieldStep.state``, ``advance`` and ``settle``;
* rest: everything else (in one process: the nodes, messages, the bus and the executor).

Then, for each robot count, what CoverageState costs between processes (warm, best of
several): its CDR size, the polygons, the coordinator's encoding, the decoding, an actuator's
own-cell conversion and a full one (the monitor's, a bag reader's).

Headless time is the whole ``driver.run``; in one process, from the monitor's receipt of
FieldState(0) to that of FieldState(n) (start-up printed apart). The step is printed as wall
time and as the process's CPU time over the same span (``time.process_time``, which the
machine's other jobs stretch far less; best of the runs, and the targets are judged on it).
Each run is timed with the objects of the earlier runs frozen out of the garbage collector
(``gc.freeze``). The layouts run side by side, interleaved ``--repeat`` times (the machine
is shared: compare ratios).
Targets (swarm issue): 64 robots at most 3x the step of 4 robots headless; one process
within 1.5x of headless at 64.

With ``--against TREE`` it also prints the headless step's CPU time (``time.process_time``,
which the machine's other jobs stretch far less than wall time), and that of one robot's
``ActuatorStep`` step (an actuator node's core between processes), for this tree and for the
fodiff_core of another source tree (e.g. a checkout of main), in subprocesses run
alternately ``--repeat`` times, best of each.

Run from the repository root, inside the environment (``source scripts/env.sh``):
    python benchmarks/bench_swarm.py [--repeat N] [--duration S] [--against TREE]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import functools
import gc
import json
import os
import statistics
import subprocess
import sys
import time
import timeit
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import swarm_cpu
from bench_system import StepClock
from fodiff_bringup.launch import run_in_process
from fodiff_core import driver
from fodiff_core.coverage import cell_polygons
from fodiff_core.scenario import Scenario, preset, swarm
from fodiff_core.system import (
    ActuatorBatch,
    ActuatorStep,
    CoordinatorStep,
    FieldSnapshot,
    FieldStep,
)
from fodiff_msgs.msg import CoverageState
from fodiff_ros import convert, wire

COUNTS = swarm_cpu.COUNTS
PARTS: dict[str, tuple[tuple[type, ...], tuple[str, ...]]] = {
    "coverage": ((CoordinatorStep,), ("partition", "cover")),
    "actuators": ((ActuatorStep, ActuatorBatch), ("control", "advance")),
    "field": ((FieldStep,), ("state", "advance", "settle")),
}
SWARM_TARGET = 3.0  # 64 robots / 4 robots, headless
GRAPH_TARGET = 1.5  # one process / headless, 64 robots


class PartClock:
    """Seconds spent in each part's methods; a call inside another timed call is not counted."""

    def __init__(self) -> None:
        self.spent = dict.fromkeys(PARTS, 0.0)
        self._depth = 0

    def wrap(self, part: str, method: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(method)
        def timed(*args: Any, **kwargs: Any) -> Any:
            self._depth += 1
            start = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                self._depth -= 1
                if self._depth == 0:
                    self.spent[part] += time.perf_counter() - start

        return timed

    @contextlib.contextmanager
    def installed(self) -> Iterator[None]:
        """Time the step objects' methods while the block runs."""
        originals = [
            (cls, name, getattr(cls, name))
            for classes, names in PARTS.values()
            for cls in classes
            for name in names
        ]
        for part, (classes, names) in PARTS.items():
            for cls in classes:
                for name in names:
                    setattr(cls, name, self.wrap(part, getattr(cls, name)))
        try:
            yield
        finally:
            for cls, name, method in originals:
                setattr(cls, name, method)


@dataclasses.dataclass(frozen=True)
class Timing:
    """One run of one layout: stepping wall and CPU seconds, the parts, and the whole call."""

    stepping: float
    cpu: float
    parts: dict[str, float]
    total: float


class CpuStepClock(StepClock):
    """``StepClock`` that also notes the process's CPU time at FieldState(0) and (n)."""

    def __init__(self, n_steps: int) -> None:
        super().__init__(n_steps)
        self.cpu_first = self.cpu_last = 0.0

    def __call__(self, snapshot: FieldSnapshot) -> None:
        if snapshot.step == 0 and self.first is None:
            self.cpu_first = time.process_time()
        elif snapshot.step == self.n_steps and self.last is None:
            self.cpu_last = time.process_time()
        super().__call__(snapshot)


@contextlib.contextmanager
def earlier_objects_frozen() -> Iterator[None]:
    """Keep the objects of earlier runs out of the garbage collector's scans while timing.

    Each run leaves its objects (an in-process graph many) in this process; a 64-robot
    headless step measured 2.4 ms with 3 million extra live objects instead of 1.1 ms,
    all of it the collector's passes over them. ``gc.freeze`` times a run as a fresh
    process would.
    """
    gc.collect()
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def headless(scenario: Scenario) -> Timing:
    clock = PartClock()
    with earlier_objects_frozen(), clock.installed():
        start, cpu = time.perf_counter(), time.process_time()
        driver.run(scenario)
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    return Timing(seconds, cpu, clock.spent, seconds)


def one_process(scenario: Scenario) -> Timing:
    steps, clock = CpuStepClock(scenario.n_steps), PartClock()
    with earlier_objects_frozen(), clock.installed():
        start = time.perf_counter()
        outcome = run_in_process(scenario, progress=steps, wall_timeout=600.0, metrics_only=True)
        total = time.perf_counter() - start
    if not outcome.complete or outcome.failures:
        raise RuntimeError(f"one process failed: {outcome.failures}")
    # the parts over the whole run: start-up computes nothing but ActuatorState(0)
    return Timing(steps.stepping(), steps.cpu_last - steps.cpu_first, clock.spent, total)


def best_us(call: Callable[[], object], number: int = 20) -> float:
    """Best time of one call over 5 repeats of ``number`` calls, in microseconds."""
    return min(timeit.repeat(call, number=number, repeat=5)) / number * 1e6


def coverage_state_costs(scenario: Scenario) -> dict[str, float]:
    """CoverageState of the robots at t = 0.2 s: its bytes, and what making and reading it cost.

    Returns the size in bytes and, in microseconds: ``polygons`` (``cell_polygons``),
    ``encode`` (message and CDR of a snapshot whose polygons are made), ``decode`` (CDR to
    rosbags' message), ``own cell`` (decode and an actuator's own-cell conversion) and
    ``all cells`` (decode and the full conversion, as the monitor and bag readers do).
    """
    short = dataclasses.replace(scenario, run=dataclasses.replace(scenario.run, duration=0.2))
    robots = driver.run(short).positions[-1]
    coordinator = CoordinatorStep(scenario)
    snapshot = coordinator.update(0, FieldStep(scenario).state().sensors, dict(enumerate(robots)))
    dt, dt_ns = scenario.field.dt, convert.step_nanoseconds(scenario.field.dt)
    name = wire.type_name(CoverageState)
    data = wire.encode(convert.coverage_state_msg(snapshot, dt_ns))  # makes the polygons
    return {
        "bytes": len(data),
        "polygons": best_us(lambda: cell_polygons(robots)),
        "encode": best_us(lambda: wire.encode(convert.coverage_state_msg(snapshot, dt_ns))),
        "decode": best_us(lambda: wire.decode(data, name)),
        "own cell": best_us(lambda: convert.coverage_snapshot(wire.decode(data, name), dt, 0)),
        "all cells": best_us(lambda: convert.coverage_snapshot(wire.decode(data, name), dt)),
    }


LAYOUTS: dict[str, Callable[[Scenario], Timing]] = {
    "headless": headless,
    "one process": one_process,
}


def _headless_cpu_in(tree: Path | None, duration: float) -> dict[str, float]:
    """``swarm_cpu.py`` in a subprocess, on the fodiff_core of ``tree`` (None: this one)."""
    env = dict(os.environ)
    if tree is not None:
        core = str(tree / "ros2_ws" / "src" / "fodiff_core")
        env["PYTHONPATH"] = os.pathsep.join([core, os.environ.get("PYTHONPATH", "")])
    command = [sys.executable, str(Path(__file__).with_name("swarm_cpu.py")), str(duration)]
    output = subprocess.run(command, check=True, env=env, capture_output=True, text=True).stdout
    costs: dict[str, float] = json.loads(output)
    return costs


def compare_headless_cpu(tree: Path, repeat: int, duration: float) -> None:
    """Print the headless CPU time per step of ``tree`` (before) and this tree (after), and
    the CPU time of one robot's ``ActuatorStep`` step."""
    runs: dict[str, list[dict[str, float]]] = {"before": [], "after": []}
    for _ in range(repeat):
        runs["before"].append(_headless_cpu_in(tree, duration))
        runs["after"].append(_headless_cpu_in(None, duration))
    keys = [*map(str, COUNTS), swarm_cpu.ACTUATOR]
    best = {name: {key: min(r[key] for r in rows) for key in keys} for name, rows in runs.items()}
    print(f"headless CPU ms per step, best of {repeat}; before = {tree}")
    print(f"{'robots':>6}  {'before':>8}  {'after':>8}  {'before/after':>12}")
    for key in keys:
        before, after = best["before"][key], best["after"][key]
        label = "1 ActuatorStep, us" if key == swarm_cpu.ACTUATOR else f"{key:>6}"
        print(f"{label}  {before:8.3f}  {after:8.3f}  {before / after:12.2f}")
    for name, costs in best.items():
        ratio = costs["64"] / costs["4"]
        print(f"64 / 4 robots, {name}: {ratio:.2f} (target <= {SWARM_TARGET:g})")


def main() -> None:
    """Run every robot count and layout, interleaved; print medians per step and the ratios."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--repeat", type=int, default=1, help="runs of each (default 1)")
    options.add_argument("--duration", type=float, default=2.0, help="simulated s (default 2)")
    options.add_argument("--against", type=Path, help="source tree measured as 'before'")
    arguments = options.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ["ROS_DOMAIN_ID"] = str(1 + os.getpid() % 9)  # as bench_system.py: not 0, 10+
    static = preset("static")
    scenarios = {
        count: dataclasses.replace(
            swarm(static, count), run=dataclasses.replace(static.run, duration=arguments.duration)
        )
        for count in COUNTS
    }
    runs: dict[tuple[int, str], list[Timing]] = {}
    for _ in range(arguments.repeat):
        for count, scenario in scenarios.items():
            for name, layout in LAYOUTS.items():
                runs.setdefault((count, name), []).append(layout(scenario))
    n_steps = scenarios[COUNTS[0]].n_steps
    print(
        f"static, {arguments.duration} s ({n_steps} steps), robots on a regular grid; ms per "
        f"step: CPU best of {arguments.repeat}, wall and parts median of {arguments.repeat}"
    )
    header = "".join(f"{part:>10}" for part in (*PARTS, "rest"))
    print(f"{'robots':>6}  {'layout':>11}  {'cpu':>7}  {'step':>7}{header}  {'total s':>8}")
    step: dict[tuple[int, str], float] = {}  # CPU ms
    wall: dict[tuple[int, str], float] = {}
    for (count, name), timings in runs.items():
        per_step = statistics.median(t.stepping for t in timings) / n_steps * 1e3
        cpu = min(t.cpu for t in timings) / n_steps * 1e3  # the others' jobs only add
        parts = {p: statistics.median(t.parts[p] for t in timings) / n_steps * 1e3 for p in PARTS}
        rest = per_step - sum(parts.values())
        total = statistics.median(t.total for t in timings)
        step[count, name], wall[count, name] = cpu, per_step
        cells = "".join(f"{value:10.3f}" for value in (*parts.values(), rest))
        print(f"{count:>6}  {name:>11}  {cpu:7.3f}  {per_step:7.3f}{cells}  {total:8.2f}")
    print("CoverageState at t = 0.2 s: bytes, then us per call (warm, best of 5)")
    costs = {count: coverage_state_costs(scenario) for count, scenario in scenarios.items()}
    columns = list(costs[COUNTS[0]])
    print(f"{'robots':>6}" + "".join(f"  {column:>9}" for column in columns))
    for count, row in costs.items():
        print(f"{count:>6}" + "".join(f"  {row[column]:9.0f}" for column in columns))
    targets = (
        ("64 / 4 robots, headless", (64, "headless"), (4, "headless"), SWARM_TARGET),
        ("one process / headless, 64 robots", (64, "one process"), (64, "headless"), GRAPH_TARGET),
    )
    for label, a, b, target in targets:
        ratio = step[a] / step[b]
        verdict = "met" if ratio <= target else "NOT met"
        print(
            f"target {label} <= {target:g}: {verdict} (CPU {ratio:.2f}; wall "
            f"{wall[a] / wall[b]:.2f})"
        )
    if arguments.against is not None:
        compare_headless_cpu(arguments.against, arguments.repeat, arguments.duration)


if __name__ == "__main__":
    main()
