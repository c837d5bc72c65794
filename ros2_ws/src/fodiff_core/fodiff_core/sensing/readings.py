"""What the field publishes as its sensors' readings (FieldState.concentration).

With ``sensing.onboard`` off, the sensor network's readings. With it on, the readings at
every interior node of the PDE grid, so that the robots' onboard sensors read the field at
the PDE grid's resolution whatever the network; the network's sensors are a subset of those
nodes (``network_x + 1`` divides ``field.nx``), and their readings are the very numbers the
network alone publishes (noise included), so the CVT sees the same readings either way.
The other nodes carry noise of their own (the same std, seeded ``(seed, step, 1)``): the
onboard sensors are other sensors than the network's.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.scenario import Scenario
from fodiff_core.sensing.network import SensorNetwork
from fodiff_core.sensing.noise import SensorNoise

FloatArray = npt.NDArray[np.float64]

ONBOARD_STREAM = (1,)
"""``SensorNoise.stream`` of the nodes the network does not read."""


@dataclass(frozen=True)
class FieldReadings:
    """The readings FieldState carries, and the network's among them.

    Attributes:
        network: The sensor network.
        noise: The network's noise.
        every_node: Whether every interior node of the PDE grid is read (``sensing.onboard``).
    """

    network: SensorNetwork
    noise: SensorNoise
    every_node: bool = False

    @classmethod
    def of(cls, scenario: Scenario) -> FieldReadings:
        """The readings of the scenario's network, and of every node if ``sensing.onboard``."""
        return cls(
            SensorNetwork.of(scenario), SensorNoise.of(scenario), scenario.sensing.onboard != "off"
        )

    @property
    def subdivisions(self) -> tuple[int, int]:
        """FieldState's ``nx``, ``ny``: the PDE grid's if every node is read, else the network's."""
        grid = self.network.grid if self.every_node else self.network.layout
        return grid.nx, grid.ny

    def read(self, phi: npt.ArrayLike, step: int) -> FloatArray:
        """Step ``step``'s readings, flat row-major, from the PDE grid's nodal ``phi``."""
        sensors = self.noise.apply(self.network.read(phi), step)
        if not self.every_node:
            return sensors
        grid = self.network.grid
        others = dataclasses.replace(self.noise, stream=ONBOARD_STREAM)
        nodes = np.array(others.apply(grid.sensors(np.asarray(phi, dtype=np.float64)), step))
        layout = self.network.layout
        nodes[self.network.among_nodes] = sensors.reshape(layout.ny - 1, layout.nx - 1)
        return nodes.ravel()

    def of_network(self, readings: npt.ArrayLike) -> FloatArray:
        """The network's readings, flat row-major, out of FieldState's ``readings``."""
        if self.every_node:
            return self.network.pick(readings)
        return np.asarray(readings, dtype=np.float64)
