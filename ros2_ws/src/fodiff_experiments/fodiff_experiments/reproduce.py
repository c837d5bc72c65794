"""``reproduce_paper``: run every experiment of docs/results.md on one Dask client and write it.

    python scripts/reproduce_paper.py [--budget 36] [--work DIR]

Stages: the sweeps of :mod:`fodiff_experiments.experiments` (Tables 1-2, Figs. 2, 4-10, the
free choices), the robot paths (Figs. 1, 3), four tunings (each scenario, integer and
fractional orders) and the tuned controllers on perturbed models. Sweep and robustness
points are stored in ``--work`` (default: a temporary folder), so a run given the same
folder again reuses them.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from distributed import Client
from fodiff_core.coverage import cell_polygons, lloyd
from fodiff_core.errors import ParameterError
from fodiff_core.pde import Grid
from fodiff_core.scenario import ParamValue, preset

from fodiff_experiments.engine import default_workers, open_client, run_sweep
from fodiff_experiments.experiments import ALL
from fodiff_experiments.points import Point, make_point, with_parameters
from fodiff_experiments.robustness import Perturbation, perturbations
from fodiff_experiments.runner import PointDocument
from fodiff_experiments.store import SweepStore
from fodiff_experiments.trajectory import Paths, paths
from fodiff_experiments.tuning import Knob, TuningProblem, TuningResult, tune

SCENARIOS = ("static", "moving")
CAPACITY = 1.0
"""Neutraliser per robot (``spray.capacity``) of every tuned controller."""
GAINS = (
    Knob("motion.hp", 0.0, 20.0),
    Knob("motion.hi", 0.0, 5.0),
    Knob("spray.hpr", 0.0, 40.0),
    Knob("spray.hir", 0.0, 60.0),
)
ORDERS = (Knob("motion.beta", 0.1, 1.0), Knob("spray.gamma", 0.1, 1.0))
POPULATION = 12
CVT_POINTS = 20
CVT_SEED = 20


@dataclass
class Tuned:
    """A tuned controller and its objective on each perturbed model."""

    scenario: str
    orders: str  # "integer" | "fractional"
    problem: TuningProblem
    result: TuningResult
    robustness: list[tuple[Perturbation, float]] = field(default_factory=list)


@dataclass
class Reproduction:
    """Everything results.md reports."""

    sweeps: dict[str, list[tuple[ParamValue, PointDocument]]]
    paths: Paths
    cvt: tuple[np.ndarray, np.ndarray, list[np.ndarray]]
    tuned: list[Tuned]
    budget: int
    seed: int
    workers: str
    stage_seconds: dict[str, float]


def tuning_problems(name: str) -> list[tuple[str, TuningProblem, list[float]]]:
    """The integer- and fractional-order problems of a preset, each with the paper's start."""
    base = with_parameters(preset(name), {"spray.capacity": CAPACITY})
    start = [base.motion.hp, base.motion.hi, base.spray.hpr, base.spray.hir]
    integer = TuningProblem(base, GAINS, fixed=(("motion.beta", 1.0), ("spray.gamma", 1.0)))
    fractional = TuningProblem(base, GAINS + ORDERS)
    return [
        ("integer", integer, start),
        ("fractional", fractional, [*start, base.motion.beta, base.spray.gamma]),
    ]


def cvt_example() -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """Fig. 1(a): Lloyd's CVT of 20 random points for the density e^{-8(x-.3)^2-8(y-.3)^2}."""
    grid = Grid()
    sensors = grid.sensor_positions()
    density = np.exp(-8 * (sensors[:, 0] - 0.3) ** 2 - 8 * (sensors[:, 1] - 0.3) ** 2)
    start = np.random.default_rng(CVT_SEED).uniform(0.02, 0.98, size=(CVT_POINTS, 2))
    result = lloyd(sensors, density, grid.hx * grid.hy, start, tol=1e-6)
    return start, result.generators, cell_polygons(result.generators)


def run_points(points: Sequence[Point], store: SweepStore, client: Client) -> None:
    """Run the points not stored yet; stop on a failed one (the reproduction needs all)."""
    outcome = run_sweep(list({p.key: p for p in points}.values()), store, client,
                        stream=sys.stderr)
    if outcome.failures:
        raise RuntimeError(
            "; ".join(f"{point.label()}: {reason}" for point, reason in outcome.failures)
        )


def robustness_points(tuned: Tuned) -> list[tuple[Perturbation, Point]]:
    """The tuned controller on every perturbation of its nominal model."""
    nominal = tuned.problem.base
    return [
        (item, make_point(nominal, {**tuned.result.parameters, **item.changes}))
        for item in perturbations(nominal)
    ]


def reproduce(
    client: Client, store: SweepStore, *, budget: int, seed: int, workers: str
) -> Reproduction:
    """Run every stage on ``client``; sweep points go to ``store``."""
    seconds: dict[str, float] = {}
    clock = time.perf_counter()
    planned = {experiment.name: experiment.points() for experiment in ALL}
    unique = {point.key for items in planned.values() for _, point in items}
    say(f"sweeps: {len(unique)} points of {len(ALL)} sweeps")
    run_points([point for items in planned.values() for _, point in items], store, client)
    sweeps = {
        name: [(value, store.read(point)) for value, point in items]
        for name, items in planned.items()
    }
    path_future = client.submit(paths, preset("static"))
    seconds["sweeps"] = time.perf_counter() - clock
    clock = time.perf_counter()
    generations = max(1, budget // POPULATION - 1)
    tuned = []
    for name in SCENARIOS:
        for orders, problem, start in tuning_problems(name):
            say(f"tuning {name}, {orders} orders: {POPULATION} x {generations + 1} evaluations")
            result = tune(problem, client, population=POPULATION, generations=generations,
                          seed=seed, start=start)
            say(f"  objective {result.start_objective:.4f} -> {result.objective:.4f} in "
                f"{result.wall_seconds:.0f} s")
            tuned.append(Tuned(name, orders, problem, result))
    seconds["tuning"] = time.perf_counter() - clock
    clock = time.perf_counter()
    perturbed = [(item, robustness_points(item)) for item in tuned]
    say(f"robustness: {sum(len(points) for _, points in perturbed)} runs")
    run_points([point for _, pairs in perturbed for _, point in pairs], store, client)
    for item, pairs in perturbed:
        item.robustness = [
            (perturbation, store.read(point)["summary"]["amount_integral"])
            for perturbation, point in pairs
        ]
    seconds["robustness"] = time.perf_counter() - clock
    return Reproduction(
        sweeps=sweeps, paths=path_future.result(), cvt=cvt_example(), tuned=tuned,
        budget=budget, seed=seed, workers=workers, stage_seconds=seconds,
    )


def say(text: str) -> None:
    """A progress message on stderr."""
    print(f"reproduce_paper: {text}", file=sys.stderr, flush=True)


def parser() -> argparse.ArgumentParser:
    """The reproduce_paper command line."""
    root = Path(__file__).resolve().parents[4]
    result = argparse.ArgumentParser(
        prog="reproduce_paper.py",
        description="Regenerate docs/results.md and its figures: the paper's tables, "
        "figures and claims, FO against IO tuning and robustness.",
    )
    result.add_argument("--docs", type=Path, default=root / "docs",
                        help="folder of results.md and results/ (default: the repository's docs)")
    result.add_argument("--work", type=Path,
                        help="keep the sweep points here and reuse them (default: a temporary "
                        "folder)")
    result.add_argument("--budget", type=int, default=36,
                        help="objective evaluations per tuning, at least 24 (default 36)")
    result.add_argument("--seed", type=int, default=1, help="seed of the tunings (default 1)")
    cluster = result.add_mutually_exclusive_group()
    cluster.add_argument("--workers", type=int, help="local Dask workers (default: one per CPU)")
    cluster.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                         help="run on this existing Dask cluster")
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv``; return the exit code."""
    from fodiff_experiments.results_doc import write_results  # noqa: PLC0415 (matplotlib)

    options = parser().parse_args(argv)
    if options.budget < 2 * POPULATION:
        print(f"reproduce_paper: --budget = {options.budget} must be at least "
              f"{2 * POPULATION} (two generations of {POPULATION})", file=sys.stderr)
        return 2
    started = time.perf_counter()
    workers = options.scheduler or f"local cluster of {options.workers or default_workers()}"
    with tempfile.TemporaryDirectory() as scratch:
        store = SweepStore(options.work or scratch)
        try:
            with open_client(options.workers, options.scheduler) as client:
                reproduction = reproduce(
                    client, store, budget=options.budget, seed=options.seed, workers=workers
                )
        except KeyboardInterrupt:
            print("\nreproduce_paper: interrupted", file=sys.stderr)
            return 130
        except (ParameterError, RuntimeError) as err:
            print(f"reproduce_paper: {err}", file=sys.stderr)
            return 1
    reproduction.stage_seconds["total"] = time.perf_counter() - started
    path = write_results(reproduction, options.docs, argv=sys.argv[1:] if argv is None else argv)
    total = time.perf_counter() - started
    print(f"reproduce_paper: wrote {path} in {total:.0f} s ({total / 60:.1f} min)")
    return 0

