"""The coverage kernels against their results stored before the swarm work (commit b8a9973).

Fixed inputs (the paper's sensors and scattered points; 1 to 64 robots on a regular grid,
jittered, coincident and on the walls) and what the code of that commit computed for them:
labels and squared distances (eq. 11), masses (eq. 12), centroids (eq. 13), disc means
(section 4.5), the cost H (eq. 15), the cell polygons, and 30 Lloyd iterations. The stored
file was written once by ``write_reference`` and must not be regenerated to make a change
pass: new code has to reproduce it (labels exactly, numbers to 1e-10 relative).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fodiff_core.coverage import SensorLayout, cell_polygons, lloyd

REFERENCE = Path(__file__).parent / "data" / "coverage_reference.npz"
RTOL = 1e-10


def regular_grid(count: int) -> np.ndarray:
    """``count`` robots on a square grid at (i + 1) / (side + 1), row by row."""
    side = round(count**0.5)
    axis = (np.arange(side) + 1.0) / (side + 1)
    xx, yy = np.meshgrid(axis, axis)
    return np.column_stack([xx.ravel(), yy.ravel()])


def sensor_sets() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Sensor points and their areas: the paper's 29 x 29 nodes, and scattered points."""
    axis = np.arange(1, 30) / 30
    xx, yy = np.meshgrid(axis, axis)
    rng = np.random.default_rng(19)
    scattered = rng.random((600, 2))
    return {
        "paper": (np.column_stack([xx.ravel(), yy.ravel()]), np.full(841, 1 / 900)),
        "scattered": (scattered, rng.random(600) / 600),
    }


def robot_sets() -> dict[str, np.ndarray]:
    """Robot positions: grids (exact ties), jittered grids, coincident and wall robots."""
    rng = np.random.default_rng(13)
    sets = {f"grid{m}": regular_grid(m) for m in (4, 16, 64)}
    for m in (4, 16, 64):
        sets[f"jitter{m}"] = np.clip(regular_grid(m) + rng.normal(0, 0.03, (m, 2)), 0, 1)
    sets["one"] = np.array([[0.3, 0.7]])
    sets["coincident"] = np.array([[0.8, 0.5], [0.2, 0.5], [0.8, 0.5], [0.5, 0.9]])
    sets["walls"] = np.array([[0.0, 0.5], [1.0, 0.5], [0.5, 1.0], [0.0, 0.0], [0.4, 0.4]])
    return sets


def density(n: int) -> np.ndarray:
    """Values in [-0.2, 1): some negative, as after over-spraying."""
    return np.random.default_rng(n).random(n) * 1.2 - 0.2


def fig1a() -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """Section 3.2's density on 120 x 120 cell midpoints and 20 random generators."""
    axis = (np.arange(120) + 0.5) / 120
    xx, yy = np.meshgrid(axis, axis)
    points = np.column_stack([xx.ravel(), yy.ravel()])
    rho = np.exp(-8 * (points[:, 0] - 0.3) ** 2 - 8 * (points[:, 1] - 0.3) ** 2)
    return points, rho, 1 / 120**2, np.random.default_rng(2024).random((20, 2))


def compute() -> dict[str, np.ndarray]:
    """Everything the reference holds, computed by the code under test."""
    out: dict[str, np.ndarray] = {}
    for sensors, (points, area) in sensor_sets().items():
        layout = SensorLayout(points, area)
        phi = density(len(points))
        for robots_name, robots in robot_sets().items():
            key = f"{sensors}/{robots_name}"
            assignment = layout.assign(robots)
            radius = np.linspace(0.1, 0.3, len(robots))
            stats = layout.stats(phi, assignment, radius)
            out[f"{key}/labels"] = assignment.labels.astype(np.uint8)  # m <= 64
            out[f"{key}/distance2"] = assignment.distance2
            out[f"{key}/mass"] = stats.mass
            out[f"{key}/centroid"] = stats.centroid
            out[f"{key}/mean"] = stats.mean
            out[f"{key}/cost"] = np.array([layout.coverage_cost(phi, robots)])
    for robots_name, robots in robot_sets().items():
        polygons = cell_polygons(robots)
        out[f"polygons/{robots_name}/counts"] = np.array([len(p) for p in polygons])
        out[f"polygons/{robots_name}/vertices"] = np.concatenate(polygons)
    result = lloyd(*fig1a(), tol=1e-12, max_iter=30)
    out["lloyd/history"] = result.history
    out["lloyd/cost"] = result.cost
    return out


def write_reference() -> None:
    """Store ``compute()`` once (refuses to overwrite the reference)."""
    with REFERENCE.open("xb") as stream:
        np.savez_compressed(stream, **compute())


@pytest.fixture(scope="module")
def stored() -> dict[str, np.ndarray]:
    with np.load(REFERENCE) as data:
        return dict(data)


@pytest.fixture(scope="module")
def now() -> dict[str, np.ndarray]:
    return compute()


def test_reference_covers_every_input(
    stored: dict[str, np.ndarray], now: dict[str, np.ndarray]
) -> None:
    assert sorted(stored) == sorted(now)


def test_labels_are_those_of_the_reference(
    stored: dict[str, np.ndarray], now: dict[str, np.ndarray]
) -> None:
    for key in (k for k in stored if k.endswith(("/labels", "/counts"))):
        np.testing.assert_array_equal(now[key], stored[key], err_msg=key)


def test_statistics_and_lloyd_match_the_reference(
    stored: dict[str, np.ndarray], now: dict[str, np.ndarray]
) -> None:
    names = ("/distance2", "/mass", "/centroid", "/mean", "/cost", "lloyd/")
    for key in (k for k in stored if any(name in k for name in names)):
        np.testing.assert_allclose(now[key], stored[key], rtol=RTOL, atol=0.0, err_msg=key)


def test_polygons_have_the_reference_vertices_in_counter_clockwise_order(
    stored: dict[str, np.ndarray], now: dict[str, np.ndarray]
) -> None:
    for key in (k for k in stored if k.endswith("/vertices")):
        counts = stored[key.replace("/vertices", "/counts")]
        for got, expected in zip(
            np.split(now[key], np.cumsum(counts)[:-1]),
            np.split(stored[key], np.cumsum(counts)[:-1]),
            strict=True,
        ):
            if len(expected) == 0:
                assert len(got) == 0, key
                continue
            # the same cycle, possibly from another first vertex
            start = int(np.argmin(np.linalg.norm(got - expected[0], axis=1)))
            np.testing.assert_allclose(
                np.roll(got, -start, axis=0), expected, rtol=0, atol=1e-12, err_msg=key
            )
