"""Walls in the field: Dirichlet steady state and Robin flux balance."""

import math

import numpy as np
import pytest
from fodiff_core.pde import Boundary, FieldModel, FieldSolver, Grid, Wall
from scipy.special import gamma


def _steady_coefficient(alpha: float, lam: float, dt: float) -> float:
    """L1 tempered derivative of a constant C after a long time, divided by C.

    With f constant the L1 sum is C (1 - e^{-lam dt}) sum_j b_j e^{-lam j dt} / (Gamma(2-a) dt^a).
    """
    j = np.arange(20000.0)
    b = (j + 1) ** (1 - alpha) - j ** (1 - alpha)
    series = float(np.sum(b * np.exp(-lam * j * dt)))
    return (1 - math.exp(-lam * dt)) * series / (gamma(2 - alpha) * dt**alpha)


def test_dirichlet_wall_reaches_the_discrete_steady_state():
    """phi = 1 on the left wall, zero flux elsewhere: c phi = k phi_xx in the steady state.

    The discrete solution is cosh(theta (n - i)) / cosh(theta n) with
    cosh(theta) = 1 + c h^2 / (2 k); the zero-flux wall at i = n mirrors the profile.
    """
    alpha, lam, k, dt, n = 0.6, 2.0, 0.05, 0.05, 10
    model = FieldModel(
        alpha=alpha,
        lam=lam,
        k=k,
        dt=dt,
        grid=Grid(nx=n, ny=3),
        boundary=Boundary(left=Wall(kind="dirichlet", value=1.0)),
    )
    solver = FieldSolver(model)
    for _ in range(400):
        solver.advance()
    c = _steady_coefficient(alpha, lam, dt)
    theta = math.acosh(1 + c / n**2 / (2 * k))
    i = np.arange(n + 1)
    profile = np.cosh(theta * (n - i)) / math.cosh(theta * n)
    np.testing.assert_allclose(solver.phi, np.broadcast_to(profile, model.grid.shape), rtol=1e-9)


def test_dirichlet_nodes_keep_their_value_whatever_the_initial_field():
    model = FieldModel(
        grid=Grid(nx=5, ny=5), boundary=Boundary(top=Wall(kind="dirichlet", value=0.25))
    )
    solver = FieldSolver(model, initial=np.ones(model.grid.shape))
    np.testing.assert_array_equal(solver.phi[-1], 0.25)
    solver.advance()
    np.testing.assert_array_equal(solver.phi[-1], 0.25)
    assert solver.phi[:-1].min() > 0.25


@pytest.mark.parametrize("p2", [0.0, -0.8])
def test_robin_wall_changes_the_amount_by_the_boundary_flux(p2, l1_reference):
    """D M = k * integral over the wall of (p1 + p2 phi), the outward derivative."""
    k, p1 = 0.1, 0.5
    model = FieldModel(
        k=k, dt=0.01, grid=Grid(nx=8, ny=6), boundary=Boundary(left=Wall(p1=p1, p2=p2))
    )
    solver = FieldSolver(model, initial=np.ones(model.grid.shape))
    amounts, fluxes = [solver.metrics().amount], []
    wall_lengths = model.grid.weights_y()
    for _ in range(80):
        solver.advance()
        amounts.append(solver.metrics().amount)
        fluxes.append(k * np.sum(wall_lengths * (p1 + p2 * solver.phi[:, 0])))
    derivative = l1_reference(np.array(amounts), model.alpha, model.lam, model.dt)
    np.testing.assert_allclose(derivative, fluxes, rtol=1e-10, atol=1e-14)
    if p2 == 0.0:
        np.testing.assert_allclose(fluxes, k * p1, rtol=1e-14)
