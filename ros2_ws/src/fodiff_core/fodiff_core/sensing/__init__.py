"""Sensing: the static sensor network, what its sensors read, and their noise."""

from fodiff_core.sensing.network import SensorNetwork
from fodiff_core.sensing.noise import SensorNoise

__all__ = ["SensorNetwork", "SensorNoise"]
