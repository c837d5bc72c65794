"""Actuator sprays ``g(x, y; l_i) u_si`` of eq. (10) and the registry of shape functions g."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_choice, check_real
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SprayShape:
    """The shape function g of eq. (10), a free choice of the paper (DESIGN.md).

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


Footprint = Callable[[Grid, SprayShape, float, float], FloatArray]


class _Nodes(NamedTuple):
    """A grid's node coordinates and weights, read-only."""

    x: FloatArray
    y: FloatArray
    weights_x: FloatArray
    weights_y: FloatArray
    weights: FloatArray


@lru_cache(maxsize=16)
def _nodes(grid: Grid) -> _Nodes:
    # Every robot sprays every step: build the arrays that depend only on the grid once.
    arrays = (grid.x(), grid.y(), grid.weights_x(), grid.weights_y(), grid.node_weights())
    for array in arrays:
        array.setflags(write=False)
    return _Nodes(*arrays)


def _gaussian(grid: Grid, shape: SprayShape, x: float, y: float) -> FloatArray:
    # Separable: g = gx(x) gy(y), so the discrete integral factorises too.
    nodes = _nodes(grid)
    gx = nodes.weights_x * np.exp(-0.5 * ((nodes.x - x) / shape.sigma) ** 2)
    gy = nodes.weights_y * np.exp(-0.5 * ((nodes.y - y) / shape.sigma) ** 2)
    return np.outer(gy / gy.sum(), gx / gx.sum())


def _delta(grid: Grid, shape: SprayShape, x: float, y: float) -> FloatArray:
    del shape
    shares = np.zeros(grid.shape)
    shares[round(y * grid.ny), round(x * grid.nx)] = 1.0
    return shares


def _disc(grid: Grid, shape: SprayShape, x: float, y: float) -> FloatArray:
    nodes = _nodes(grid)
    distance2 = (nodes.x[np.newaxis, :] - x) ** 2 + (nodes.y[:, np.newaxis] - y) ** 2
    inside = distance2 <= shape.radius**2
    inside[round(y * grid.ny), round(x * grid.nx)] = True
    shares: FloatArray = np.where(inside, nodes.weights, 0.0)
    return shares / float(shares.sum())


SPRAY_SHAPES: dict[str, Footprint] = {"delta": _delta, "disc": _disc, "gaussian": _gaussian}


def footprint(grid: Grid, shape: SprayShape, position: tuple[float, float]) -> FloatArray:
    """Amount shares ``w * g`` of a spray at ``position``: node array summing to exactly 1.

    The density g itself is ``footprint / grid.node_weights()``.
    """
    rule = SPRAY_SHAPES[shape.kind]
    return rule(grid, shape, float(position[0]), float(position[1]))
