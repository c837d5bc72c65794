"""What a sweep tabulates per point: the amount at chosen times, its integral, the spray."""

from __future__ import annotations

from typing import TypedDict

import numpy as np
from fodiff_core.driver import RunResult
from fodiff_core.scenario import steps_in

CHECK_TIMES = (2.0, 3.0, 4.0)
"""Times (s) at which summary.csv reports the amount."""


class PointSummary(TypedDict):
    """One row of summary.csv (without the point's parameters)."""

    final_amount: float
    amount_2s: float | None
    amount_3s: float | None
    amount_4s: float | None
    amount_integral: float
    sprayed: float
    wasted: float


def amount_integral(result: RunResult) -> float:
    """Integral of the amount from t_on to T (trapezoid rule on the steps); 0 if T <= t_on.

    The tuning objective: the less pollutant over the controlled part of the run, the better.
    """
    scenario = result.scenario
    start = min(scenario.control_start_step, result.n_steps)
    return float(np.trapezoid(result.amount[start:], dx=scenario.field.dt))


def sprayed(result: RunResult) -> float:
    """Neutraliser applied to the field by all robots: ``-sum u_s dt`` over steps 0..n-1.

    The last row of ``spray_rates`` is computed but never applied; lost robots are NaN.
    """
    return float(-np.nansum(result.spray_rates[:-1]) * result.scenario.field.dt)


def amount_at(result: RunResult, t: float) -> float | None:
    """The amount at ``t`` (a whole number of steps), or None past the end of the run."""
    k = steps_in("t", t, result.scenario.field.dt)
    return float(result.amount[k]) if k <= result.n_steps else None


def summarise(result: RunResult) -> PointSummary:
    """The summary row of a run."""
    at = [amount_at(result, t) for t in CHECK_TIMES]
    return PointSummary(
        final_amount=float(result.amount[-1]),
        amount_2s=at[0],
        amount_3s=at[1],
        amount_4s=at[2],
        amount_integral=amount_integral(result),
        sprayed=sprayed(result),
        wasted=float(result.wasted[-1]),
    )
