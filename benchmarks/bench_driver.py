"""Headless core speed: where a step's time goes, and the targets of issue 13 side by side.

Run (inside the environment, ``source scripts/env.sh``)::

    python benchmarks/bench_driver.py                       # this checkout
    python benchmarks/bench_driver.py --against /tmp/base   # and a checkout of another commit
    python benchmarks/bench_driver.py --long                # also the 600 s run (a minute or two)

``--against`` runs the same measurements on the packages of another source tree (e.g.
``git archive b8a9973 | tar -x -C /tmp/base``) in a subprocess, so both columns come from
one run on the same machine. Times are CPU seconds of the process (``time.process_time``,
and the children's user + system time for whole processes): on a shared machine they vary
far less than wall time, which another job's load stretches. Compare the columns, not the
absolute numbers of two days.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
_PACKAGES = (
    "fodiff_core",
    "fodiff_ros",
    "fodiff_bringup",
    "fodiff_field",
    "fodiff_coordinator",
    "fodiff_actuator",
)
_RUN_SYSTEM = "import sys; from fodiff_bringup.system import main; sys.exit(main(sys.argv[1:]))"
_REPEATS = 3


def _breakdown(duration: float) -> dict[str, float]:
    """Microseconds per step of each part, over the driver's loop with clocks between calls."""
    from fodiff_core.driver import SeriesRecorder  # noqa: PLC0415  (the tree under test)
    from fodiff_core.scenario import PRESETS  # noqa: PLC0415
    from fodiff_core.system import ActuatorStep, CoordinatorStep, FieldStep  # noqa: PLC0415

    scenario = PRESETS["static"]
    n_steps = round(duration / scenario.field.dt)
    clock = time.process_time
    start = clock()
    field, coordinator = FieldStep(scenario, n_steps), CoordinatorStep(scenario)
    actuators = [ActuatorStep(scenario, i) for i in range(scenario.robots.count)]
    recorder = SeriesRecorder(n_steps, len(actuators))
    robots = {actuator.robot_id: actuator.state() for actuator in actuators}
    spent = {"field": 0.0, "coverage": 0.0, "bookkeeping": 0.0}
    spent.update({f"actuator {a.robot_id}": 0.0 for a in actuators})
    for k in range(n_steps + 1):
        t0 = clock()
        snapshot = field.state()
        t1 = clock()
        coverage = coordinator.update(
            k, snapshot.sensors, {r.robot_id: r.position for r in robots.values()}
        )
        t2 = clock()
        commands = []
        for actuator in actuators:
            tick = clock()
            cell = coverage.cell(actuator.robot_id)
            commands.append(actuator.control(k, cell.centroid, cell.mass, cell.mean))
            if k < n_steps:
                robots[actuator.robot_id] = actuator.advance()
            spent[f"actuator {actuator.robot_id}"] += clock() - tick
        t3 = clock()
        recorder.record(snapshot, coverage, commands)
        t4 = clock()
        if k < n_steps:
            field.advance(commands)
        t5 = clock()
        spent["field"] += (t1 - t0) + (t5 - t4)
        spent["coverage"] += t2 - t1
        spent["bookkeeping"] += t4 - t3
    total = clock() - start
    spent["bookkeeping"] += total - sum(spent.values())  # set-up and the loop itself
    spent["step (all)"] = total
    return {name: 1e6 * seconds / n_steps for name, seconds in spent.items()}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _whole_process(duration: float) -> float:
    """Best CPU seconds of ``run_system --headless --duration`` as a fresh process."""
    best = float("inf")
    for _ in range(_REPEATS):
        start = _children_cpu()
        subprocess.run(
            [sys.executable, "-c", _RUN_SYSTEM, "--headless", "--duration", str(duration)],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        best = min(best, _children_cpu() - start)
    return best


def _long_run(duration: float) -> dict[str, float]:
    """CPU seconds of a static controlled run, and its step cost early and late."""
    from fodiff_core.driver import run  # noqa: PLC0415
    from fodiff_core.scenario import PRESETS  # noqa: PLC0415

    scenario = PRESETS["static"]
    stamps: list[tuple[int, float]] = []
    start = time.process_time()
    run(
        scenario,
        duration,
        progress=lambda k, n: stamps.append((k, time.process_time())),
        progress_every=100,
    )
    wall = time.process_time() - start
    n_steps = stamps[-1][0]
    first = round(scenario.control.t_on / scenario.field.dt)
    tenth = n_steps // 10

    def cost(low: int, high: int) -> float:
        inside = [(k, t) for k, t in stamps if low <= k <= high]
        (k0, t0), (k1, t1) = inside[0], inside[-1]
        return 1e6 * (t1 - t0) / (k1 - k0)

    early, late = cost(first, first + tenth), cost(n_steps - tenth, n_steps)
    return {"wall": wall, "early_us": early, "late_us": late, "late/early": late / early}


def measure(long: bool) -> dict[str, Any]:
    """Every measurement of this tree, JSON-ready."""
    import fodiff_core  # noqa: PLC0415

    best: dict[str, float] = {}
    for _ in range(_REPEATS):
        for name, value in _breakdown(6.0).items():
            best[name] = min(best.get(name, float("inf")), value)
    return {
        "tree": str(Path(fodiff_core.__file__).resolve().parents[3]),
        "parts_us": best,
        "process_s": {str(d): _whole_process(d) for d in (0.2, 6.0, 24.0)},
        "long": _long_run(600.0) if long else None,
    }


def _against(tree: Path, long: bool) -> dict[str, Any]:
    """``measure`` on the packages of ``tree``, in a subprocess."""
    sources = [str(tree / "ros2_ws" / "src" / package) for package in _PACKAGES]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([*sources, os.environ.get("PYTHONPATH", "")]))
    command = [sys.executable, __file__, "--json"] + (["--long"] if long else [])
    output = subprocess.run(command, check=True, env=env, capture_output=True, text=True).stdout
    result: dict[str, Any] = json.loads(output)
    return result


def _table(results: list[dict[str, Any]]) -> str:
    """The markdown table of one or two trees, with the ratio and the issue's targets."""
    two = len(results) == 2
    head = (
        "| measurement | "
        + " | ".join(["before", "after", "before/after"] if two else ["this tree"])
        + " | target |"
    )
    lines = [head, "|---" * (head.count("|") - 1) + "|"]

    def row(name: str, values: list[float], unit: str, target: str = "") -> None:
        cells = [f"{value:.{1 if unit == 'us' else 2}f} {unit}" for value in values]
        if two:
            cells.append(f"{values[0] / values[1]:.2f}x")
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {target} |")

    parts = [result["parts_us"] for result in results]
    for name in parts[-1]:
        row(f"per step: {name}", [p[name] for p in parts], "us")
    targets = {"0.2": "", "6.0": "<= 0.8 s", "24.0": "<= 2.0 s"}
    for duration, target in targets.items():
        values = [result["process_s"][duration] for result in results]
        row(f"run_system --headless --duration {duration} (process, CPU)", values, "s", target)
    longs = [result["long"] for result in results if result["long"] is not None]
    if longs:
        mine = longs[-1]
        lines.append(
            f"| 600 s static controlled (in process, CPU) | {mine['wall']:.1f} s | | | <= 60 s |"
        )
        lines.append(
            f"| 600 s: step cost first tenth after t_on / last tenth | {mine['early_us']:.0f} us / "
            f"{mine['late_us']:.0f} us = {mine['late/early']:.2f} | | | <= 1.2 |"
        )
    return "\n".join(lines)


def main() -> None:
    """Measure this tree (and ``--against`` another) and print the table."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--against", type=Path, help="source tree to measure as 'before'")
    options.add_argument("--long", action="store_true", help="also the 600 s run (this tree)")
    options.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = options.parse_args()
    if args.json:
        print(json.dumps(measure(args.long)))
        return
    results = [_against(args.against, long=False)] if args.against else []
    results.append(measure(args.long))
    for result in results:
        print(f"tree: {result['tree']}")
    print(_table(results))


if __name__ == "__main__":
    main()
