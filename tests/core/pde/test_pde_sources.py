"""Point sources: strengths, paths (eq. 29) and the exact bilinear spreading."""

import math

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import (
    CircularPath,
    ExponentialStrength,
    Grid,
    PointSource,
    StaticPath,
    bilinear_weights,
)


def test_default_strength_is_twenty_e_to_minus_t():
    strength = ExponentialStrength()
    assert strength.value(0.0) == 20.0
    assert strength.value(2.5) == pytest.approx(20 * math.exp(-2.5), rel=1e-15)


def test_circular_path_follows_eq_29():
    path = CircularPath()
    assert path.position(0.0) == pytest.approx((0.8, 0.2))
    assert path.position(12.5) == pytest.approx((0.5, 0.5))
    t = 3.7
    angle = 2 * math.pi * t / 50
    assert path.position(t) == pytest.approx(
        (0.5 + 0.3 * math.cos(angle), 0.2 + 0.3 * math.sin(angle))
    )


def test_static_path_stays_put():
    assert StaticPath().position(123.0) == (0.8, 0.2)


@pytest.mark.parametrize(
    "position", [(0.8, 0.2), (0.0, 0.0), (1.0, 1.0), (0.123, 0.987), (1.0, 0.4)]
)
def test_bilinear_shares_sum_to_one_and_reproduce_the_position(position):
    grid = Grid(nx=7, ny=5)
    indices, shares = bilinear_weights(grid, *position)
    x, y = np.meshgrid(grid.x(), grid.y())
    assert shares.sum() == pytest.approx(1.0, abs=1e-15)
    assert (shares >= 0).all()
    assert shares @ x.ravel()[indices] == pytest.approx(position[0], abs=1e-15)
    assert shares @ y.ravel()[indices] == pytest.approx(position[1], abs=1e-15)


def test_source_on_a_node_goes_to_that_node():
    grid = Grid(nx=10, ny=10)
    indices, shares = bilinear_weights(grid, 0.3, 0.6)
    spread = np.zeros(grid.shape).ravel()
    np.add.at(spread, indices, shares)
    assert spread.reshape(grid.shape)[6, 3] == pytest.approx(1.0)


@pytest.mark.parametrize(("position", "name"), [((1.2, 0.5), "x"), ((0.5, -0.1), "y")])
def test_source_outside_the_square_is_refused(position, name):
    message = rf"{name} = -?[0-9.]+ is outside the allowed range \[0.0, 1.0\]"
    with pytest.raises(ParameterError, match=message):
        StaticPath(*position)
    with pytest.raises(ParameterError, match=rf"{name} = .* outside"):
        bilinear_weights(Grid(), *position)


def test_bad_source_parts_are_refused():
    with pytest.raises(
        ParameterError, match=r"rate = -1.0 is outside the allowed range \[0.0, inf"
    ):
        ExponentialStrength(rate=-1.0)
    with pytest.raises(ParameterError, match=r"period = 0.0 is outside the allowed range \(0.0"):
        CircularPath(period=0.0)
    with pytest.raises(ParameterError, match=r"path = .* is not one of StaticPath, CircularPath"):
        PointSource(path=(0.8, 0.2))  # type: ignore[arg-type]
