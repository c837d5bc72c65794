"""Gaussian noise on the sensor readings, reproducible step by step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.scenario import Scenario

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class SensorNoise:
    """Independent N(0, std^2) noise on every reading, drawn from a generator seeded by
    ``(seed, step, *stream)``: step k's noise depends on nothing else (not on what was drawn
    before, nor on which process draws it), so runs repeat and every layout reads the same
    numbers.

    Attributes:
        std: Standard deviation, concentration (amount per area); 0 leaves readings exact.
        seed: The run's seed.
        stream: Further words of the generator's seed, telling independent sets of sensors
            apart: ``()`` (seed ``(seed, step)``) the network's.
    """

    std: float = 0.0
    seed: int = 0
    stream: tuple[int, ...] = ()

    @classmethod
    def of(cls, scenario: Scenario) -> SensorNoise:
        """The noise ``sensing.noise_std``, ``sensing.noise_seed`` of the scenario."""
        return cls(scenario.sensing.noise_std, scenario.sensing.noise_seed)

    def apply(self, readings: npt.ArrayLike, step: int) -> FloatArray:
        """Return the readings of step ``step`` plus their noise (the same array if std = 0)."""
        values = np.asarray(readings, dtype=np.float64)
        if self.std == 0.0:
            return values
        generator = np.random.default_rng([self.seed, step, *self.stream])
        return values + generator.normal(0.0, self.std, values.shape)
