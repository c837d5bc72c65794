"""Amount balances of the field solver.

With zero-flux walls w^T L_h = 0, so the amount M = sum(w phi) obeys the scalar L1
recursion of the tempered derivative with the total injection rate as right side:
D^{alpha,lam} M = s(t_{k+1}) + sum of spray rates. Without inputs e^{lam t} M stays
constant: every L1 difference is zero and M(t) = M(0) e^{-lam t} exactly.
With s = a e^{-t} and lam = 1: D^alpha (e^t M) = a, so M = a e^{-t} t^alpha / Gamma(1 + alpha).
"""

import math

import numpy as np
import pytest
from fodiff_core.pde import (
    CircularPath,
    FieldModel,
    FieldSolver,
    Grid,
    PointSource,
    StaticPath,
)
from scipy.special import gamma


def _amounts(solver: FieldSolver, steps: int) -> np.ndarray:
    amounts = [solver.metrics().amount]
    for _ in range(steps):
        solver.advance()
        amounts.append(solver.metrics().amount)
    return np.array(amounts)


def test_amount_without_inputs_decays_exactly_as_m0_e_to_minus_lam_t():
    model = FieldModel(alpha=0.6, lam=1.5, dt=0.01, grid=Grid(nx=12, ny=9))
    initial = np.random.default_rng(3).uniform(0.0, 2.0, model.grid.shape)
    amounts = _amounts(FieldSolver(model, initial=initial), 300)
    expected = amounts[0] * np.exp(-1.5 * 0.01 * np.arange(301))
    np.testing.assert_allclose(amounts, expected, rtol=1e-12)


@pytest.mark.parametrize("path", [StaticPath(), CircularPath()], ids=["static", "moving"])
def test_amount_obeys_the_scalar_l1_recursion_with_the_source_strength(path, l1_reference):
    model = FieldModel(grid=Grid(nx=10, ny=10))
    steps = 1500
    amounts = _amounts(FieldSolver(model, [PointSource(path=path)]), steps)
    times = model.dt * np.arange(1, steps + 1)
    derivative = l1_reference(amounts, model.alpha, model.lam, model.dt)
    np.testing.assert_allclose(derivative, 20 * np.exp(-times), rtol=1e-9, atol=1e-12)


def test_moving_and_static_sources_inject_the_same_amount():
    model = FieldModel(grid=Grid(nx=10, ny=10))
    static = _amounts(FieldSolver(model, [PointSource()]), 400)
    moving = _amounts(FieldSolver(model, [PointSource(path=CircularPath(cy=0.5, period=2.0))]), 400)
    np.testing.assert_allclose(moving, static, rtol=1e-12)


def test_amount_converges_to_the_closed_form_with_order_one():
    """M(t) = 20 e^{-t} t^alpha / Gamma(1 + alpha), measured at t = 1..6 s.

    e^t M ~ t^alpha is not smooth at t = 0, so the L1 scheme converges with order 1 (not
    2 - alpha) at times away from 0 (Stynes, O'Riordan, Gracia, SIAM J. Numer. Anal. 2017).
    """
    alpha = 0.7
    closed = lambda t: 20 * math.exp(-t) * t**alpha / gamma(1 + alpha)  # noqa: E731
    exact = np.array([closed(t) for t in range(1, 7)])
    errors = []
    for per_second in (50, 100, 200):
        model = FieldModel(alpha=alpha, lam=1.0, dt=1.0 / per_second, grid=Grid(nx=4, ny=4))
        amounts = _amounts(FieldSolver(model, [PointSource()]), 6 * per_second)
        errors.append(np.abs(amounts[per_second::per_second] / exact - 1).max())
    assert errors[-1] < 2e-3
    assert np.log2(np.array(errors[:-1]) / np.array(errors[1:])) == pytest.approx([1, 1], abs=0.25)
