"""A robot's open-loop path through waypoints with times, linear between them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fodiff_core.openloop.path import Point


@dataclass(frozen=True)
class WaypointPath:
    """Piecewise-linear path through ``(times[i], points[i])``; held at the last point after.

    Attributes:
        times: Increasing times, s, the first 0.
        points: ``(x, y)`` at each time, inside the unit square.
    """

    times: tuple[float, ...]
    points: tuple[Point, ...]

    def position(self, t: float) -> Point:
        """Where the path is at ``t``."""
        x, y = zip(*self.points, strict=True)
        return (float(np.interp(t, self.times, x)), float(np.interp(t, self.times, y)))

    def velocity(self, t: float) -> Point:
        """The slope of the segment holding ``t`` (from the left end on); 0 after the last."""
        segment = int(np.searchsorted(self.times, t, side="right")) - 1
        if segment >= len(self.times) - 1:
            return (0.0, 0.0)
        span = self.times[segment + 1] - self.times[segment]
        (x0, y0), (x1, y1) = self.points[segment], self.points[segment + 1]
        return ((x1 - x0) / span, (y1 - y0) / span)
