"""Speed of the whole system: the 6 s static scenario headless, in one process, per process.

"one process" hands snapshots between the nodes on the local bus (the default); "one process,
DDS" sends them over DDS as between processes, to show what the bus saves. "processes" is one
process per node, whose threads run under SCHED_BATCH, each process bound to one CPU
(``fodiff_ros.tuning``); "processes, default scheduling" keeps
the system's policy in them, to show what SCHED_BATCH saves, and "processes, unbound" leaves
their placement to the system, to show what the binding saves.

The layouts run side by side in one run (the machine is shared and noisy: compare the
ratios, not the absolute numbers). For the ROS layouts the stepping time runs from the
monitor's receipt of FieldState(0) to that of FieldState(n), so process start and discovery
are left out (they are printed apart); the headless driver's time is its whole ``run``.

Targets (issue 13): all nodes in one process at least 8x real time (stepping within 0.75 s
for the 6 s scenario), one process per node at least 1.5x real time (within 4 s).

Run from the repository root, inside the environment (``source scripts/env.sh``):
    python benchmarks/bench_system.py [--repeat N] [--scenario static]
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any
from unittest import mock

from fodiff_bringup.launch import Outcome, run_in_process, run_processes
from fodiff_core import driver
from fodiff_core.scenario import Scenario, preset
from fodiff_core.system import FieldSnapshot
from fodiff_ros.tuning import DEFAULT, NONE, PINNING_ENV, SCHEDULING_ENV

ONE_PROCESS_TARGET = 8.0  # real-time factor
PROCESSES_TARGET = 1.5


@dataclass(frozen=True)
class Timing:
    """One run of one layout."""

    stepping: float  # wall seconds of the n steps
    total: float  # wall seconds of the whole call, start-up included


class StepClock:
    """Progress hook noting when FieldState(0) and FieldState(n) reached the monitor."""

    def __init__(self, n_steps: int) -> None:
        self.n_steps = n_steps
        self.first: float | None = None
        self.last: float | None = None

    def __call__(self, snapshot: FieldSnapshot) -> None:
        if snapshot.step == 0 and self.first is None:
            self.first = time.perf_counter()
        elif snapshot.step == self.n_steps and self.last is None:
            self.last = time.perf_counter()

    def stepping(self) -> float:
        if self.first is None or self.last is None:
            raise RuntimeError("the run did not reach its last step")
        return self.last - self.first


def headless(scenario: Scenario) -> Timing:
    start = time.perf_counter()
    driver.run(scenario)
    seconds = time.perf_counter() - start
    return Timing(seconds, seconds)


def on_graph(launcher: Callable[..., Outcome], **options: Any) -> Callable[[Scenario], Timing]:
    def timed(scenario: Scenario) -> Timing:
        clock = StepClock(scenario.n_steps)
        start = time.perf_counter()
        outcome = launcher(scenario, progress=clock, wall_timeout=300.0, **options)
        total = time.perf_counter() - start
        if not outcome.complete or outcome.failures:
            raise RuntimeError(f"{launcher.__name__} failed: {outcome.failures}")
        return Timing(clock.stepping(), total)

    return timed


def with_environment(
    layout: Callable[[Scenario], Timing], **variables: str
) -> Callable[[Scenario], Timing]:
    """``layout`` with ``variables`` set in the environment (its node processes inherit it)."""

    def timed(scenario: Scenario) -> Timing:
        with mock.patch.dict(os.environ, variables):
            return layout(scenario)

    return timed


# The ROS layouts run as run_system.py runs them: the launcher's monitor listens to
# field/state only. "full monitor" adds its five other topics (what the bit-identity tests
# watch), to show what they cost the publishers.
LAYOUTS: dict[str, Callable[[Scenario], Timing]] = {
    "headless": headless,
    "one process": on_graph(run_in_process, metrics_only=True),
    "one process, DDS": on_graph(run_in_process, intra_process=False, metrics_only=True),
    "processes": on_graph(run_processes, metrics_only=True),
    "processes, default scheduling": with_environment(
        on_graph(run_processes, metrics_only=True), **{SCHEDULING_ENV: DEFAULT}
    ),
    "processes, unbound": with_environment(
        on_graph(run_processes, metrics_only=True), **{PINNING_ENV: NONE}
    ),
    "processes, full monitor": on_graph(run_processes),
}


def main() -> None:
    """Run every layout ``--repeat`` times, interleaved; print the medians and the ratios."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--repeat", type=int, default=3, help="runs of each layout (default 3)")
    options.add_argument("--scenario", default="static", help="preset name (default static)")
    arguments = options.parse_args()
    # Domains of its own: other ROS processes on this machine must not join the runs. The
    # test suite takes the domains 10 to 232 and plain ROS sessions 0, so take 1 to 9, a new
    # one for every run: a run then never meets what the run before it left in discovery.
    runs_started = itertools.count(os.getpid())
    first_domain = 1 + os.getpid() % 9
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    scenario = preset(arguments.scenario)
    duration = scenario.run.duration
    runs: dict[str, list[Timing]] = {name: [] for name in LAYOUTS}
    for _ in range(arguments.repeat):
        for name, layout in LAYOUTS.items():  # interleaved, so the load hits all alike
            os.environ["ROS_DOMAIN_ID"] = str(1 + next(runs_started) % 9)
            runs[name].append(layout(scenario))
    print(
        f"{scenario.run.name}: {scenario.n_steps} steps, {duration} s simulated, median of "
        f"{arguments.repeat} interleaved runs, ROS domains from {first_domain}, one per run"
    )
    print(
        f"{'layout':>29}  {'stepping s':>10}  {'steps/s':>8}  {'x real time':>11}  {'total s':>8}"
    )
    stepping = {}
    for name, timings in runs.items():
        seconds = statistics.median(timing.stepping for timing in timings)
        total = statistics.median(timing.total for timing in timings)
        stepping[name] = seconds
        print(
            f"{name:>29}  {seconds:10.3f}  {scenario.n_steps / seconds:8.0f}  "
            f"{duration / seconds:11.2f}  {total:8.2f}"
        )
    base = stepping["headless"]
    ratios = [f"{name} / headless = {seconds / base:.2f}" for name, seconds in stepping.items()]
    print("ratios of stepping time: " + ", ".join(ratios[1:]))
    for name, target in (("one process", ONE_PROCESS_TARGET), ("processes", PROCESSES_TARGET)):
        factor = duration / stepping[name]
        verdict = "met" if factor >= target else "NOT met"
        print(f"target {name} >= {target:g}x real time: {verdict} ({factor:.2f}x)")


if __name__ == "__main__":
    main()
