"""The static sensor network: a regular subset of the PDE grid's interior nodes.

A network of ``n_x`` x ``n_y`` sensors is the interior-node set of a coarser grid of
``(n_x + 1)`` x ``(n_y + 1)`` subdivisions, which must divide the PDE grid's (so every sensor
sits on a PDE node and reads phi there, no interpolation). The full network (every interior
node) is the default, the paper's 29x29 sensors over the 30x30 grid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.pde import Grid
from fodiff_core.scenario import Scenario

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SensorNetwork:
    """The sensors of a scenario: where they are, what area each stands for, what they read.

    Attributes:
        grid: The PDE grid.
        layout: The coarser grid whose interior nodes are the sensors.
    """

    grid: Grid
    layout: Grid

    @classmethod
    def of(cls, scenario: Scenario) -> SensorNetwork:
        """The network ``sensing.network_x`` x ``sensing.network_y`` over the scenario's grid."""
        settings = scenario.field
        per_row, per_column = scenario.sensing.counts(settings.nx, settings.ny)
        return cls(Grid(settings.nx, settings.ny), Grid(per_row + 1, per_column + 1))

    @property
    def subdivisions(self) -> tuple[int, int]:
        """The layout grid's ``(nx, ny)``: FieldState's nx, ny (sensors ``(nx-1) x (ny-1)``)."""
        return self.layout.nx, self.layout.ny

    @property
    def area(self) -> float:
        """Area each sensor stands for (the layout grid's cell), for the masses of eq. (12)."""
        return self.layout.hx * self.layout.hy

    def positions(self) -> FloatArray:
        """``(n, 2)`` sensor positions, row-major (``Grid.sensor_positions`` of the layout)."""
        return self.layout.sensor_positions()

    def read(self, phi: npt.ArrayLike) -> FloatArray:
        """phi at the sensors, flat row-major, from the PDE grid's nodal ``phi`` (ny+1, nx+1)."""
        return self.pick(self.grid.sensors(np.asarray(phi, dtype=np.float64)))

    @property
    def among_nodes(self) -> tuple[slice, slice]:
        """Where the sensors sit in a ``(ny-1, nx-1)`` array of the PDE grid's interior nodes."""
        stride_x = self.grid.nx // self.layout.nx
        stride_y = self.grid.ny // self.layout.ny
        return slice(stride_y - 1, None, stride_y), slice(stride_x - 1, None, stride_x)

    def pick(self, nodes: npt.ArrayLike) -> FloatArray:
        """The sensors' values, flat row-major, out of values at every interior PDE node.

        Args:
            nodes: ``(ny-1)*(nx-1)`` values (flat row-major, or that shape) at the PDE
                grid's interior nodes, e.g. FieldState's readings with ``sensing.onboard`` on.
        """
        values = np.asarray(nodes, dtype=np.float64).reshape(self.grid.ny - 1, self.grid.nx - 1)
        return values[self.among_nodes].ravel()
