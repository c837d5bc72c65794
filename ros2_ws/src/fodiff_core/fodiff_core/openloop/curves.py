"""Robot paths of the paper's eq. (29) form: closed-form ``x(t), y(t)`` on a circle or a line."""

from __future__ import annotations

import math
from dataclasses import dataclass

from fodiff_core.errors import check_real
from fodiff_core.openloop.path import Point


@dataclass(frozen=True)
class CirclePath:
    """A turn of ``period`` s on a circle, eq. (29), started at the angle ``phase``.

    ``x = cx + radius cos(2 pi t / period + phase)``,
    ``y = cy + radius sin(2 pi t / period + phase)``; counter-clockwise as in eq. (29),
    which is ``phase = 0``.
    """

    cx: float
    cy: float
    radius: float
    period: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        check_real("radius", self.radius, low=0.0)
        check_real("period", self.period, low=0.0, low_open=True)
        check_real("phase", self.phase)

    def _angle(self, t: float) -> float:
        return 2.0 * math.pi * t / self.period + self.phase

    def position(self, t: float) -> Point:
        """The point at ``t``, eq. (29)."""
        angle = self._angle(t)
        return (self.cx + self.radius * math.cos(angle), self.cy + self.radius * math.sin(angle))

    def velocity(self, t: float) -> Point:
        """The time derivative of eq. (29) at ``t``: tangent, of speed ``2 pi radius / period``."""
        angle = self._angle(t)
        speed = 2.0 * math.pi * self.radius / self.period
        return (-speed * math.sin(angle), speed * math.cos(angle))

    def surely_inside(self, t_end: float) -> bool:
        """True when the whole circle lies in the unit square: every computed point does too
        (``|cos|, |sin| <= 1`` and rounding is monotone); False does not mean it leaves."""
        del t_end
        return (
            self.cx - self.radius >= 0.0
            and self.cx + self.radius <= 1.0
            and self.cy - self.radius >= 0.0
            and self.cy + self.radius <= 1.0
        )


@dataclass(frozen=True)
class LinePath:
    """A straight line at a constant velocity, eq. (29)'s form for a line.

    ``x = x0 + vx t``, ``y = y0 + vy t``.
    """

    x0: float
    y0: float
    vx: float
    vy: float

    def position(self, t: float) -> Point:
        """The point at ``t``."""
        return (self.x0 + self.vx * t, self.y0 + self.vy * t)

    def velocity(self, t: float) -> Point:
        """The constant velocity."""
        del t
        return (self.vx, self.vy)

    def surely_inside(self, t_end: float) -> bool:
        """Whether the points at 0 and ``t_end`` lie in the unit square: then every computed
        point between does (``x0 + vx t`` rounds monotonically in ``t``)."""
        return all(
            0.0 <= x <= 1.0 and 0.0 <= y <= 1.0
            for x, y in (self.position(0.0), self.position(t_end))
        )
