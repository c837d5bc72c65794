"""Headless driver speed: steps per second, exact vs SOE history, and where the time goes.

Run: .venv/bin/python benchmarks/bench_driver.py [duration_s]. Prints ratios measured side by
side in one run (the machine is shared; absolute numbers vary).
"""

from __future__ import annotations

import dataclasses
import sys
import time

from fodiff_core.driver import run
from fodiff_core.scenario import PRESETS, Scenario
from fodiff_core.system import ActuatorStep, CoordinatorStep, FieldStep


def _with_history(scenario: Scenario, history: str) -> Scenario:
    return dataclasses.replace(scenario, field=dataclasses.replace(scenario.field, history=history))


def _rate(scenario: Scenario, duration: float) -> float:
    start = time.perf_counter()
    result = run(scenario, duration)
    return result.n_steps / (time.perf_counter() - start)


def _breakdown(scenario: Scenario, duration: float) -> dict[str, float]:
    """Seconds spent in each step object over a run (same call order as the driver)."""
    field, coordinator = FieldStep(scenario), CoordinatorStep(scenario)
    actuators = [ActuatorStep(scenario, i) for i in range(scenario.robots.count)]
    robots = [actuator.state() for actuator in actuators]
    spent = {"field": 0.0, "coordinator": 0.0, "actuators": 0.0}
    n_steps = round(duration / scenario.field.dt)
    for k in range(n_steps):
        tick = time.perf_counter()
        snapshot = field.state()
        tock = time.perf_counter()
        spent["field"] += tock - tick
        coverage = coordinator.update(k, snapshot.sensors, {r.robot_id: r.position for r in robots})
        tick = time.perf_counter()
        spent["coordinator"] += tick - tock
        commands = []
        for actuator in actuators:
            cell = coverage.cell(actuator.robot_id)
            commands.append(actuator.control(k, cell.centroid, cell.mass, cell.mean))
        robots = [actuator.advance() for actuator in actuators]
        tock = time.perf_counter()
        spent["actuators"] += tock - tick
        field.advance(commands)
        spent["field"] += time.perf_counter() - tock
    return spent


def main() -> None:
    """Print steps/s for both history modes and the time share of each step object."""
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6.0
    static = PRESETS["static"]
    exact = _rate(_with_history(static, "exact"), duration)
    soe = _rate(_with_history(static, "soe"), duration)
    print(
        f"static, {duration} s: exact history {exact:.0f} steps/s, SOE {soe:.0f} steps/s, "
        f"SOE/exact = {soe / exact:.2f}"
    )
    spent = _breakdown(static, duration)
    total = sum(spent.values())
    shares = ", ".join(f"{name} {seconds / total:.0%}" for name, seconds in spent.items())
    print(f"time per step object: {shares}")


if __name__ == "__main__":
    main()
