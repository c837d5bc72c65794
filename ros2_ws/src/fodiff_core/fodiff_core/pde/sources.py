"""Point pollution sources: strength in time, path in space (eqs. 29-30), bilinear spreading."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_real
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.intp]


@dataclass(frozen=True)
class ExponentialStrength:
    """Source strength ``s(t) = amplitude * exp(-rate * t)`` (amount per unit time).

    The paper's sources (section 5.2 and eq. 30) are ``20 e^{-t}``; ``rate = 0`` gives a
    constant source.
    """

    amplitude: float = 20.0
    rate: float = 1.0

    def __post_init__(self) -> None:
        check_real("amplitude", self.amplitude)
        check_real("rate", self.rate, low=0.0)

    def value(self, t: float) -> float:
        """Strength at time ``t``."""
        return self.amplitude * math.exp(-self.rate * t)


@dataclass(frozen=True)
class StaticPath:
    """A source that stays at ``(x, y)`` (section 5.2: (0.8, 0.2))."""

    x: float = 0.8
    y: float = 0.2

    def __post_init__(self) -> None:
        check_real("x", self.x, low=0.0, high=1.0)
        check_real("y", self.y, low=0.0, high=1.0)

    def position(self, t: float) -> tuple[float, float]:
        """Position at time ``t`` (always the same)."""
        del t
        return (self.x, self.y)


@dataclass(frozen=True)
class CircularPath:
    """A source moving on a circle, eq. (29).

    ``x = cx + radius cos(2 pi t / period)``, ``y = cy + radius sin(2 pi t / period)``.
    The paper's circle leaves the unit square for part of its period (y < 0 from about
    t = 30.8 s); the solver refuses to place a source outside the square.
    """

    cx: float = 0.5
    cy: float = 0.2
    radius: float = 0.3
    period: float = 50.0

    def __post_init__(self) -> None:
        check_real("cx", self.cx, low=0.0, high=1.0)
        check_real("cy", self.cy, low=0.0, high=1.0)
        check_real("radius", self.radius, low=0.0)
        check_real("period", self.period, low=0.0, low_open=True)

    def position(self, t: float) -> tuple[float, float]:
        """Position at time ``t``, eq. (29)."""
        angle = 2.0 * math.pi * t / self.period
        return (self.cx + self.radius * math.cos(angle), self.cy + self.radius * math.sin(angle))


@dataclass(frozen=True)
class PointSource:
    """A point source ``f_d`` of eq. (10): strength ``s(t)`` at the path's position (eq. 30).

    It injects the amount ``s(t)`` per unit time, whatever its position.
    """

    strength: ExponentialStrength = ExponentialStrength()
    path: StaticPath | CircularPath = StaticPath()

    def __post_init__(self) -> None:
        if not isinstance(self.strength, ExponentialStrength):
            raise ParameterError(f"strength = {self.strength!r} is not one of ExponentialStrength")
        if not isinstance(self.path, StaticPath | CircularPath):
            raise ParameterError(f"path = {self.path!r} is not one of StaticPath, CircularPath")


def bilinear_weights(grid: Grid, x: float, y: float) -> tuple[IndexArray, FloatArray]:
    """Spread a unit amount at ``(x, y)`` bilinearly over the 4 nodes of its cell.

    Returns the flat row-major indices of the 4 nodes and the shares (summing to 1), so
    that the injected amount is exact and the density at a node is ``share / weight``.

    Raises:
        ParameterError: ``(x, y)`` lies outside the unit square.
    """
    check_real("x", x, low=0.0, high=1.0)
    check_real("y", y, low=0.0, high=1.0)
    i = min(int(x * grid.nx), grid.nx - 1)
    j = min(int(y * grid.ny), grid.ny - 1)
    fx = x * grid.nx - i
    fy = y * grid.ny - j
    row = grid.nx + 1
    base = j * row + i
    indices = np.array([base, base + 1, base + row, base + row + 1], dtype=np.intp)
    shares = np.array([(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy])
    return indices, shares
