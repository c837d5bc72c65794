"""Collocated sensing: each robot's own reading of phi where it is (issue 15's onboard sensor).

The reading is taken from the field's published readings (FieldState, noise included), which
with ``sensing.onboard`` on hold every interior node of the PDE grid whatever the sensor
network (``FieldReadings``): the robot reads the PDE field, not the network. ``point``
interpolates them bilinearly at the robot's position (clamped to the interior nodes' hull,
i.e. constant beyond the outermost ones); ``footprint`` is their mean over the nodes strictly
within ``radius`` of the robot, and the point reading when no node lies that close.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.pde import Grid
from fodiff_core.scenario import Scenario
from fodiff_core.sensing.network import SensorNetwork

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class OnboardSensor:
    """The robots' onboard sensors over a grid's interior-node readings.

    Attributes:
        grid: The grid whose interior nodes the readings are at (the PDE grid).
        kind: ``point`` or ``footprint``.
        radius: The footprint's radius, length.
    """

    grid: Grid
    kind: str = "point"
    radius: float = 0.05

    @classmethod
    def of(cls, scenario: Scenario) -> OnboardSensor | None:
        """The scenario's onboard sensor, None when ``sensing.onboard`` is off."""
        sensing = scenario.sensing
        if sensing.onboard == "off":
            return None
        return cls(SensorNetwork.of(scenario).grid, sensing.onboard, sensing.onboard_radius)

    def read(self, readings: npt.ArrayLike, robots: npt.ArrayLike) -> FloatArray:
        """Each robot's reading, ``(m,)``.

        Args:
            readings: phi at the interior nodes, flat row-major.
            robots: ``(m, 2)`` positions.
        """
        from scipy.interpolate import RegularGridInterpolator  # noqa: PLC0415 (slow import)

        x, y = self.grid.x()[1:-1], self.grid.y()[1:-1]
        values = np.asarray(readings, dtype=np.float64).reshape(y.size, x.size)
        where = np.asarray(robots, dtype=np.float64)
        clamped = np.column_stack(
            [np.clip(where[:, 1], y[0], y[-1]), np.clip(where[:, 0], x[0], x[-1])]
        )
        point: FloatArray = RegularGridInterpolator((y, x), values)(clamped)
        if self.kind == "point":
            return point
        nodes = self.grid.sensor_positions()
        distance2 = ((nodes[:, None, :] - where[None, :, :]) ** 2).sum(axis=-1)
        inside = distance2 < self.radius * self.radius
        count = inside.sum(axis=0)
        total = np.where(inside, values.reshape(-1, 1), 0.0).sum(axis=0)
        return np.where(count > 0, total / np.maximum(count, 1), point)
