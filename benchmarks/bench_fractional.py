"""Cost per step of the fractional operators: SOE history stays flat, exact history grows.

Run: .venv/bin/python benchmarks/bench_fractional.py   (prints; not a test)

Measures the mean wall time of a block of steps (memory() + update(), as the PDE solver
calls them) at step ~1,000 and ~100,000 for the SOE history on a (31, 31) array, and the
exact history next to it at steps ~1,000 and ~3,000, all in one run on this machine.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

# one BLAS thread: on the 2 shared cores, threaded gemv contends with the other processes
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros2_ws" / "src" / "fodiff_core"))

from fodiff_core.fractional import (
    CaputoL1,
    ExactHistory,
    IntegralSpec,
    SOEHistory,
    make_integral,
)

SHAPE = (31, 31)
DT = 0.004
BLOCK = 100
REPEATS = 5


def caputo_stepper(history: ExactHistory | SOEHistory) -> Callable[[], None]:
    """One PDE-like step: memory(), a fake implicit solve, update()."""
    operator = CaputoL1(0.7, DT, 1.0, SHAPE, history)
    rng = np.random.default_rng(0)
    operator.update(rng.random(SHAPE))
    sample = rng.random(SHAPE)

    def step() -> None:
        operator.update((operator.memory() + sample) / (operator.c0 + 1.0))

    return step


def integral_stepper(history: ExactHistory | SOEHistory) -> Callable[[], None]:
    """One controller step: a 2-vector sample into an order-0.9 RL integral."""
    operator = make_integral(IntegralSpec(0.9, "trapezoid", history), DT, (2,))
    sample = np.array([0.3, -0.2])

    def step() -> None:
        operator.update(sample)

    return step


def cost_at(step: Callable[[], None], targets: tuple[int, ...]) -> list[float]:
    """Seconds per step near each target step: the best of REPEATS blocks of BLOCK steps.

    The best block filters out the noise of other processes on the shared cores.
    """
    costs, done = [], 0
    for target in targets:
        while done < target - BLOCK * REPEATS:
            step()
            done += 1
        blocks = []
        for _ in range(REPEATS):
            start = time.perf_counter()
            for _ in range(BLOCK):
                step()
            blocks.append((time.perf_counter() - start) / BLOCK)
        costs.append(min(blocks))
        done += BLOCK * REPEATS
    return costs


def main() -> None:
    """Print per-step costs and their ratios."""
    soe = SOEHistory(tolerance=1e-9, t_max=1e4)
    print(f"tempered Caputo L1, alpha = 0.7, lam = 1, dt = {DT}, shape {SHAPE}")
    soe_1k, soe_100k = cost_at(caputo_stepper(soe), (1_000, 100_000))
    print(f"  SOE   step 1,000: {soe_1k * 1e6:8.1f} us   step 100,000: {soe_100k * 1e6:8.1f} us"
          f"   ratio {soe_100k / soe_1k:5.2f} (must be < 2)")
    exact_1k, exact_3k = cost_at(caputo_stepper(ExactHistory()), (1_000, 3_000))
    print(f"  exact step 1,000: {exact_1k * 1e6:8.1f} us   step   3,000: {exact_3k * 1e6:8.1f} us"
          f"   ratio {exact_3k / exact_1k:5.2f} (grows ~ n)")
    extrapolated = exact_3k * 100 / 3 / soe_100k
    print(f"  exact / SOE at step 1,000: {exact_1k / soe_1k:6.2f}   at step 3,000: "
          f"{exact_3k / soe_1k:6.2f}   extrapolated to 100,000: {extrapolated:8.1f}")

    print("RL integral, order 0.9, trapezoid, shape (2,)")
    soe_1k, soe_100k = cost_at(integral_stepper(soe), (1_000, 100_000))
    exact_1k, exact_3k = cost_at(integral_stepper(ExactHistory()), (1_000, 3_000))
    print(f"  SOE   step 1,000: {soe_1k * 1e6:8.1f} us   step 100,000: {soe_100k * 1e6:8.1f} us"
          f"   ratio {soe_100k / soe_1k:5.2f}")
    print(f"  exact step 1,000: {exact_1k * 1e6:8.1f} us   step   3,000: {exact_3k * 1e6:8.1f} us"
          f"   ratio {exact_3k / exact_1k:5.2f}")


if __name__ == "__main__":
    main()
