"""Spray footprints (the shape g of eq. 10) and spray validation."""

import math

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import SPRAY_SHAPES, Grid, Spray, SprayShape, footprint, footprints
from fodiff_core.pde.spray import spray_inflow

GRID = Grid(nx=30, ny=30)


@pytest.mark.parametrize("kind", sorted(SPRAY_SHAPES))
@pytest.mark.parametrize("position", [(0.5, 0.5), (0.0, 0.0), (0.97, 0.31), (1.0, 0.5)])
def test_every_footprint_has_unit_discrete_integral_even_at_walls(kind, position):
    shares = footprint(GRID, SprayShape(kind=kind), position)
    assert shares.shape == GRID.shape
    assert shares.sum() == pytest.approx(1.0, abs=1e-14)
    assert (shares >= 0).all()


def test_gaussian_footprint_has_the_requested_centre_and_width():
    shape = SprayShape(sigma=0.07)
    shares = footprint(GRID, shape, (0.45, 0.55))
    x, y = np.meshgrid(GRID.x(), GRID.y())
    assert np.sum(shares * x) == pytest.approx(0.45, abs=1e-9)
    assert np.sum(shares * y) == pytest.approx(0.55, abs=1e-9)
    variance = np.sum(shares * (x - 0.45) ** 2)
    assert math.sqrt(variance) == pytest.approx(0.07, rel=1e-6)
    density = shares / GRID.node_weights()
    offset2 = 2 * (0.5 / 30) ** 2  # the nearest nodes are half a spacing off in x and y
    peak = math.exp(-offset2 / (2 * 0.07**2)) / (2 * math.pi * 0.07**2)
    assert density.max() == pytest.approx(peak, rel=1e-6)


def test_delta_footprint_is_the_nearest_node():
    shares = footprint(GRID, SprayShape(kind="delta"), (0.41, 0.12))  # nearest (12, 4)
    assert shares[4, 12] == 1.0
    assert np.count_nonzero(shares) == 1


def test_disc_footprint_is_uniform_over_the_nodes_in_the_radius():
    shares = footprint(GRID, SprayShape(kind="disc", radius=0.1), (0.5, 0.5))
    density = shares / GRID.node_weights()
    x, y = np.meshgrid(GRID.x(), GRID.y())
    inside = (x - 0.5) ** 2 + (y - 0.5) ** 2 <= 0.1**2
    assert np.count_nonzero(shares) == inside.sum() == 29
    np.testing.assert_allclose(density[inside], density[inside][0])


def test_disc_smaller_than_the_spacing_keeps_the_nearest_node():
    shares = footprint(GRID, SprayShape(kind="disc", radius=0.001), (0.51, 0.49))
    assert shares[15, 15] == pytest.approx(1.0)


def test_spray_with_nan_or_positive_rate_or_outside_position_is_refused():
    with pytest.raises(ParameterError, match=r"rate = nan is not finite"):
        Spray(position=(0.5, 0.5), rate=float("nan"))
    with pytest.raises(
        ParameterError, match=r"rate = 1.0 is outside the allowed range \(-inf, 0.0"
    ):
        Spray(position=(0.5, 0.5), rate=1.0)
    with pytest.raises(ParameterError, match=r"position x = nan is not finite"):
        Spray(position=(float("nan"), 0.5), rate=-1.0)
    with pytest.raises(ParameterError, match=r"position y = 1.5 is outside"):
        Spray(position=(0.5, 1.5), rate=-1.0)


def test_unknown_shape_and_bad_widths_are_refused():
    with pytest.raises(
        ParameterError, match=r"kind = 'square' is not one of 'delta', 'disc', 'gau"
    ):
        SprayShape(kind="square")
    with pytest.raises(
        ParameterError, match=r"sigma = 0.0 is outside the allowed range \(0.0, inf"
    ):
        SprayShape(sigma=0.0)


POSITIONS = [(0.45, 0.55), (0.0, 1.0), (0.71, 0.02), (0.45, 0.55)]


@pytest.mark.parametrize("kind", sorted(SPRAY_SHAPES))
def test_a_batch_of_sprays_gives_each_spray_its_own_footprint_bit_for_bit(kind):
    shape = SprayShape(kind=kind, radius=0.1)
    batch = footprints(GRID, shape, POSITIONS)
    assert batch.shape == (4, *GRID.shape)
    for row, position in zip(batch, POSITIONS, strict=True):
        np.testing.assert_array_equal(row, footprint(GRID, shape, position))
        np.testing.assert_array_equal(row, footprints(GRID, shape, [position, (0.5, 0.5)])[0])


def test_the_gaussian_is_the_outer_product_of_the_normalised_axis_gaussians():
    shape = SprayShape(sigma=0.05)
    x, y = 0.71, 0.02
    exponent = -0.5 / shape.sigma**2
    gx = np.exp((GRID.x() - x) ** 2 * exponent) * GRID.weights_x()
    gy = np.exp((GRID.y() - y) ** 2 * exponent) * GRID.weights_y()
    np.testing.assert_array_equal(
        footprint(GRID, shape, (x, y)), np.outer(gy / gy.sum(), gx / gx.sum())
    )


@pytest.mark.parametrize("kind", sorted(SPRAY_SHAPES))
def test_spray_inflow_is_the_rate_weighted_sum_of_the_footprints(kind):
    shape = SprayShape(kind=kind, radius=0.1)
    rates = [-1.5, -0.25, -3.0, -0.5]
    expected = np.zeros(GRID.shape)
    for rate, position in zip(rates, POSITIONS, strict=True):
        expected += rate * footprint(GRID, shape, position)
    inflow = spray_inflow(GRID, shape, POSITIONS, rates)
    assert inflow.shape == (math.prod(GRID.shape),)
    np.testing.assert_allclose(inflow, expected.ravel(), rtol=1e-14, atol=1e-14)
    assert math.fsum(inflow) == pytest.approx(sum(rates), rel=1e-14)
