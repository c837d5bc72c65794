"""Exact Voronoi cells clipped to the unit square (eq. 11) and their agreement with partition."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.coverage import cell_polygons, partition
from fodiff_core.errors import ParameterError
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

TOL = 1e-9


def signed_area(polygon: np.ndarray) -> float:
    """Shoelace area, positive for a counter-clockwise polygon."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def contains(polygon: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether each point lies inside or on the convex CCW polygon (within TOL)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    rel = points[:, np.newaxis, :] - polygon[np.newaxis, :, :]
    cross = edges[:, 0] * rel[..., 1] - edges[:, 1] * rel[..., 0]
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    return np.all(cross >= -TOL * lengths, axis=1)


def same_vertices(polygon: np.ndarray, expected: list[list[float]]) -> bool:
    """Whether the polygon has exactly the expected vertices (in any cyclic order)."""
    got = sorted(map(tuple, np.round(polygon, 12).tolist()))
    return len(polygon) == len(expected) and got == sorted(map(tuple, expected))


def check_tiling(robots: np.ndarray) -> list[np.ndarray]:
    """Assert the polygons are the Voronoi cells clipped to the square; return them.

    Each non-empty polygon is convex, counter-clockwise, holds its robot, and has every
    vertex in the closed cell {l : |l - l_i| <= |l - l_j| for all j}. Convex polygons inside
    the disjoint cells whose areas sum to 1 are the cells themselves.
    """
    polygons = cell_polygons(robots)
    assert len(polygons) == len(robots)
    total = 0.0
    for i, polygon in enumerate(polygons):
        duplicate = bool(np.any(np.all(robots[:i] == robots[i], axis=1)))
        assert (polygon.shape == (0, 2)) == duplicate
        if duplicate:
            continue
        area = signed_area(polygon)
        assert area > 0.0
        assert ConvexHull(polygon).volume == pytest.approx(area, rel=1e-9, abs=1e-15)
        assert np.all((polygon >= -TOL) & (polygon <= 1 + TOL))
        assert contains(polygon, robots[i : i + 1]).all()
        dist = np.linalg.norm(polygon[:, np.newaxis, :] - robots[np.newaxis, :, :], axis=2)
        assert np.all(dist[:, i] <= dist.min(axis=1) + TOL)
        total += area
    assert total == pytest.approx(1.0, abs=1e-9)
    return polygons


def test_two_robots_get_the_two_half_squares() -> None:
    left, right = check_tiling(np.array([[0.25, 0.5], [0.75, 0.5]]))
    assert same_vertices(left, [[0, 0], [0.5, 0], [0.5, 1], [0, 1]])
    assert same_vertices(right, [[0.5, 0], [1, 0], [1, 1], [0.5, 1]])
    assert signed_area(left) == pytest.approx(0.5, abs=1e-15)


def test_single_robot_owns_the_whole_square_wherever_it_is() -> None:
    for robot in ([0.5, 0.5], [0.0, 0.0], [1.0, 0.3]):
        (polygon,) = check_tiling(np.array([robot]))
        assert same_vertices(polygon, [[0, 0], [1, 0], [1, 1], [0, 1]])


def test_four_cells_meeting_at_the_centre_have_no_sliver_vertices() -> None:
    robots = np.array([[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]])
    polygons = check_tiling(robots)
    assert same_vertices(polygons[0], [[0, 0], [0.5, 0], [0.5, 0.5], [0, 0.5]])
    assert [len(p) for p in polygons] == [4, 4, 4, 4]


def test_coincident_robots_leave_the_cell_to_the_lowest_index() -> None:
    robots = np.array([[0.8, 0.5], [0.2, 0.5], [0.8, 0.5], [0.2, 0.5]])
    polygons = check_tiling(robots)
    assert polygons[2].shape == (0, 2)
    assert polygons[3].shape == (0, 2)
    assert same_vertices(polygons[1], [[0, 0], [0.5, 0], [0.5, 1], [0, 1]])


def test_collinear_robots_get_strips_between_bisectors() -> None:
    strips = check_tiling(np.array([[0.1, 0.5], [0.5, 0.5], [0.9, 0.5]]))
    assert [signed_area(p) for p in strips] == pytest.approx([0.3, 0.4, 0.3], abs=1e-14)
    diagonal = check_tiling(np.array([[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]))
    # bisectors x + y = 0.5 and x + y = 1.5 cut corner triangles of area 1/8
    assert [signed_area(p) for p in diagonal] == pytest.approx([0.125, 0.75, 0.125], abs=1e-14)


def test_robots_on_corners_and_sides_own_the_adjacent_parts() -> None:
    corners = check_tiling(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    assert [signed_area(p) for p in corners] == pytest.approx([0.25] * 4, abs=1e-14)
    sides = check_tiling(np.array([[0.0, 0.5], [1.0, 0.5], [0.5, 1.0]]))
    # bisectors x = 0.5 (robot 0) and y = x (robot 2)
    assert same_vertices(sides[1], [[0.5, 0], [1, 0], [1, 1], [0.5, 0.5]])


def test_robot_outside_the_square_may_own_an_empty_cell() -> None:
    polygons = cell_polygons(np.array([[0.5, 0.5], [3.0, 0.5]]))
    assert same_vertices(polygons[0], [[0, 0], [1, 0], [1, 1], [0, 1]])
    assert polygons[1].shape == (0, 2)


coordinate = st.one_of(
    st.sampled_from([0.0, 0.25, 0.5, 1.0]), st.floats(min_value=0.0, max_value=1.0)
)


def equal_or_apart(robots: np.ndarray) -> bool:
    """Robots either coincide exactly or lie 1e-6 apart (closer ones tie at rounding level)."""
    equal = np.all(robots[:, np.newaxis, :] == robots[np.newaxis, :, :], axis=2)
    dist = np.linalg.norm(robots[:, np.newaxis, :] - robots[np.newaxis, :, :], axis=2)
    return bool(np.all(equal | (dist >= 1e-6)))


robot_sets = (
    st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=9)
    .map(lambda rows: np.array(rows, dtype=float))
    .filter(equal_or_apart)
)


@settings(max_examples=300, deadline=None)
@given(robots=robot_sets)
def test_polygons_tile_the_square_for_any_robots(robots: np.ndarray) -> None:
    check_tiling(robots)


@settings(max_examples=60, deadline=None)
@given(robots=robot_sets)
def test_every_sensor_lies_in_the_polygon_of_its_partition_cell(robots: np.ndarray) -> None:
    axis = np.arange(1, 30) / 30
    xx, yy = np.meshgrid(axis, axis)
    sensors = np.column_stack([xx.ravel(), yy.ravel()])
    labels = partition(sensors, robots)
    polygons = cell_polygons(robots)
    for i, polygon in enumerate(polygons):
        mine = sensors[labels == i]
        if polygon.shape[0] == 0:
            assert mine.shape[0] == 0
        else:
            assert contains(polygon, mine).all()


def test_cell_polygons_rejects_a_robot_array_of_wrong_shape() -> None:
    with pytest.raises(ParameterError, match=r"robots has shape \(3,\)"):
        cell_polygons(np.array([0.1, 0.2, 0.3]))
