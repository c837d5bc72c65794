"""Partition, cell masses, centroids and disc means (eqs. 11-13, 15-16, section 4.5)."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.coverage import CellStats, SensorLayout, cell_stats, coverage_cost, partition
from fodiff_core.errors import ParameterError
from scipy.special import erf


def cell_centred(n: int) -> tuple[np.ndarray, float]:
    """Midpoints of an n x n subdivision of the unit square, row-major, and their area."""
    axis = (np.arange(n) + 0.5) / n
    xx, yy = np.meshgrid(axis, axis)
    return np.column_stack([xx.ravel(), yy.ravel()]), 1.0 / n**2


def vertex_interior(n: int) -> tuple[np.ndarray, float]:
    """Interior nodes of an n x n vertex grid (the paper's sensors for n = 30), area h^2."""
    axis = np.arange(1, n) / n
    xx, yy = np.meshgrid(axis, axis)
    return np.column_stack([xx.ravel(), yy.ravel()]), 1.0 / n**2


def paper_sensors() -> tuple[np.ndarray, float]:
    """The paper's 29 x 29 interior nodes of a 30 x 30 grid (section 5.1), area h^2 each."""
    return vertex_interior(30)


HALVES = np.array([[0.25, 0.5], [0.75, 0.5]])
QUARTERS = np.array([[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]])


def test_two_robots_split_uniform_square_into_equal_halves() -> None:
    points, area = cell_centred(40)
    stats = cell_stats(points, np.ones(len(points)), area, HALVES, 0.1)
    assert stats.mass[0] == stats.mass[1]
    assert stats.mass == pytest.approx([0.5, 0.5], abs=1e-14)
    np.testing.assert_allclose(stats.centroid, HALVES, atol=1e-14)


def test_quarter_centres_are_a_cvt_of_uniform_density() -> None:
    points, area = cell_centred(40)
    stats = cell_stats(points, np.ones(len(points)), area, QUARTERS, 0.1)
    np.testing.assert_array_equal(stats.mass, np.full(4, stats.mass[0]))
    assert stats.mass[0] == pytest.approx(0.25, abs=1e-14)
    np.testing.assert_allclose(stats.centroid, QUARTERS, atol=1e-14)


def test_sensors_on_a_bisector_go_to_the_lowest_robot_index() -> None:
    points, area = paper_sensors()
    on_bisector = points[:, 0] == 0.5
    assert on_bisector.sum() == 29
    np.testing.assert_array_equal(partition(points, HALVES)[on_bisector], 0)
    np.testing.assert_array_equal(partition(points, HALVES[::-1])[on_bisector], 0)
    stats = cell_stats(points, np.ones(len(points)), area, HALVES, 0.1)
    # robot 0 owns 15 of the 29 columns (x = 1/30 .. 15/30), robot 1 the other 14
    assert stats.mass[0] / stats.mass[1] == pytest.approx(15 / 14, rel=1e-14)


def test_mean_over_cell_and_disc_matches_hand_computation() -> None:
    points = np.array([[0.1, 0.1], [0.2, 0.1], [0.9, 0.9], [0.4, 0.1], [0.8, 0.9]])
    density = np.array([1.0, 2.0, 3.0, 4.0, 10.0])
    robots = np.array([[0.1, 0.1], [0.9, 0.9]])
    # robot 0: cell {0, 1, 3}; disc r = 0.25 holds 0 (d = 0) and 1 (d = 0.1), not 3 (d = 0.3)
    # robot 1: cell {2, 4}; r = 0.05 holds 2 only, r = 2 holds 2 and 4 but no point of cell 0
    stats = cell_stats(points, density, 1.0, robots, [0.25, 0.05])
    assert stats.mean == pytest.approx([1.5, 3.0], rel=1e-15)
    wide = cell_stats(points, density, 1.0, robots, 2.0)
    assert wide.mean == pytest.approx([7.0 / 3.0, 6.5], rel=1e-15)


def test_mean_is_zero_when_no_sensor_lies_in_cell_and_disc() -> None:
    points, area = paper_sensors()
    density = np.full(len(points), 7.0)
    # r = 0: the disc |l - l_i| < 0 is empty, even for a sensor at the robot itself
    at_sensor = cell_stats(points, density, area, np.array([[0.5, 0.5]]), 0.0)
    assert at_sensor.mean.tolist() == [0.0]
    # robot midway between sensors (nearest at distance h / sqrt(2) = 0.0236) with r = 0.02
    between = np.array([[0.5 + 1 / 60, 0.5 + 1 / 60], [0.1, 0.1]])
    stats = cell_stats(points, density, area, between, [0.02, 0.05])
    assert stats.mean.tolist() == [0.0, 7.0]


def test_massless_cell_keeps_robot_position_as_centroid() -> None:
    points, area = cell_centred(40)
    density = np.where(points[:, 0] > 0.5, 1.0, 0.0)
    stats = cell_stats(points, density, area, HALVES, 0.2)
    assert stats.mass[0] == 0.0
    np.testing.assert_array_equal(stats.centroid[0], HALVES[0])
    np.testing.assert_allclose(stats.centroid[1], HALVES[1], atol=1e-14)
    assert stats.mean.tolist() == [0.0, 1.0]


def test_coincident_robot_gets_no_sensor_and_keeps_its_position() -> None:
    points, area = cell_centred(20)
    robots = np.array([[0.3, 0.6], [0.8, 0.2], [0.3, 0.6]])
    labels = partition(points, robots)
    assert not np.any(labels == 2)
    stats = cell_stats(points, np.ones(len(points)), area, robots, 0.3)
    assert stats.mass[2] == 0.0
    assert stats.mean[2] == 0.0
    np.testing.assert_array_equal(stats.centroid[2], robots[2])


def test_negative_density_is_clipped_for_mass_and_centroid_but_not_for_mean() -> None:
    points = np.array([[0.2, 0.2], [0.4, 0.2], [0.3, 0.4], [0.9, 0.9]])
    density = np.array([2.0, -3.0, 1.0, 5.0])
    robots = np.array([[0.3, 0.3], [0.9, 0.9]])
    stats = cell_stats(points, density, 0.5, robots, 1.0)
    assert stats.mass == pytest.approx([1.5, 2.5], rel=1e-15)
    # centroid weights 2 at (0.2, 0.2) and 1 at (0.3, 0.4); the -3 sensor weighs nothing
    np.testing.assert_allclose(stats.centroid[0], [0.7 / 3, 0.8 / 3], rtol=1e-15)
    assert stats.mean == pytest.approx([0.0, 5.0], abs=1e-15)


def test_masses_add_up_to_the_positive_amount() -> None:
    rng = np.random.default_rng(3)
    points, area = paper_sensors()
    density = rng.normal(1.0, 1.0, len(points))
    stats = cell_stats(points, density, area, rng.random((6, 2)), 0.2)
    assert stats.mass.sum() == pytest.approx(np.maximum(density, 0.0).sum() * area, rel=1e-13)


def test_uniform_cost_of_centred_robot_matches_midpoint_rule_closed_form() -> None:
    # sum over midpoints of h^2 |p - c|^2 = 2 * (1/12 - h^2/12) = 1/6 - 1/(6 n^2)
    for n in (8, 30, 101):
        points, area = cell_centred(n)
        cost = coverage_cost(points, np.ones(len(points)), area, [[0.5, 0.5]])
        assert cost == pytest.approx(1 / 6 - 1 / (6 * n**2), rel=1e-13)


def test_cost_gradient_is_twice_mass_times_offset_from_centroid() -> None:
    # eq. (16): dH/dl_i = 2 M_i (l_i - centroid_i); H is quadratic in l_i while the
    # partition stays fixed, so a central difference is exact up to rounding.
    rng = np.random.default_rng(11)
    points, area = paper_sensors()
    density = rng.normal(0.5, 1.0, len(points))
    robots = rng.random((5, 2))
    stats = cell_stats(points, density, area, robots, 0.1)
    step = 1e-6
    for i in range(5):
        for axis in range(2):
            shift = np.zeros_like(robots)
            shift[i, axis] = step
            plus, minus = robots + shift, robots - shift
            assert np.array_equal(partition(points, plus), partition(points, minus))
            slope = (
                coverage_cost(points, density, area, plus)
                - coverage_cost(points, density, area, minus)
            ) / (2 * step)
            expected = 2 * stats.mass[i] * (robots[i, axis] - stats.centroid[i, axis])
            assert slope == pytest.approx(expected, rel=1e-6, abs=1e-12)


def gaussian_integrals(a: float, b: float) -> tuple[float, float]:
    """Integrals of e^{-8 (x - 0.3)^2} and of x e^{-8 (x - 0.3)^2} over [a, b]."""
    zeroth = np.sqrt(np.pi / 8) / 2 * (erf(np.sqrt(8) * (b - 0.3)) - erf(np.sqrt(8) * (a - 0.3)))
    first = 0.3 * zeroth + (np.exp(-8 * (a - 0.3) ** 2) - np.exp(-8 * (b - 0.3) ** 2)) / 16
    return float(zeroth), float(first)


def fig1a_errors(sizes: list[int], layout: str) -> np.ndarray:
    """Errors of cell 0's mass and centroid (left half, Fig. 1a density) per grid size."""
    ix, mx = gaussian_integrals(0.0, 0.5)
    iy, my = gaussian_integrals(0.0, 1.0)
    errors = []
    for n in sizes:
        points, area = cell_centred(n) if layout == "midpoint" else vertex_interior(n)
        rho = np.exp(-8 * (points[:, 0] - 0.3) ** 2 - 8 * (points[:, 1] - 0.3) ** 2)
        stats = cell_stats(points, rho, area, HALVES, 0.1)
        centroid_error = np.abs(stats.centroid[0] - [mx / ix, my / iy]).max()
        errors.append([abs(stats.mass[0] - ix * iy), centroid_error])
    return np.array(errors)


def test_mass_and_centroid_converge_at_second_order_on_midpoint_grids() -> None:
    # eqs. (12)-(13) by the midpoint rule on cells aligned with the grid: error O(h^2)
    errors = fig1a_errors([16, 32, 64, 128], "midpoint")
    orders = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(orders, 2.0, atol=0.25)


def test_paper_interior_sensors_converge_at_first_order() -> None:
    # interior nodes with weight h^2 each miss the h/2 strip along the walls: error O(h)
    errors = fig1a_errors([32, 64, 128], "vertex")
    orders = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(orders[-1], 1.0, atol=0.25)


def test_cell_stats_are_bit_identical_across_calls_and_entry_points() -> None:
    rng = np.random.default_rng(5)
    points, area = paper_sensors()
    layout = SensorLayout(points, area)
    density = rng.random(len(points))
    robots = rng.random((4, 2))
    first = layout.cell_stats(density, robots, 0.15)
    again = layout.cell_stats(density.copy(), robots.copy(), 0.15)
    free = cell_stats(points, density.reshape(29, 29), area, robots, [0.15] * 4)
    for other in (again, free):
        for name in ("mass", "centroid", "mean"):
            assert np.array_equal(getattr(first, name), getattr(other, name))
    assert layout.coverage_cost(density, robots) == coverage_cost(points, density, area, robots)


@pytest.mark.parametrize(("columns", "rows"), [(29, 29), (7, 12), (12, 7), (1, 5)])
@pytest.mark.parametrize("count", [1, 4, 64])
def test_distances_on_a_grid_of_sensors_are_the_plain_formula_bit_for_bit(
    columns: int, rows: int, count: int
) -> None:
    # the grid path (squares per grid line, gathered per sensor) against dx * dx + dy * dy
    xx, yy = np.meshgrid(
        np.arange(1, columns + 1) / (columns + 1), np.arange(1, rows + 1) / (rows + 1)
    )
    points = np.column_stack([xx.ravel(), yy.ravel()])
    robots = np.random.default_rng(count).random((count, 2))
    dx = points[:, 0:1] - robots[:, 0]
    dy = points[:, 1:2] - robots[:, 1]
    plain = dx * dx + dy * dy
    grid = SensorLayout(points, 1.0).distance2(robots)
    scattered = SensorLayout(points[::-1], 1.0).distance2(robots)[::-1]  # not row-major: plain
    assert grid.shape == (columns * rows, count)
    assert np.array_equal(grid, plain)
    assert np.array_equal(scattered, plain)


def test_cell_stats_record_rejects_disagreeing_shapes() -> None:
    with pytest.raises(ParameterError, match=r"CellStats shapes disagree: mass \(2,\)"):
        CellStats(mass=np.zeros(2), centroid=np.zeros((3, 2)), mean=np.zeros(2))


def test_results_and_layout_arrays_are_read_only() -> None:
    points, area = cell_centred(4)
    layout = SensorLayout(points, area)
    stats = layout.cell_stats(np.ones(16), HALVES, 0.3)
    for array in (stats.mass, stats.centroid, stats.mean, layout.points, layout.area):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0


VALID = {"points": [[0.5, 0.5]], "density": [1.0], "area": 1.0, "robots": [[0.5, 0.5]]}


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"robots": [0.5, 0.5]}, r"robots has shape \(2,\)"),
        ({"robots": np.empty((0, 2))}, r"robots has shape \(0, 2\)"),
        ({"robots": [[np.nan, 0.5]]}, "robots holds non-finite"),
        ({"points": [[0.5, 1.5]]}, r"points holds points outside .*\[0.0, 1.0\]"),
        ({"density": [1.0, 2.0]}, "density has 2 values; expected 1"),
        ({"density": [np.inf]}, "density holds non-finite"),
        ({"density": ["a"]}, "density = .* is not an array of real"),
        ({"area": -1.0}, r"area = -1.0 is outside .*\[0.0, inf\)"),
        ({"area": [1.0, 1.0]}, r"area has shape \(2,\)"),
        ({"sensing_radius": -0.1}, "sensing_radius = -0.1 is outside"),
        ({"sensing_radius": [0.1, 0.2]}, r"sensing_radius has shape"),
    ],
)
def test_cell_stats_rejects_bad_input_naming_the_parameter(
    change: dict[str, object], match: str
) -> None:
    arguments = {**VALID, "sensing_radius": 0.1, **change}
    with pytest.raises(ParameterError, match=match):
        cell_stats(**arguments)  # type: ignore[arg-type]
