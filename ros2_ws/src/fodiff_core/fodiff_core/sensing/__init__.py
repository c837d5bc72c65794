"""Sensing: the static sensor network, what its sensors read, their noise, onboard sensors."""

from fodiff_core.sensing.network import SensorNetwork
from fodiff_core.sensing.noise import SensorNoise
from fodiff_core.sensing.onboard import OnboardSensor
from fodiff_core.sensing.readings import FieldReadings

__all__ = ["FieldReadings", "OnboardSensor", "SensorNetwork", "SensorNoise"]
