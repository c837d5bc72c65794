"""Sprays in the field: exact removal in the L1 balance, clipping and the wasted amount."""

import math

import numpy as np
import pytest
from fodiff_core.pde import FieldModel, FieldSolver, Grid, PointSource, Spray, SprayShape


def _run(solver: FieldSolver, sprays: list[Spray], steps: int) -> tuple[np.ndarray, np.ndarray]:
    amounts, wasted = [solver.metrics().amount], [solver.metrics().wasted]
    for _ in range(steps):
        solver.advance(sprays)
        amounts.append(solver.metrics().amount)
        wasted.append(solver.metrics().wasted)
    return np.array(amounts), np.array(wasted)


@pytest.mark.parametrize("kind", ["gaussian", "delta", "disc"])
def test_spray_removes_its_rate_in_the_l1_balance_wherever_it_is(kind, l1_reference):
    model = FieldModel(
        alpha=0.7,
        lam=1.0,
        dt=0.01,
        grid=Grid(nx=16, ny=16),
        spray_shape=SprayShape(kind=kind),
        clip_negative=False,
    )
    solver = FieldSolver(model, initial=np.full(model.grid.shape, 5.0))
    sprays = [Spray(position=(0.0, 1.0), rate=-1.5), Spray(position=(0.4, 0.6), rate=-0.5)]
    amounts, wasted = _run(solver, sprays, 100)
    derivative = l1_reference(amounts, model.alpha, model.lam, model.dt)
    np.testing.assert_allclose(derivative, -2.0, rtol=1e-10)
    assert not wasted.any()


def test_spraying_an_empty_field_wastes_the_closed_form_amount():
    """From a zero history one step gives c0 M = u, so each step wastes |u| / c0."""
    alpha, dt, rate = 0.7, 0.004, -3.0
    model = FieldModel(alpha=alpha, dt=dt, grid=Grid(nx=10, ny=10))
    amounts, wasted = _run(FieldSolver(model), [Spray(position=(0.5, 0.5), rate=rate)], 5)
    c0 = 1 / (math.gamma(2 - alpha) * dt**alpha)
    np.testing.assert_allclose(wasted, np.arange(6) * abs(rate) / c0, rtol=1e-12)
    assert not amounts.any()


def test_clipped_amount_is_counted_as_wasted_and_closes_the_balance(l1_reference):
    model = FieldModel(alpha=0.6, lam=1.0, dt=0.01, grid=Grid(nx=20, ny=20))
    x, y = np.meshgrid(model.grid.x(), model.grid.y())
    initial = np.exp(-((x - 0.3) ** 2 + (y - 0.3) ** 2) / 0.02)
    solver = FieldSolver(model, initial=initial)
    amounts, wasted = _run(solver, [Spray(position=(0.35, 0.3), rate=-0.2)], 60)
    assert wasted[-1] > 0.01
    assert solver.phi.min() >= 0.0
    # the solve gives M - (clipped amount); the history holds the clipped field M
    for n in range(1, amounts.size):
        history = np.append(amounts[:n], amounts[n] - (wasted[n] - wasted[n - 1]))
        derivative = l1_reference(history, model.alpha, model.lam, model.dt)[-1]
        assert derivative == pytest.approx(-0.2, rel=1e-9)


def test_without_clipping_the_field_goes_negative_and_nothing_is_wasted(l1_reference):
    model = FieldModel(dt=0.01, grid=Grid(nx=10, ny=10), clip_negative=False)
    solver = FieldSolver(model)
    amounts, wasted = _run(solver, [Spray(position=(0.5, 0.5), rate=-1.0)], 20)
    assert solver.phi.min() < 0.0
    assert not wasted.any()
    derivative = l1_reference(amounts, model.alpha, model.lam, model.dt)
    np.testing.assert_allclose(derivative, -1.0, rtol=1e-10)


def test_a_spray_of_rate_zero_changes_nothing():
    model = FieldModel(dt=0.01, grid=Grid(nx=8, ny=6))
    sprayed, plain = FieldSolver(model, [PointSource()]), FieldSolver(model, [PointSource()])
    for _ in range(3):
        sprayed.advance([Spray((0.3, 0.3), 0.0), Spray((0.6, 0.4), -0.0)])
        plain.advance()
    np.testing.assert_array_equal(sprayed.phi, plain.phi)
