"""Speed of the coverage kernels, 29 x 29 sensors, the paper's 4 robots and 16 and 64, side by side.

Prints microseconds per call (best of several repeats) and ratios between:

* ``SensorLayout.cell_stats`` (layout validated once, as the coordinator uses it),
  the one-shot ``cell_stats``, and a plain reference (``argmin`` over robots, then one
  boolean mask per robot);
* ``cell_polygons`` (plain-float half-plane clipping by the robots that can cut each cell,
  nearest first) and two scipy.spatial routes:
  ``HalfspaceIntersection`` per cell and ``Voronoi`` of the robots mirrored in the walls
  (both need robots strictly inside the square, which this benchmark uses).

Run from the repository root (the machine is shared: trust the ratios, not the absolutes):
    PYTHONPATH=ros2_ws/src/fodiff_core .venv/bin/python benchmarks/bench_coverage.py
"""

from __future__ import annotations

import timeit
from collections.abc import Callable

import numpy as np
from fodiff_core.coverage import SensorLayout, cell_polygons, cell_stats
from scipy.spatial import HalfspaceIntersection, Voronoi


def best_us(call: Callable[[], object], number: int) -> float:
    """Best time of one call over 7 repeats of ``number`` calls, in microseconds."""
    return min(timeit.repeat(call, number=number, repeat=7)) / number * 1e6


def reference_stats(
    points: np.ndarray, density: np.ndarray, area: float, robots: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The straightforward way: argmin over robots, then a boolean mask per robot."""
    d2 = ((points[:, np.newaxis, :] - robots[np.newaxis, :, :]) ** 2).sum(axis=2)
    labels = d2.argmin(axis=1)
    weights = np.maximum(density, 0.0) * area
    mass, centroid, mean = [], [], []
    for i, robot in enumerate(robots):
        mine = labels == i
        m = weights[mine].sum()
        mass.append(m)
        centroid.append(weights[mine] @ points[mine] / m if m > 0 else robot)
        near = mine & (d2[:, i] < radius**2)
        mean.append(density[near].mean() if near.any() else 0.0)
    return np.array(mass), np.array(centroid), np.array(mean)


def halfspace_polygons(robots: np.ndarray) -> list[np.ndarray]:
    """Cells by scipy's HalfspaceIntersection, robot as interior point, CCW by angle."""
    square = np.array([[-1.0, 0, 0], [1, 0, -1], [0, -1, 0], [0, 1, -1]])
    polygons = []
    for i, robot in enumerate(robots):
        others = np.delete(robots, i, axis=0)
        normal = others - robot
        offset = -(normal * (others + robot)).sum(axis=1) / 2
        cut = HalfspaceIntersection(
            np.vstack([square, np.column_stack([normal, offset])]), robot
        ).intersections
        angle = np.arctan2(cut[:, 1] - robot[1], cut[:, 0] - robot[0])
        polygons.append(cut[np.argsort(angle)])
    return polygons


def mirrored_voronoi_polygons(robots: np.ndarray) -> list[np.ndarray]:
    """Cells by scipy's Voronoi of the robots and their mirror images in the four walls."""
    flip_x, flip_y = robots * [-1, 1], robots * [1, -1]
    mirrors = [flip_x, flip_x + np.array([2.0, 0.0]), flip_y, flip_y + np.array([0.0, 2.0])]
    diagram = Voronoi(np.vstack([robots, *mirrors]))
    return [diagram.vertices[diagram.regions[diagram.point_region[i]]] for i in range(len(robots))]


def swarm_robots(count: int) -> np.ndarray:
    """``count`` robots on a jittered regular grid, strictly inside the square."""
    side = round(count**0.5)
    axis = (np.arange(side) + 1.0) / (side + 1)
    xx, yy = np.meshgrid(axis, axis)
    jitter = np.random.default_rng(count).normal(0.0, 0.2 / (side + 1), (count, 2))
    return np.clip(np.column_stack([xx.ravel(), yy.ravel()]) + jitter, 0.01, 0.99)


def compare(points: np.ndarray, density: np.ndarray, area: float, robots: np.ndarray) -> None:
    """Check the routes agree for ``robots``, then print their timings and ratios."""
    m = len(robots)
    layout = SensorLayout(points, area)
    expected = layout.cell_stats(density, robots, 0.2)
    mass, centroid, mean = reference_stats(points, density, area, robots, 0.2)
    assert np.allclose(expected.mass, mass)
    assert np.allclose(expected.centroid, centroid)
    assert np.allclose(expected.mean, mean)
    exact = cell_polygons(robots)
    for other in (halfspace_polygons(robots), mirrored_voronoi_polygons(robots)):
        for mine, theirs in zip(exact, other, strict=True):
            assert len(mine) == len(theirs)

    n = 2000 // m
    layout_us = best_us(lambda: layout.cell_stats(density, robots, 0.2), n)
    free_us = best_us(lambda: cell_stats(points, density, area, robots, 0.2), n)
    ref_us = best_us(lambda: reference_stats(points, density, area, robots, 0.2), n)
    print(f"cell_stats, 841 sensors, {m} robots (us per call)")
    print(f"  SensorLayout.cell_stats   {layout_us:8.1f}")
    print(f"  cell_stats (one-shot)     {free_us:8.1f}   x{free_us / layout_us:.2f} of layout")
    print(f"  reference (argmin+masks)  {ref_us:8.1f}   x{ref_us / layout_us:.2f} of layout")

    n = 300 // m
    ours_us = best_us(lambda: cell_polygons(robots), n)
    half_us = best_us(lambda: halfspace_polygons(robots), n)
    mirror_us = best_us(lambda: mirrored_voronoi_polygons(robots), n)
    print(f"cell_polygons, {m} robots (us per call)")
    print(f"  cell_polygons (clipping)  {ours_us:8.1f}")
    print(f"  HalfspaceIntersection     {half_us:8.1f}   x{half_us / ours_us:.2f} of clipping")
    print(f"  mirrored Voronoi          {mirror_us:8.1f}   x{mirror_us / ours_us:.2f} of clipping")


def main() -> None:
    """Print the timings and ratios for the paper's 4 robots and for 16 and 64."""
    axis = np.arange(1, 30) / 30
    xx, yy = np.meshgrid(axis, axis)
    points = np.column_stack([xx.ravel(), yy.ravel()])
    density = np.random.default_rng(7).random(len(points))
    paper = np.array([[0.2, 0.3], [0.7, 0.15], [0.45, 0.8], [0.85, 0.7]])
    for robots in (paper, swarm_robots(16), swarm_robots(64)):
        compare(points, density, 1 / 900, robots)


if __name__ == "__main__":
    main()
