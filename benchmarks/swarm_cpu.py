"""CPU time of a headless step for 4, 16 and 64 robots, and of one robot's ``ActuatorStep``
step (an actuator node's core between processes), printed as JSON (bench_swarm.py).

Imports only ``fodiff_core.driver``, ``fodiff_core.scenario`` and ``fodiff_core.system``, so
``bench_swarm.py --against`` can run it on the fodiff_core of another source tree.

    python benchmarks/swarm_cpu.py DURATION
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

from fodiff_core import driver
from fodiff_core.scenario import preset, swarm
from fodiff_core.system import ActuatorStep

COUNTS = (4, 16, 64)
ACTUATOR = "actuator_us"  # the JSON key of the ActuatorStep cost


def headless_cpu_ms(duration: float) -> dict[int, float]:
    """CPU milliseconds per headless step for each robot count (after a short warm-up run)."""
    static = preset("static")
    costs = {}
    for count in COUNTS:
        scenario = swarm(static, count)
        warm = dataclasses.replace(scenario, run=dataclasses.replace(static.run, duration=0.02))
        driver.run(warm)
        timed = dataclasses.replace(
            scenario, run=dataclasses.replace(static.run, duration=duration)
        )
        start = time.process_time()
        driver.run(timed)
        costs[count] = (time.process_time() - start) / timed.n_steps * 1e3
    return costs


def actuator_step_us(steps: int = 500, repeat: int = 7) -> float:
    """CPU microseconds of one ``ActuatorStep.control`` and ``advance``, best of ``repeat``.

    Robot 0 of the static scenario with control on from t = 0, on a fixed cell, over
    ``steps`` steps from a fresh robot (the exact history grows with the steps).
    """
    static = preset("static")
    scenario = dataclasses.replace(
        static, control=dataclasses.replace(static.control, t_on=0.0)
    )
    best = float("inf")
    for _ in range(repeat):
        actuator = ActuatorStep(scenario, 0)
        start = time.process_time()
        for k in range(steps):
            actuator.control(k, (0.5, 0.5), 1.0, 0.05)
            actuator.advance()
        best = min(best, time.process_time() - start)
    return best / steps * 1e6


if __name__ == "__main__":
    costs = {str(count): cost for count, cost in headless_cpu_ms(float(sys.argv[1])).items()}
    print(json.dumps({**costs, ACTUATOR: actuator_step_us()}))
