"""Actuator sprays ``g(x, y; l_i) u_si`` of eq. (10) and the registry of shape functions g."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_choice, check_real
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


@dataclass(frozen=True)
class SprayShape:
    """The shape function g of eq. (10), a free choice of the paper (docs/architecture.md).

    Every footprint is normalised so that its discrete integral (node weights) is exactly
    1, also when it is cut by a wall: a spray of rate ``u`` removes ``|u|`` per unit time.

    Attributes:
        kind: ``"gaussian"`` (default), ``"delta"`` (nearest node) or ``"disc"`` (uniform
            over the nodes within ``radius``, never fewer than the nearest node).
        sigma: Standard deviation of the gaussian.
        radius: Radius of the disc.
    """

    kind: str = "gaussian"
    sigma: float = 0.05
    radius: float = 0.05

    def __post_init__(self) -> None:
        check_choice("kind", self.kind, tuple(sorted(SPRAY_SHAPES)))
        check_real("sigma", self.sigma, low=0.0, low_open=True)
        check_real("radius", self.radius, low=0.0, low_open=True)


@dataclass(frozen=True)
class Spray:
    """One actuator's spray over a step (eq. 10's ``u_si`` at ``l_i``).

    Attributes:
        position: Where the actuator sprays (its position at the start of the step).
        rate: Spray rate ``u_s <= 0``, amount per unit time (eq. 26 keeps it non-positive).
    """

    position: tuple[float, float]
    rate: float

    def __post_init__(self) -> None:
        if len(self.position) != 2:
            raise ParameterError(f"position = {self.position!r} is not a pair (x, y)")
        check_real("position x", self.position[0], low=0.0, high=1.0)
        check_real("position y", self.position[1], low=0.0, high=1.0)
        check_real("rate", self.rate, high=0.0)


# m positions ((m, 2) array of x, y) -> the (m, ny + 1, nx + 1) amount shares of their sprays
Footprints = Callable[[Grid, SprayShape, FloatArray], FloatArray]


class _Nodes(NamedTuple):
    """A grid's node coordinates and weights, read-only."""

    x: FloatArray
    y: FloatArray
    weights_x: FloatArray
    weights_y: FloatArray
    weights: FloatArray
    xy: FloatArray  # x then y
    weights_xy: FloatArray  # weights_x then weights_y
    axis_of_xy: IntArray  # 0 (x) for the x nodes of ``xy``, then 1 (y)


@lru_cache(maxsize=16)
def _nodes(grid: Grid) -> _Nodes:
    # Every robot sprays every step: build the arrays that depend only on the grid once.
    x, y, weights_x, weights_y = grid.x(), grid.y(), grid.weights_x(), grid.weights_y()
    arrays = (
        x,
        y,
        weights_x,
        weights_y,
        grid.node_weights(),
        np.concatenate([x, y]),
        np.concatenate([weights_x, weights_y]),
        np.repeat(np.arange(2), (x.size, y.size)),
    )
    for array in arrays:
        array.setflags(write=False)
    return _Nodes(*arrays)


# Every robot sprays every step, so each shape spreads all the sprays of a step at once: one
# numpy call per array instead of one per spray (each call costs more than its arithmetic
# here). Row i is computed element by element as a spray alone would be, so it is the same
# bit for bit whatever the other rows.


def _gaussian_factors(grid: Grid, shape: SprayShape, xy: FloatArray) -> FloatArray:
    """The gaussian's axis factors, not normalised: ``(m, nx + ny + 2)``, gx then gy.

    Separable: g = gx(x) gy(y), so the discrete integral factorises too. Both axes in one
    array: the same arithmetic per element in half the numpy calls.
    """
    nodes = _nodes(grid)
    both = nodes.xy - xy.take(nodes.axis_of_xy, axis=1)
    np.square(both, out=both)
    both *= -0.5 / shape.sigma**2
    np.exp(both, out=both)
    both *= nodes.weights_xy
    return both


def _gaussian(grid: Grid, shape: SprayShape, xy: FloatArray) -> FloatArray:
    both = _gaussian_factors(grid, shape, xy)
    gx, gy = both[:, : grid.nx + 1], both[:, grid.nx + 1 :]
    gx /= gx.sum(axis=1, keepdims=True)
    gy /= gy.sum(axis=1, keepdims=True)
    return gy[:, :, np.newaxis] * gx[:, np.newaxis, :]


def _nearest_nodes(grid: Grid, xy: FloatArray) -> tuple[IntArray, ...]:
    """Indices (spray, row, column) of each spray's nearest node."""
    rows = np.rint(xy[:, 1] * grid.ny).astype(np.intp)
    columns = np.rint(xy[:, 0] * grid.nx).astype(np.intp)
    return np.arange(len(xy)), rows, columns


def _delta(grid: Grid, shape: SprayShape, xy: FloatArray) -> FloatArray:
    del shape
    shares = np.zeros((len(xy), *grid.shape))
    shares[_nearest_nodes(grid, xy)] = 1.0
    return shares


def _disc(grid: Grid, shape: SprayShape, xy: FloatArray) -> FloatArray:
    nodes = _nodes(grid)
    x, y = xy[:, 0], xy[:, 1]
    dx = nodes.x[np.newaxis, np.newaxis, :] - x[:, np.newaxis, np.newaxis]
    dy = nodes.y[np.newaxis, :, np.newaxis] - y[:, np.newaxis, np.newaxis]
    inside = dx**2 + dy**2 <= shape.radius**2
    inside[_nearest_nodes(grid, xy)] = True
    shares: FloatArray = np.where(inside, nodes.weights, 0.0)
    shares /= shares.sum(axis=(1, 2), keepdims=True)
    return shares


SPRAY_SHAPES: dict[str, Footprints] = {"delta": _delta, "disc": _disc, "gaussian": _gaussian}


def footprints(
    grid: Grid, shape: SprayShape, positions: Sequence[tuple[float, float]]
) -> FloatArray:
    """Amount shares ``w * g`` of sprays at ``positions``, ``(m, ny + 1, nx + 1)``.

    Each row sums to exactly 1 and is ``footprint(grid, shape, positions[i])`` bit for bit.
    The density g itself is ``footprints / grid.node_weights()``.
    """
    xy = np.array(positions, dtype=np.float64).reshape(-1, 2)
    return SPRAY_SHAPES[shape.kind](grid, shape, xy)


# m positions ((m, 2) array) and rates -> sum_i rate_i w g_i, flat (ny + 1) * (nx + 1)
Inflow = Callable[[Grid, SprayShape, FloatArray, FloatArray], FloatArray]


def _gaussian_inflow(
    grid: Grid, shape: SprayShape, xy: FloatArray, rates: FloatArray
) -> FloatArray:
    # sum_i rate_i / (sx_i sy_i) gy_i outer gx_i: the (m, n) factors, normalised by one
    # scale per spray, never the (m, ny + 1, nx + 1) shares
    both = _gaussian_factors(grid, shape, xy)
    columns = grid.nx + 1
    gx, gy = both[:, :columns], both[:, columns:]
    sums = np.add.reduceat(both, (0, columns), axis=1)
    gy *= (rates / (sums[:, 0] * sums[:, 1]))[:, np.newaxis]
    inflow: FloatArray = np.einsum("iy,ix->yx", gy, gx).ravel()
    return inflow


def _footprint_inflow(
    grid: Grid, shape: SprayShape, xy: FloatArray, rates: FloatArray
) -> FloatArray:
    shares = SPRAY_SHAPES[shape.kind](grid, shape, xy)
    inflow: FloatArray = np.einsum("i,ij->j", rates, shares.reshape(rates.size, -1))
    return inflow


_INFLOWS: dict[str, Inflow] = {"gaussian": _gaussian_inflow}  # else from the footprints


def spray_inflow(
    grid: Grid, shape: SprayShape, positions: Sequence[tuple[float, float]], rates: Sequence[float]
) -> FloatArray:
    """``sum_i rates[i] * footprints(grid, shape, positions)[i]``, flat row-major (eq. 10).

    The amount per unit time the sprays put into each node. The gaussian is summed from its
    axis factors (equal to the footprints' sum to round-off); einsum keeps the sum in
    spray order for every node, so it does not depend on the grid's size or on threads.
    """
    xy = np.array(positions, dtype=np.float64).reshape(-1, 2)
    weights = np.array(rates, dtype=np.float64)
    inflow = _INFLOWS.get(shape.kind, _footprint_inflow)
    return inflow(grid, shape, xy, weights)


def footprint(grid: Grid, shape: SprayShape, position: tuple[float, float]) -> FloatArray:
    """Amount shares ``w * g`` of a spray at ``position``: node array summing to exactly 1.

    The density g itself is ``footprint / grid.node_weights()``.
    """
    shares: FloatArray = footprints(grid, shape, [position])[0]
    return shares
