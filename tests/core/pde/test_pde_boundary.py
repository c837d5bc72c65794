"""Wall conditions: validation and the terms they add on the nodes."""

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import Boundary, Grid, Wall, assemble_boundary


def test_default_walls_add_nothing_and_fix_no_node():
    terms = assemble_boundary(Grid(nx=4, ny=3), Boundary())
    assert not terms.fixed.any()
    assert not terms.robin_diag.any()
    assert not terms.robin_const.any()


def test_robin_terms_integrate_to_the_wall_length_times_the_coefficients():
    grid = Grid(nx=6, ny=5)
    terms = assemble_boundary(grid, Boundary(left=Wall(p1=2.0, p2=-3.0)))
    left = np.zeros(grid.shape, dtype=bool)
    left[:, 0] = True
    assert terms.robin_const.sum() == pytest.approx(2.0)  # wall length 1
    assert terms.robin_diag.sum() == pytest.approx(-3.0)
    assert not terms.robin_const[~left.ravel()].any()
    corner = terms.robin_const.reshape(grid.shape)
    assert corner[0, 0] == pytest.approx(2.0 / 5 / 2)  # half a face at the corner


def test_corner_between_two_robin_walls_gets_both_half_faces():
    grid = Grid(nx=4, ny=8)
    terms = assemble_boundary(grid, Boundary(left=Wall(p1=1.0), bottom=Wall(p1=10.0)))
    assert terms.robin_const.reshape(grid.shape)[0, 0] == pytest.approx(1.0 / 16 + 10.0 / 8)


def test_dirichlet_wall_fixes_its_nodes_and_overrides_robin_at_its_corners():
    grid = Grid(nx=4, ny=3)
    boundary = Boundary(right=Wall(kind="dirichlet", value=2.5), top=Wall(p1=1.0))
    terms = assemble_boundary(grid, boundary)
    fixed = terms.fixed.reshape(grid.shape)
    assert fixed[:, -1].all()
    assert fixed.sum() == grid.ny + 1
    np.testing.assert_array_equal(terms.fixed_values.reshape(grid.shape)[:, -1], 2.5)
    assert terms.robin_const.reshape(grid.shape)[-1, -1] == 0.0
    assert terms.robin_const.sum() == pytest.approx(1.0 - 1.0 / 8)  # the corner's half face


def test_corner_of_two_dirichlet_walls_takes_the_mean_value():
    grid = Grid(nx=3, ny=3)
    boundary = Boundary(
        left=Wall(kind="dirichlet", value=1.0), bottom=Wall(kind="dirichlet", value=3.0)
    )
    values = assemble_boundary(grid, boundary).fixed_values.reshape(grid.shape)
    assert values[0, 0] == 2.0
    assert values[2, 0] == 1.0
    assert values[0, 2] == 3.0


def test_unknown_wall_kind_is_refused_with_the_choices():
    with pytest.raises(ParameterError, match=r"kind = 'periodic' is not one of 'neumann', 'dir"):
        Wall(kind="periodic")


def test_nan_robin_coefficient_is_refused():
    with pytest.raises(ParameterError, match=r"p2 = nan is not finite"):
        Wall(p2=float("nan"))
