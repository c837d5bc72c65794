"""Sensing: the static sensor network and what its sensors read."""

from fodiff_core.sensing.network import SensorNetwork

__all__ = ["SensorNetwork"]
