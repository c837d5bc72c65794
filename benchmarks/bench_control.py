"""Cost of the robots' control + advance per step, measured side by side in one run.

Three measurements, microseconds of CPU time per step (``time.process_time``), best of
``--repeat`` rounds, each round in a fresh interpreter:

- ``robot (1)``: one ``Robot`` (an actuator process's batch of one), SOE history.
- ``batch (4)``: one ``RobotBatch`` of 4 robots (the headless driver's), SOE history.
- ``bare integrals (4)``: the two FOPI integrals of 4 robots as two ``RLIntegral`` updates
  alone (checked samples), the floor the laws used to pay for their integrals.
- ``exact history, robot (1)``: as ``robot (1)`` with the exact full history.

Each runs 1500 steps (the paper's 6 s at dt = 0.004) of control on from step 0.

Run (inside the environment, ``source scripts/env.sh``)::

    python benchmarks/bench_control.py                       # this checkout
    python benchmarks/bench_control.py --against /tmp/base   # and another tree, alternately
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DT = 0.004
STEPS = 1500
ROBOTS = 4
STARTS = [(0.33, 0.33), (0.33, 0.66), (0.66, 0.33), (0.66, 0.66)]


def _robot_us(exact: bool) -> float:
    from fodiff_core.control import MotionGains, Robot, RobotParams, SprayGains  # noqa: PLC0415
    from fodiff_core.fractional import ExactHistory, SOEHistory  # noqa: PLC0415

    history = ExactHistory() if exact else SOEHistory()
    params = RobotParams(
        motion=MotionGains(history=history), spray=SprayGains(history=history), t_on=0.0
    )
    robot = Robot(params, DT, STARTS[0])
    start = time.process_time()
    for _ in range(STEPS):
        robot.move(robot.command(robot.t, (0.7, 0.6), 1.0, 0.05).motion)
    return 1e6 * (time.process_time() - start) / STEPS


def _batch_us() -> float:
    import numpy as np  # noqa: PLC0415
    from fodiff_core.control import MotionGains, RobotBatch, RobotParams, SprayGains  # noqa: PLC0415
    from fodiff_core.fractional import SOEHistory  # noqa: PLC0415

    history = SOEHistory()
    params = RobotParams(
        motion=MotionGains(history=history), spray=SprayGains(history=history), t_on=0.0
    )
    batch = RobotBatch(params, DT, STARTS)
    centroids = np.full((ROBOTS, 2), 0.5)
    masses, means = np.ones(ROBOTS), np.full(ROBOTS, 0.05)
    start = time.process_time()
    for _ in range(STEPS):
        batch.move(batch.command(batch.t, centroids, masses, means).motion)
    return 1e6 * (time.process_time() - start) / STEPS


def _bare_us() -> float:
    import numpy as np  # noqa: PLC0415
    from fodiff_core.fractional import IntegralSpec, SOEHistory, make_integral  # noqa: PLC0415

    motion = make_integral(IntegralSpec(0.9, history=SOEHistory()), DT, shape=(ROBOTS, 2))
    spray = make_integral(IntegralSpec(0.7, history=SOEHistory()), DT, shape=(ROBOTS,))
    error, mean = np.full((ROBOTS, 2), 0.2), np.full(ROBOTS, 0.05)
    start = time.process_time()
    for _ in range(STEPS):
        motion.advance(error)
        spray.advance(mean)
    return 1e6 * (time.process_time() - start) / STEPS


def measure() -> dict[str, float]:
    """One round of every measurement in this process (``--json``)."""
    return {
        "robot (1)": _robot_us(exact=False),
        f"batch ({ROBOTS})": _batch_us(),
        f"bare integrals ({ROBOTS})": _bare_us(),
        "exact history, robot (1)": _robot_us(exact=True),
    }


def _round(tree: Path | None) -> dict[str, float]:
    """``measure()`` in a fresh interpreter, on the packages of ``tree`` (None: this one)."""
    env = dict(os.environ)
    if tree is not None:
        env["PYTHONPATH"] = os.pathsep.join(
            [str(tree / "ros2_ws" / "src" / "fodiff_core"), env.get("PYTHONPATH", "")]
        )
    command = [sys.executable, __file__, "--json"]
    output = subprocess.run(command, check=True, env=env, capture_output=True, text=True).stdout
    result: dict[str, float] = json.loads(output)
    return result


def main() -> None:
    """Print the table: this tree, or ``--against`` and this tree with their ratio."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="source tree to measure as 'before'")
    parser.add_argument("--repeat", type=int, default=5, help="rounds of every measurement")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure()))
        return
    trees: list[Path | None] = [args.against.resolve(), None] if args.against else [None]
    best: list[dict[str, float]] = [{} for _ in trees]
    for _ in range(args.repeat):  # the trees alternately, so both see the same load
        for mine, tree in zip(best, trees, strict=True):
            for name, value in _round(tree).items():
                mine[name] = min(mine.get(name, float("inf")), value)
    two = len(trees) == 2
    print("| us per step (CPU) | " + ("before | after | before/after |" if two else "this tree |"))
    print("|---|---|---|---|" if two else "|---|---|")
    for name in best[-1]:
        values = [mine[name] for mine in best]
        cells = [f"{value:.1f}" for value in values]
        if two:
            cells.append(f"{values[0] / values[1]:.2f}x")
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
