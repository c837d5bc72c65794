"""Convergence of the field solver against manufactured solutions (zero-flux walls).

Space: phi = e^{-lam t} (1 + t) s(x, y). e^{lam t} phi is linear in t, which the L1
scheme differentiates exactly, so the error is the spatial one alone;
D^{alpha,lam} phi = e^{-lam t} t^{1-alpha} / Gamma(2 - alpha) s.
Time: phi = e^{-lam t} (1 + t^2) v with v = cos(pi x) cos(pi y) on the nodes, an exact
eigenvector of the discrete Laplacian (eigenvalue mu_h), so the error is the temporal one
alone; D^{alpha,lam} phi = e^{-lam t} 2 t^{2-alpha} / Gamma(3 - alpha) v.
"""

import math

import numpy as np
import pytest
from fodiff_core.pde import FieldModel, FieldSolver, Grid
from scipy.special import gamma


def _orders(errors: list[float]) -> np.ndarray:
    values = np.asarray(errors)
    return np.log2(values[:-1] / values[1:])


def _shape_and_laplacian(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """s = cos(pi x) cos(pi y) + 16 p(x) p(y) with p = x^2 (1-x)^2 (zero flux), and Laplace s."""
    p = lambda z: 16 * z**2 * (1 - z) ** 2  # noqa: E731
    p2 = lambda z: 16 * (2 - 12 * z + 12 * z**2)  # noqa: E731
    cosines = np.cos(np.pi * x) * np.cos(np.pi * y)
    return cosines + p(x) * p(y), -2 * np.pi**2 * cosines + p2(x) * p(y) + p(x) * p2(y)


def _spatial_error(n: int, alpha: float, lam: float, k: float) -> float:
    dt, steps = 0.05, 10
    model = FieldModel(alpha=alpha, lam=lam, k=k, dt=dt, grid=Grid(nx=n, ny=n), clip_negative=False)
    x, y = np.meshgrid(model.grid.x(), model.grid.y())
    shape, shape_laplacian = _shape_and_laplacian(x, y)
    solver = FieldSolver(model, initial=shape)
    for step in range(1, steps + 1):
        t = step * dt
        forcing = math.exp(-lam * t) * (
            t ** (1 - alpha) / gamma(2 - alpha) * shape - k * (1 + t) * shape_laplacian
        )
        solver.advance(forcing=forcing)
    exact = math.exp(-lam * steps * dt) * (1 + steps * dt) * shape
    return float(np.abs(solver.phi - exact).max())


@pytest.mark.parametrize(("alpha", "lam"), [(0.7, 1.0), (0.3, 0.0)])
def test_spatial_error_converges_with_order_two(alpha, lam):
    errors = [_spatial_error(n, alpha, lam, k=0.5) for n in (8, 16, 32, 64)]
    assert _orders(errors) == pytest.approx([2.0] * 3, abs=0.25)


def _temporal_error(steps: int, alpha: float, lam: float, k: float) -> float:
    grid = Grid(nx=6, ny=4)
    dt = 1.0 / steps
    model = FieldModel(alpha=alpha, lam=lam, k=k, dt=dt, grid=grid, clip_negative=False)
    x, y = np.meshgrid(grid.x(), grid.y())
    mode = np.cos(np.pi * x) * np.cos(np.pi * y)
    mu = sum((2 * math.cos(math.pi / n) - 2) * n**2 for n in (grid.nx, grid.ny))
    solver = FieldSolver(model, initial=mode)
    for step in range(1, steps + 1):
        t = step * dt
        forcing = (
            math.exp(-lam * t)
            * (2 * t ** (2 - alpha) / gamma(3 - alpha) - k * mu * (1 + t * t))
            * mode
        )
        solver.advance(forcing=forcing)
    exact = math.exp(-lam) * 2.0 * mode
    return float(np.abs(solver.phi - exact).max())


@pytest.mark.parametrize(("alpha", "lam"), [(0.7, 1.0), (0.5, 2.0), (0.3, 0.0)])
def test_temporal_error_converges_with_order_two_minus_alpha(alpha, lam):
    errors = [_temporal_error(steps, alpha, lam, k=0.05) for steps in (20, 40, 80, 160, 320)]
    assert _orders(errors) == pytest.approx([2 - alpha] * 4, abs=0.25)
