"""The field on Oustaloup's filter (field.history: oustaloup) against the L1 field and the
closed-form amount of the uncontrolled static case."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fodiff_core.fractional import ExactHistory, HistoryMode, OustaloupHistory
from fodiff_core.pde import FieldModel, FieldSolver, Grid, PointSource
from scipy.special import gamma

STEPS = 1500  # t = 6 s at the paper's dt
SECONDS = np.arange(1, 7) * 250


def _amounts(history: HistoryMode) -> np.ndarray:
    """The amount at t_0..t_1500 with the paper's static source (20 e^{-t} at (0.8, 0.2))."""
    model = FieldModel(grid=Grid(nx=10, ny=10), history=history)
    solver = FieldSolver(model, [PointSource()])
    amounts = [solver.metrics().amount]
    for _ in range(STEPS):
        solver.advance()
        amounts.append(solver.metrics().amount)
    return np.array(amounts)


def _closed_form() -> np.ndarray:
    """Zero-flux walls: D^{0.7,1} A = 20 e^{-t}, so A = 20 e^{-t} t^0.7 / Gamma(1.7)."""
    t = 0.004 * np.arange(STEPS + 1)
    result: np.ndarray = 20.0 * np.exp(-t) * t**0.7 / gamma(1.7)
    return result


def test_a_wider_band_brings_the_amount_to_the_l1_fields_with_order_one() -> None:
    l1 = _amounts(ExactHistory())
    widths = [10**4.0, 10**4.5, 10**5.0, 10**6.0]
    runs = [_amounts(OustaloupHistory((1 / r, r), round(8 * math.log10(r)))) for r in widths]
    distances = [float(np.max(np.abs(run - l1))) for run in runs]
    order = -float(np.polyfit(np.log(widths), np.log(distances), 1)[0])
    assert order == pytest.approx(1.0, abs=0.25)
    assert distances[-1] < 3e-5  # of amounts up to 8.1
    # and so the distance to the closed form tends to the L1 scheme's own (8.5e-2 at most)
    exact = _closed_form()
    l1_error = np.max(np.abs(l1 - exact))
    gaps = [abs(float(np.max(np.abs(run - exact))) - l1_error) for run in runs]
    assert gaps[-1] < 3e-5
    assert gaps[0] > 1e-3


def test_the_default_band_moves_the_uncontrolled_amount_by_less_than_one_percent() -> None:
    l1 = _amounts(ExactHistory())[SECONDS]
    filtered = _amounts(OustaloupHistory())[SECONDS]  # [1e-3, 1e3], 11 pairs
    relative = np.abs(filtered / l1 - 1.0)
    assert 1e-4 < relative.max() < 1e-2
    assert np.round(filtered, 2).tolist() == [8.09, 4.83, 2.36, 1.06, 0.46, 0.19]
