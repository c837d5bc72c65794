"""Speed of the field solver (fodiff_core.pde), measured side by side in one run.

0. The field's share of the headless step (``FieldStep.state`` + ``advance``: sources,
   sprays, the implicit solve, the history update, sensors and metrics), CPU time per step
   over the 6 s static and moving controlled scenarios (4 robots), replaying the spray
   commands of a driver run. With ``--against TREE`` the same replay runs on the packages
   of another checkout (e.g. ``git worktree add /tmp/field_base main``) in a subprocess,
   interleaved, and both columns are printed. Target: at most 80 us a step.
1. The 6 s static scenario (uncontrolled, 1500 steps, 31x31 nodes): FieldSolver against
   a plain full-history numpy loop of the same L1 scheme (dense sum over the whole
   history every step, the matrix factorised once). Target: at least 3x faster.
2. A 600 s uncontrolled run (150,000 steps, 29x29 sensors) with the SOE history: wall
   time (target < 60 s) and peak resident memory (target < 500 MB).
3. In that run, the cost per step around step 100,000 against around step 1,000
   (target: within 2x, i.e. O(1) work per step).

Run from the repository root, inside the environment (``source scripts/env.sh``):
    python benchmarks/bench_field.py [--against TREE] [--long-steps N] [--step-only]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from fodiff_core.fractional import SOEHistory
from fodiff_core.pde import FieldModel, FieldSolver, PointSource, bilinear_weights, flux_matrix
from scipy.sparse.linalg import splu

STATIC_STEPS = 1500
BLOCK = 1000
STEP_SCENARIOS = ("static", "moving")
_REPLAYS = 5


def _recorded_commands(name: str) -> list[list[tuple[int, tuple[float, float], float]]]:
    """Each step's spray commands ``(robot id, position, rate)`` of a 6 s driver run."""
    from fodiff_core.driver import run  # noqa: PLC0415  (the tree under test)
    from fodiff_core.scenario import PRESETS  # noqa: PLC0415

    result = run(PRESETS[name], STATIC_STEPS * PRESETS[name].field.dt)
    robots = range(result.positions.shape[1])
    return [
        [
            (
                i,
                (float(result.positions[k, i, 0]), float(result.positions[k, i, 1])),
                float(result.spray_rates[k, i]),
            )
            for i in robots
        ]
        for k in range(STATIC_STEPS)
    ]


def field_step_costs(
    commands: dict[str, list[list[tuple[int, tuple[float, float], float]]]],
) -> dict[str, float]:
    """Best CPU microseconds a step of ``FieldStep.state`` + ``advance``, per scenario."""
    from fodiff_core.scenario import PRESETS  # noqa: PLC0415
    from fodiff_core.system import FieldStep, SprayCommandData  # noqa: PLC0415

    costs = {}
    for name, steps in commands.items():
        sprays = [
            [SprayCommandData(step=k, robot_id=i, position=p, rate=r) for i, p, r in row]
            for k, row in enumerate(steps)
        ]
        best = float("inf")
        for _ in range(_REPLAYS):
            field = FieldStep(PRESETS[name], len(sprays))
            start = time.process_time()
            for row in sprays:
                field.state()
                field.advance(row)
            field.state()
            best = min(best, time.process_time() - start)
        costs[name] = 1e6 * best / len(sprays)
    return costs


def _against(tree: Path, commands: dict[str, object]) -> dict[str, float]:
    """``field_step_costs`` on the packages of another source tree, in a subprocess."""
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join(
            [str(tree / "ros2_ws" / "src" / "fodiff_core"), os.environ.get("PYTHONPATH", "")]
        ),
    )
    output = subprocess.run(
        [sys.executable, __file__, "--step-json"],
        input=json.dumps(commands),
        env=env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    result: dict[str, float] = json.loads(output)
    return result


def field_step(against: Path | None) -> None:
    """[0]: this tree's field step and, with ``against``, the other tree's, interleaved."""
    commands = {name: _recorded_commands(name) for name in STEP_SCENARIOS}
    mine: dict[str, list[float]] = {name: [] for name in STEP_SCENARIOS}
    theirs: dict[str, list[float]] = {name: [] for name in STEP_SCENARIOS}
    for _ in range(2):  # interleaved rounds: the best of each side
        for name, cost in field_step_costs(commands).items():
            mine[name].append(cost)
        if against is not None:
            for name, cost in _against(against, dict(commands)).items():
                theirs[name].append(cost)
    print(
        f"[0] field share of the headless step (FieldStep.state + advance), CPU us/step, "
        f"{STATIC_STEPS} steps, best of {2 * _REPLAYS}"
    )
    for name in STEP_SCENARIOS:
        now = min(mine[name])
        line = f"    {name:7s} this tree {now:6.1f} us"
        if against is not None:
            before = min(theirs[name])
            line += f"   {against}: {before:6.1f} us   ratio {before / now:4.2f}x"
        print(line + f"   target <= 80 us: {'met' if now <= 80 else 'NOT met'}")


def plain_l1(model: FieldModel, steps: int) -> np.ndarray:
    """The same scheme, written plainly: full history, dense weighted sum at every step.

    D phi(t_{n+1}) = c0 [phi_{n+1} - sum_{m=1}^{n} (b_{m-1} - b_m) e^{-lam m dt} phi_{n+1-m}
                         - b_n e^{-lam (n+1) dt} phi_0],   b_j = (j+1)^{1-a} - j^{1-a}.
    """
    grid, dt, alpha, lam = model.grid, model.dt, model.alpha, model.lam
    weights = grid.node_weights().ravel()
    c0 = dt ** (-alpha) / math.gamma(2 - alpha)
    solve = splu(sp.csc_matrix(sp.diags(c0 * weights) - model.k * flux_matrix(grid))).solve
    j = np.arange(steps + 1.0)
    b = (j + 1) ** (1 - alpha) - j ** (1 - alpha)
    lagged = np.zeros(steps + 1)
    lagged[1:] = (b[:-1] - b[1:]) * np.exp(-lam * dt * j[1:])  # weight of lag m
    history = np.zeros((steps + 1, weights.size))
    source = PointSource()
    indices, shares = bilinear_weights(grid, *source.path.position(0.0))
    for n in range(steps):
        memory = lagged[1 : n + 1] @ history[n:0:-1]
        memory += b[n] * math.exp(-lam * (n + 1) * dt) * history[0]
        inflow = np.zeros(weights.size)
        inflow[indices] = source.strength.value((n + 1) * dt) * shares
        history[n + 1] = solve(c0 * weights * memory + inflow)
    return history[steps].reshape(grid.shape)


def timed_solver(model: FieldModel, steps: int) -> tuple[float, np.ndarray]:
    solver = FieldSolver(model, [PointSource()])
    start = time.perf_counter()
    for _ in range(steps):
        solver.advance()
    return time.perf_counter() - start, solver.phi.copy()


def static_scenario() -> None:
    exact_model = FieldModel()  # paper defaults, 31x31 nodes, exact history
    soe_model = FieldModel(history=SOEHistory())
    start = time.perf_counter()
    reference = plain_l1(exact_model, STATIC_STEPS)
    plain = time.perf_counter() - start
    exact, phi_exact = timed_solver(exact_model, STATIC_STEPS)
    soe, phi_soe = timed_solver(soe_model, STATIC_STEPS)
    scale = float(np.abs(reference).max())
    print(f"[1] 6 s static scenario, {STATIC_STEPS} steps, 31x31 nodes")
    print(f"    plain full-history loop   {plain:7.3f} s")
    print(
        f"    FieldSolver ExactHistory  {exact:7.3f} s   speed-up {plain / exact:5.2f}x   "
        f"max rel diff {np.abs(phi_exact - reference).max() / scale:.1e}"
    )
    print(
        f"    FieldSolver SOEHistory    {soe:7.3f} s   speed-up {plain / soe:5.2f}x   "
        f"max rel diff {np.abs(phi_soe - reference).max() / scale:.1e}"
    )
    verdict = "met" if plain / soe >= 3.0 else "NOT met"
    print(f"    target >= 3x (SOE): {verdict}")


def long_run(steps: int) -> None:
    model = FieldModel(history=SOEHistory(t_max=max(1e4, 2 * steps * 0.004)))
    solver = FieldSolver(model, [PointSource()])
    late_block = min(100_000, steps - BLOCK)
    block_times: dict[int, float] = {}
    start = time.perf_counter()
    block_start = start
    for step in range(steps):
        if step in (BLOCK, late_block):
            block_start = time.perf_counter()
        solver.advance()
        if step + 1 in (2 * BLOCK, late_block + BLOCK):
            block_times[step + 1 - BLOCK] = time.perf_counter() - block_start
    wall = time.perf_counter() - start
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    early, late = block_times[BLOCK], block_times[late_block]
    print(
        f"[2] uncontrolled run, {steps} steps ({steps * model.dt:.0f} s), SOE history, "
        f"29x29 sensors"
    )
    print(
        f"    wall time {wall:7.2f} s ({wall / steps * 1e6:.0f} us/step), target < 60 s: "
        f"{'met' if wall < 60 else 'NOT met'}"
    )
    print(
        f"    peak RSS  {peak_mb:7.1f} MB (whole process), target < 500 MB: "
        f"{'met' if peak_mb < 500 else 'NOT met'}"
    )
    print(f"    amount at the end {solver.metrics().amount:.3e}")
    print(
        f"[3] cost per step, {BLOCK}-step blocks: at step {BLOCK} "
        f"{early / BLOCK * 1e6:.0f} us, at step {late_block} {late / BLOCK * 1e6:.0f} us, "
        f"ratio {late / early:.2f}, target within 2x: "
        f"{'met' if late / early <= 2.0 else 'NOT met'}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--long-steps",
        type=int,
        default=150_000,
        help="steps of the long run (default 150000 = 600 s)",
    )
    parser.add_argument(
        "--against",
        type=Path,
        default=None,
        help="another checkout whose field step [0] is measured beside this one",
    )
    parser.add_argument("--step-only", action="store_true", help="measure [0] only")
    parser.add_argument("--step-json", action="store_true", help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.step_json:  # the --against subprocess: commands in, costs out
        commands = json.loads(sys.stdin.read())
        decoded = {
            name: [[(i, (p[0], p[1]), r) for i, p, r in row] for row in steps]
            for name, steps in commands.items()
        }
        sys.stdout.write(json.dumps(field_step_costs(decoded)))
        return
    field_step(arguments.against)
    if arguments.step_only:
        return
    static_scenario()
    long_run(arguments.long_steps)


if __name__ == "__main__":
    main()
