"""Tuning the FOPI gains (and orders) by differential evolution, evaluated on a Dask client.

The objective of a controller is the integral of the amount from t_on to T
(:func:`fodiff_experiments.metrics.amount_integral`) of one headless run; lower is better.
``scipy.optimize.differential_evolution`` evaluates each generation's population through
``workers=ClientMap(client)``, so the same cluster that runs sweeps runs the tuning.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from distributed import Client
from fodiff_core import driver
from fodiff_core.scenario import ParamValue, Scenario
from scipy.optimize import differential_evolution

from fodiff_experiments.metrics import amount_integral
from fodiff_experiments.points import with_parameters


@dataclass(frozen=True)
class Knob:
    """A tuned scenario parameter and its bounds."""

    key: str
    low: float
    high: float


@dataclass(frozen=True)
class TuningProblem:
    """Minimise the amount's integral over ``knobs``; ``fixed`` parameters hold throughout.

    Callable on a vector of knob values (what differential evolution evaluates); picklable,
    so Dask workers can run it.
    """

    base: Scenario
    knobs: tuple[Knob, ...]
    fixed: tuple[tuple[str, ParamValue], ...] = ()

    @property
    def bounds(self) -> list[tuple[float, float]]:
        """The knobs' bounds, in order."""
        return [(knob.low, knob.high) for knob in self.knobs]

    def changes(self, x: Sequence[float]) -> dict[str, ParamValue]:
        """The fixed parameters and the knobs at ``x``, by dotted name."""
        knobs = {knob.key: float(value) for knob, value in zip(self.knobs, x, strict=True)}
        return {**dict(self.fixed), **knobs}

    def scenario(self, x: Sequence[float]) -> Scenario:
        """The base scenario with the controller at ``x``."""
        return with_parameters(self.base, self.changes(x))

    def __call__(self, x: Sequence[float]) -> float:
        """The objective at ``x``; a run that produced no finite amount counts as infinite."""
        value = amount_integral(driver.run(self.scenario(x)))
        return value if math.isfinite(value) else math.inf


@dataclass(frozen=True)
class ClientMap:
    """A map-like callable over a Dask client, for ``differential_evolution(workers=...)``."""

    client: Client

    def __call__(self, func: Callable[[Any], float], iterable: Iterable[Any]) -> list[float]:
        futures = self.client.map(func, list(iterable), pure=False)
        return list(self.client.gather(futures))


@dataclass(frozen=True)
class TuningResult:
    """The optimum found, what it cost, and where the search started."""

    parameters: dict[str, ParamValue]
    objective: float
    start_objective: float
    evaluations: int
    generations: int
    wall_seconds: float


def tune(
    problem: TuningProblem,
    client: Client,
    *,
    population: int,
    generations: int,
    seed: int,
    start: Sequence[float] | None = None,
) -> TuningResult:
    """Run differential evolution on ``problem``, evaluating populations on ``client``.

    Args:
        problem: What to tune.
        client: The Dask client whose workers evaluate the population.
        population: Members per generation (rounded up to a multiple of the knob count;
            scipy makes it at least 5).
        generations: Generations after the initial population (``maxiter``); the search
            runs all of them (``tol = 0``), so evaluations = population x (generations + 1).
        seed: The random seed (same seed, same search).
        start: A member of the initial population (e.g. the paper's gains); its objective
            is reported as ``start_objective``.
    """
    dimensions = len(problem.knobs)
    clock = time.perf_counter()
    found = differential_evolution(
        problem,
        problem.bounds,
        popsize=max(1, math.ceil(population / dimensions)),
        maxiter=generations,
        tol=0.0,
        atol=0.0,
        seed=seed,
        polish=False,
        init="latinhypercube",
        updating="deferred",
        workers=ClientMap(client),
        x0=None if start is None else np.asarray(start, dtype=float),
    )
    wall = time.perf_counter() - clock
    start_objective = (
        math.nan if start is None else float(ClientMap(client)(problem, [list(start)])[0])
    )
    return TuningResult(
        parameters=problem.changes(found.x),
        objective=float(found.fun),
        start_objective=start_objective,
        evaluations=int(found.nfev),
        generations=int(found.nit),
        wall_seconds=wall,
    )
