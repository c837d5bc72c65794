"""What every open-loop path gives: a position and a velocity at any time."""

from __future__ import annotations

from typing import Protocol

Point = tuple[float, float]


class OpenLoopPath(Protocol):
    """A robot's given path: where it is and how fast it goes at time ``t`` (s, from 0)."""

    def position(self, t: float) -> Point:
        """The path's point at ``t``."""

    def velocity(self, t: float) -> Point:
        """The path's velocity at ``t``."""


def first_exit(path: OpenLoopPath, dt: float, steps: int) -> tuple[float, Point] | None:
    """The first step time ``t_k = k dt``, ``k <= steps``, whose point lies outside the unit
    square, with that point; None when the path stays inside up to ``t_steps``."""
    for k in range(steps + 1):
        x, y = path.position(k * dt)
        if not (0.0 <= x <= 1.0 and 0.0 <= y <= 1.0):
            return (k * dt, (x, y))
    return None
