"""Grid geometry: node layout, trapezoid weights, sensors."""

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import Grid


def test_default_grid_has_31x31_nodes_and_29x29_sensors():
    grid = Grid()
    assert grid.shape == (31, 31)
    assert grid.sensor_positions().shape == (29 * 29, 2)
    assert grid.sensors(np.zeros(grid.shape)).shape == (29, 29)


def test_node_weights_are_cells_half_cells_and_quarter_cells_summing_to_area():
    grid = Grid(nx=4, ny=5)
    w = grid.node_weights()
    cell = 1 / 20
    assert w[2, 2] == pytest.approx(cell)
    assert w[0, 2] == pytest.approx(cell / 2)
    assert w[2, 0] == pytest.approx(cell / 2)
    assert w[0, 0] == pytest.approx(cell / 4)
    assert w[-1, -1] == pytest.approx(cell / 4)
    assert w.sum() == pytest.approx(1.0, abs=1e-15)


def test_trapezoid_weights_integrate_bilinear_functions_exactly():
    grid = Grid(nx=7, ny=3)
    x, y = np.meshgrid(grid.x(), grid.y())
    integral = np.sum(grid.node_weights() * (1 + 2 * x + 3 * y + 4 * x * y))
    assert integral == pytest.approx(1 + 1 + 1.5 + 1, rel=1e-14)


def test_sensor_positions_are_interior_nodes_row_major():
    grid = Grid(nx=3, ny=4)
    positions = grid.sensor_positions()
    assert positions.shape == (2 * 3, 2)
    np.testing.assert_allclose(positions[0], [1 / 3, 1 / 4])
    np.testing.assert_allclose(positions[1], [2 / 3, 1 / 4])
    np.testing.assert_allclose(positions[2], [1 / 3, 2 / 4])
    field = np.arange(20.0).reshape(grid.shape)
    np.testing.assert_array_equal(grid.sensors(field).ravel(), [5, 6, 9, 10, 13, 14])


@pytest.mark.parametrize(("nx", "ny", "name"), [(1, 30, "nx"), (30, 1, "ny"), (0, 5, "nx")])
def test_grid_smaller_than_3x3_nodes_is_refused(nx, ny, name):
    with pytest.raises(ParameterError, match=rf"{name} = {min(nx, ny)} is outside .*\[2, inf\)"):
        Grid(nx=nx, ny=ny)
