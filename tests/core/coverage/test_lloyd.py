"""Lloyd's method on a static density (section 4.1, Fig. 1a)."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.coverage import SensorLayout, cell_stats, lloyd
from fodiff_core.errors import ParameterError


def cell_centred(n: int) -> tuple[np.ndarray, float]:
    """Midpoints of an n x n subdivision of the unit square, row-major, and their area."""
    axis = (np.arange(n) + 0.5) / n
    xx, yy = np.meshgrid(axis, axis)
    return np.column_stack([xx.ravel(), yy.ravel()]), 1.0 / n**2


def fig1a_density(points: np.ndarray) -> np.ndarray:
    """Section 3.2's example density exp(-8 (x - 0.3)^2 - 8 (y - 0.3)^2)."""
    return np.exp(-8 * (points[:, 0] - 0.3) ** 2 - 8 * (points[:, 1] - 0.3) ** 2)


@pytest.fixture(scope="module")
def fig1a() -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    points, area = cell_centred(120)
    generators = np.random.default_rng(2024).random((20, 2))
    return points, fig1a_density(points), area, generators


def test_lloyd_on_fig1a_converges_to_a_cvt_with_monotone_cost(
    fig1a: tuple[np.ndarray, np.ndarray, float, np.ndarray],
) -> None:
    points, density, area, generators = fig1a
    tol = 1e-7
    result = lloyd(points, density, area, generators, tol=tol, max_iter=2000)
    assert result.converged
    assert result.moves[-1] < tol
    assert result.iterations == len(result.moves) == len(result.cost) - 1
    np.testing.assert_array_equal(result.history[0], generators)
    # every iteration lowers H (eq. 15) or leaves it unchanged
    assert np.all(np.diff(result.cost) <= 0.0)
    # the final generators are their cells' centroids (eq. 14) to the tolerance
    final = cell_stats(points, density, area, result.generators, 0.1)
    assert np.max(np.linalg.norm(final.centroid - result.generators, axis=1)) < tol
    # generators crowd towards the density peak at (0.3, 0.3): more than the uniform share
    near_peak = np.linalg.norm(result.generators - 0.3, axis=1) < 0.3
    assert near_peak.sum() > 20 * np.pi * 0.3**2


def test_lloyd_is_deterministic(fig1a: tuple[np.ndarray, np.ndarray, float, np.ndarray]) -> None:
    points, density, area, generators = fig1a
    first = lloyd(points, density, area, generators, tol=1e-3, max_iter=50)
    second = lloyd(points, density, area, generators.copy(), tol=1e-3, max_iter=50)
    assert np.array_equal(first.history, second.history)
    assert np.array_equal(first.cost, second.cost)


def test_lloyd_with_two_generators_on_a_line_reaches_the_halves() -> None:
    # uniform density, generators on y = 0.5: the 1-D Lloyd map of the abscissae has the
    # unique fixed point (0.25, 0.75) on an even midpoint grid
    points, area = cell_centred(40)
    start = np.array([[0.05, 0.5], [0.15, 0.5]])
    result = lloyd(points, np.ones(len(points)), area, start, tol=1e-12, max_iter=200)
    assert result.converged
    np.testing.assert_allclose(result.generators, [[0.25, 0.5], [0.75, 0.5]], atol=1e-12)
    assert result.cost[-1] == pytest.approx(5 / 48 - 1 / (6 * 40**2), rel=1e-12)


def test_lloyd_started_at_a_cvt_stops_after_one_still_iteration() -> None:
    points, area = cell_centred(40)
    quarters = np.array([[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]])
    result = lloyd(points, np.ones(len(points)), area, quarters, tol=1e-9)
    assert result.iterations == 1
    assert result.moves[0] < 1e-12
    assert result.cost[1] == pytest.approx(result.cost[0], rel=1e-14)


def test_lloyd_stops_at_max_iter_and_reports_no_convergence(
    fig1a: tuple[np.ndarray, np.ndarray, float, np.ndarray],
) -> None:
    points, density, area, generators = fig1a
    result = lloyd(points, density, area, generators, tol=1e-12, max_iter=3)
    assert not result.converged
    assert result.iterations == 3
    assert result.history.shape == (4, 20, 2)
    assert result.moves[-1] >= 1e-12


def test_lloyd_leaves_a_generator_with_a_massless_cell_in_place() -> None:
    points, area = cell_centred(20)
    density = np.where(points[:, 0] < 0.5, 1.0, 0.0)
    start = np.array([[0.2, 0.5], [0.9, 0.5]])
    result = lloyd(points, density, area, start, tol=1e-12, max_iter=100)
    np.testing.assert_array_equal(
        result.history[:, 1], np.broadcast_to(start[1], (len(result.history), 2))
    )
    layout = SensorLayout(points, area)
    assert layout.cell_stats(density, result.generators, 0.1).mass[1] == 0.0


@pytest.mark.parametrize(
    ("tol", "max_iter", "match"),
    [
        (0.0, 10, r"tol = 0.0 is outside the allowed range \(0.0, inf\)"),
        (1e-6, 0, r"max_iter = 0 is outside the allowed range \[1, inf\)"),
        (1e-6, 2.5, "max_iter = 2.5 is not an integer"),
    ],
)
def test_lloyd_rejects_bad_stopping_rules(tol: float, max_iter: int, match: str) -> None:
    points, area = cell_centred(4)
    with pytest.raises(ParameterError, match=match):
        lloyd(points, np.ones(16), area, [[0.5, 0.5]], tol=tol, max_iter=max_iter)
