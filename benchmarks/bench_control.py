"""Cost of one robot's control + advance per step, measured side by side in one run.

For the exact and the SOE integral history, over runs of 1500 steps (the paper's 6 s at
dt = 0.004) to 24,000 steps (96 s): microseconds per robot step, the exact/SOE ratio, and
the robot step against its two bare integral updates (the control layer's own overhead).

Run from the repository root:
    PYTHONPATH=ros2_ws/src/fodiff_core .venv/bin/python benchmarks/bench_control.py
"""

from __future__ import annotations

import time

import numpy as np
from fodiff_core.control import MotionGains, Robot, RobotParams, SprayGains
from fodiff_core.fractional import (
    ExactHistory,
    HistoryMode,
    IntegralSpec,
    SOEHistory,
    make_integral,
)

DT = 0.004


def _robot_seconds(history: HistoryMode, steps: int) -> float:
    params = RobotParams(
        motion=MotionGains(history=history), spray=SprayGains(history=history), t_on=0.0
    )
    robot = Robot(params, DT, (0.33, 0.33))
    start = time.perf_counter()
    for _ in range(steps):
        robot.advance(robot.control(robot.t, (0.7, 0.6), 1.0, 0.05).motion)
    return time.perf_counter() - start


def _bare_seconds(history: HistoryMode, steps: int) -> float:
    motion = make_integral(IntegralSpec(0.9, history=history), DT, shape=(2,))
    spray = make_integral(IntegralSpec(0.7, history=history), DT)
    error = np.array([0.37, 0.27])
    start = time.perf_counter()
    for _ in range(steps):
        motion.update(error)
        spray.update(0.05)
    return time.perf_counter() - start


def main() -> None:
    """Print the per-step costs and their ratios."""
    print(f"{'steps':>6} {'exact us':>9} {'soe us':>8} {'exact/soe':>10} {'soe robot/bare':>15}")
    for steps in (1500, 6000, 24000):
        exact = _robot_seconds(ExactHistory(), steps)
        soe = _robot_seconds(SOEHistory(), steps)
        bare = _bare_seconds(SOEHistory(), steps)
        print(
            f"{steps:>6} {exact / steps * 1e6:>9.1f} {soe / steps * 1e6:>8.1f}"
            f" {exact / soe:>10.2f} {soe / bare:>15.2f}"
        )


if __name__ == "__main__":
    main()
