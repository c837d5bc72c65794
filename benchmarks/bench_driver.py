"""Headless core speed: where a step's time goes, and the targets of issue 13, side by side.

Run (inside the environment, ``source scripts/env.sh``)::

    python benchmarks/bench_driver.py                       # this checkout
    python benchmarks/bench_driver.py --against /tmp/base   # and a checkout of another commit
    python benchmarks/bench_driver.py --long                # also the 600 s run (a minute or two)

The parts are timed inside ``fodiff_core.driver.run`` itself: for the run, the step objects'
methods are wrapped with a clock (``FieldStep.state`` and ``advance``: the field;
``CoordinatorStep.update``: the coverage; ``ActuatorBatch`` and ``ActuatorStep``'s
``control`` and ``advance``: the actuators, all robots at once in the batch the driver
steps), so the numbers are those of the loop the driver runs, whatever it holds. The rest of
the step (the recorder, the loop, the snapshots' hand-over) is "bookkeeping". The clock
starts at step 100, after the set-up. The coverage is also timed for 16 and 64 robots
(``scenario.swarm``, 2 s).

``--against`` measures the packages of another source tree (e.g. ``git worktree add --detach
/tmp/base main``) the same way; every measurement runs in a fresh subprocess, the two trees
alternately ``--repeat`` times, and the table shows the best of each, so both columns come
from one run on the same machine. Times are CPU seconds of the process
(``time.process_time``, and the children's user + system time for whole processes): on a
shared machine they vary far less than wall time, which another job's load stretches. Compare
the columns, not the absolute numbers of two days.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import functools
import gc
import json
import os
import resource
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any
from unittest import mock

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
# part -> (class in fodiff_core.system, methods); a class the tree lacks is left out
_PARTS: dict[str, tuple[tuple[str, tuple[str, ...]], ...]] = {
    "field": (("FieldStep", ("state", "advance")),),
    "coverage": (("CoordinatorStep", ("update",)),),
    "actuators": (
        ("ActuatorBatch", ("control", "advance")),
        ("ActuatorStep", ("control", "advance")),
    ),
}
_SWARMS = (16, 64)
_SET_UP_STEPS = 100  # the parts are timed from this step on
_COVERAGE_TARGET_US = 50.0  # the coordinator's share of a 4-robot step (issue 13)


def _clocked(spent: dict[str, float], part: str, method: Callable[..., Any]) -> Callable[..., Any]:
    """``method``, adding the CPU seconds of each call to ``spent[part]``.

    None of the timed methods calls another, so no time is counted twice.
    """
    clock = time.process_time

    @functools.wraps(method)
    def timed(*args: Any, **kwargs: Any) -> Any:
        start = clock()
        result = method(*args, **kwargs)
        spent[part] += clock() - start
        return result

    return timed


@contextlib.contextmanager
def _clocks() -> Iterator[dict[str, float]]:
    """CPU seconds of each part while the block runs (its classes' methods patched)."""
    from fodiff_core import system  # noqa: PLC0415  (the tree under test)

    spent = dict.fromkeys(_PARTS, 0.0)
    with contextlib.ExitStack() as patches:
        for part, classes in _PARTS.items():
            present = [(getattr(system, name, None), methods) for name, methods in classes]
            for cls, methods in (entry for entry in present if entry[0] is not None):
                for name in methods:
                    timed = _clocked(spent, part, getattr(cls, name))
                    patches.enter_context(mock.patch.object(cls, name, timed))
        yield spent


def _timed_run(count: int, duration: float) -> dict[str, float]:
    """Microseconds per step of each part over one ``driver.run`` of the static scenario.

    From step ``_SET_UP_STEPS`` on (the driver's progress call there starts the clock), so
    the set-up of the step objects is not counted.
    """
    from fodiff_core import driver  # noqa: PLC0415
    from fodiff_core.scenario import preset, swarm  # noqa: PLC0415

    static = preset("static")
    scenario = static if count == static.robots.count else swarm(static, count)
    warm = dataclasses.replace(scenario, run=dataclasses.replace(static.run, duration=0.02))
    driver.run(warm)
    started: list[tuple[float, dict[str, float]]] = []
    gc.collect()
    gc.freeze()  # earlier runs' objects would make the collector's passes dearer
    with _clocks() as spent:

        def start(step: int, n_steps: int) -> None:
            if not started:
                started.append((time.process_time(), dict(spent)))

        result = driver.run(scenario, duration, progress=start, progress_every=_SET_UP_STEPS)
        end = time.process_time()
    gc.unfreeze()
    begin, before = started[0]
    parts = {name: seconds - before[name] for name, seconds in spent.items()}
    parts["bookkeeping"] = end - begin - sum(parts.values())
    parts["step (all)"] = end - begin
    steps = result.n_steps - _SET_UP_STEPS
    return {name: 1e6 * seconds / steps for name, seconds in parts.items()}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _whole_process(duration: float) -> tuple[float, float]:
    """CPU and wall seconds of ``run_system --headless --duration`` as a fresh process."""
    start, wall = _children_cpu(), time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", _RUN_SYSTEM, "--headless", "--duration", str(duration)],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return _children_cpu() - start, time.perf_counter() - wall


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


def measure(what: str) -> dict[str, Any]:
    """One measurement of this process's tree, JSON-ready (``--json WHAT``)."""
    import fodiff_core  # noqa: PLC0415

    tree = str(Path(fodiff_core.__file__).resolve().parents[4])
    if what == "parts":
        swarms = {str(count): _timed_run(count, 2.0)["coverage"] for count in _SWARMS}
        return {"tree": tree, "parts_us": _timed_run(4, 6.0), "swarm_coverage_us": swarms}
    if what == "long":
        return {"tree": tree, "long": _long_run(600.0)}
    cpu, wall = _whole_process(float(what))
    return {"tree": tree, "process_s": {what: cpu}, "process_wall_s": {what: wall}}


def _subprocess(tree: Path | None, what: str) -> dict[str, Any]:
    """``measure(what)`` in a fresh interpreter, on the packages of ``tree`` (None: this one)."""
    env = dict(os.environ)
    if tree is not None:
        sources = [str(tree / "ros2_ws" / "src" / package) for package in _PACKAGES]
        env["PYTHONPATH"] = os.pathsep.join([*sources, env.get("PYTHONPATH", "")])
    command = [sys.executable, __file__, "--json", what]
    output = subprocess.run(command, check=True, env=env, capture_output=True, text=True).stdout
    result: dict[str, Any] = json.loads(output)
    return result


def _best(results: list[dict[str, Any]]) -> dict[str, Any]:
    """The smallest of each number over repeated measurements of one tree."""
    best: dict[str, Any] = {"tree": results[0]["tree"], "long": None}
    for result in results:
        for key in ("parts_us", "swarm_coverage_us", "process_s", "process_wall_s"):
            mine = best.setdefault(key, {})
            for name, value in result.get(key, {}).items():
                mine[name] = min(mine.get(name, float("inf")), value)
        if "long" in result:
            best["long"] = result["long"]
    return best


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
        target = f"<= {_COVERAGE_TARGET_US:.0f} us" if name == "coverage" else ""
        row(f"per step, 4 robots: {name}", [p[name] for p in parts], "us", target)
    for count in map(str, _SWARMS):
        values = [result["swarm_coverage_us"][count] for result in results]
        row(f"per step, {count} robots: coverage", values, "us", "<= before" if two else "")
    targets = {"0.2": "", "6.0": "<= 0.8 s", "24.0": "<= 2.0 s"}
    for duration, target in targets.items():
        values = [result["process_s"][duration] for result in results]
        row(f"run_system --headless --duration {duration} (process, CPU)", values, "s", target)
    for duration in targets:
        values = [result["process_wall_s"][duration] for result in results]
        row(f"run_system --headless --duration {duration} (process, wall)", values, "s")
    mine = results[-1]["long"]
    if mine is not None:
        lines.append(
            f"| 600 s static controlled (in process, CPU) | {mine['wall']:.1f} s | | | <= 60 s |"
        )
        lines.append(
            f"| 600 s: step cost first tenth after t_on / last tenth | {mine['early_us']:.0f} us / "
            f"{mine['late_us']:.0f} us = {mine['late/early']:.2f} | | | <= 1.2 |"
        )
    return "\n".join(lines)


def main() -> None:
    """Measure this tree (and ``--against`` another) alternately and print the table."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--against", type=Path, help="source tree to measure as 'before'")
    options.add_argument("--long", action="store_true", help="also the 600 s run (this tree)")
    options.add_argument("--repeat", type=int, default=3, help="rounds of every measurement")
    options.add_argument("--json", help=argparse.SUPPRESS)
    args = options.parse_args()
    if args.json:
        print(json.dumps(measure(args.json)))
        return
    trees: list[Path | None] = [args.against, None] if args.against else [None]
    runs: list[list[dict[str, Any]]] = [[] for _ in trees]
    for _ in range(args.repeat):
        for what in ("parts", "0.2", "6.0", "24.0"):
            for tree, results in zip(trees, runs, strict=True):
                results.append(_subprocess(tree, what))
    if args.long:
        runs[-1].append(_subprocess(None, "long"))
    best = [_best(results) for results in runs]
    for result in best:
        print(f"tree: {result['tree']}")
    print(_table(best))


if __name__ == "__main__":
    main()
