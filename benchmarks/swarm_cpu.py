"""CPU time of a headless step for 4, 16 and 64 robots, printed as JSON (bench_swarm.py).

Imports only ``fodiff_core.driver`` and ``fodiff_core.scenario``, so ``bench_swarm.py
--against`` can run it on the fodiff_core of another source tree.

    python benchmarks/swarm_cpu.py DURATION
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

from fodiff_core import driver
from fodiff_core.scenario import preset, swarm

COUNTS = (4, 16, 64)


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


if __name__ == "__main__":
    print(json.dumps(headless_cpu_ms(float(sys.argv[1]))))
