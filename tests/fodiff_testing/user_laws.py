"""Control laws as a user writes them (module.path:ClassName), good and broken, for tests."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from fodiff_core.control import MotionGains, SprayGains


class ProportionalMotion:
    """The force ``h_p (lbar - l)``: what the built-in ``p`` law computes."""

    def __init__(self, gains: MotionGains, dt: float, robots: int) -> None:
        del dt, robots
        self.hp = gains.hp

    def force(self, positions: np.ndarray, centroids: np.ndarray, masses: np.ndarray) -> np.ndarray:
        del masses
        forces: np.ndarray = self.hp * (centroids - positions)
        return forces


class CountingSpray:
    """Sprays ``-rate`` from the first step on and keeps the means it got; every instance
    made is in ``CountingSpray.made``."""

    made: ClassVar[list[CountingSpray]] = []

    def __init__(self, gains: SprayGains, dt: float, robots: int, *, rate: float) -> None:
        del gains, dt
        self.value = -rate
        self.robots = robots
        self.seen: list[np.ndarray] = []
        CountingSpray.made.append(self)

    def rate(self, means: np.ndarray) -> np.ndarray:
        self.seen.append(means.copy())
        return np.full(self.robots, self.value)


class NoRate:
    """A spray law without its step method."""

    def __init__(self, gains: SprayGains, dt: float, robots: int) -> None:
        del gains, dt, robots

    def spray(self, means: np.ndarray) -> np.ndarray:
        return means


class RateOfTwo:
    """A spray law whose step method takes two inputs."""

    def __init__(self, gains: SprayGains, dt: float, robots: int) -> None:
        del gains, dt, robots

    def rate(self, means: np.ndarray, masses: np.ndarray) -> np.ndarray:
        return means + masses


class NoArguments:
    """A spray law whose constructor takes none of (gains, dt, robots)."""

    def rate(self, means: np.ndarray) -> np.ndarray:
        return -means


class WrongShape:
    """A spray law returning one rate for all robots."""

    def __init__(self, gains: SprayGains, dt: float, robots: int) -> None:
        del gains, dt, robots

    def rate(self, means: np.ndarray) -> np.ndarray:
        return np.array(-float(means.sum()))


class Writer:
    """A spray law writing into its input."""

    def __init__(self, gains: SprayGains, dt: float, robots: int) -> None:
        del gains, dt, robots

    def rate(self, means: np.ndarray) -> np.ndarray:
        means[:] = 0.0
        return -means


def not_a_class(gains: SprayGains, dt: float, robots: int) -> None:
    """A function where a class is expected."""
    del gains, dt, robots
