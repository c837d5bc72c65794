"""The vertex-centred grid on the unit square (section 5.1: 30x30 subdivisions, 29x29 sensors)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import check_int

FloatArray = npt.NDArray[np.float64]


def _axis_weights(n: int) -> FloatArray:
    """Trapezoid weights of ``n`` subdivisions of [0, 1]: h inside, h/2 at both ends."""
    weights = np.full(n + 1, 1.0 / n)
    weights[[0, -1]] *= 0.5
    return weights


@dataclass(frozen=True)
class Grid:
    """Vertex-centred ``nx`` x ``ny`` subdivision of the unit square.

    Node ``(i, j)`` sits at ``x = i / nx``, ``y = j / ny``. Node arrays are indexed
    ``[j, i]`` (row = y) with shape ``(ny + 1, nx + 1)``; the ``(ny - 1) x (nx - 1)``
    interior nodes are the sensors. Each node owns the control volume of its trapezoid
    weight (full cell inside, half cell on a wall, quarter cell in a corner).

    Attributes:
        nx: Subdivisions along x, at least 2 (3 nodes).
        ny: Subdivisions along y, at least 2 (3 nodes).
    """

    nx: int = 30
    ny: int = 30

    def __post_init__(self) -> None:
        check_int("nx", self.nx, low=2)
        check_int("ny", self.ny, low=2)

    @property
    def shape(self) -> tuple[int, int]:
        """Shape ``(ny + 1, nx + 1)`` of a node array."""
        return (self.ny + 1, self.nx + 1)

    @property
    def hx(self) -> float:
        """Node spacing along x."""
        return 1.0 / self.nx

    @property
    def hy(self) -> float:
        """Node spacing along y."""
        return 1.0 / self.ny

    def x(self) -> FloatArray:
        """Node abscissae, ``nx + 1`` values from 0 to 1."""
        return np.linspace(0.0, 1.0, self.nx + 1)

    def y(self) -> FloatArray:
        """Node ordinates, ``ny + 1`` values from 0 to 1."""
        return np.linspace(0.0, 1.0, self.ny + 1)

    def weights_x(self) -> FloatArray:
        """Trapezoid weights along x (widths of the control volumes)."""
        return _axis_weights(self.nx)

    def weights_y(self) -> FloatArray:
        """Trapezoid weights along y (heights of the control volumes)."""
        return _axis_weights(self.ny)

    def node_weights(self) -> FloatArray:
        """Areas of the control volumes (trapezoid quadrature weights), summing to 1."""
        return np.outer(self.weights_y(), self.weights_x())

    def sensor_positions(self) -> FloatArray:
        """Positions ``(x, y)`` of the interior nodes, row-major, shape ``(ny-1)*(nx-1) x 2``."""
        xx, yy = np.meshgrid(self.x()[1:-1], self.y()[1:-1])
        return np.column_stack([xx.ravel(), yy.ravel()])

    def sensors(self, field: FloatArray) -> FloatArray:
        """Interior values of a node array ``field``, shape ``(ny - 1, nx - 1)``."""
        return field[1:-1, 1:-1]
