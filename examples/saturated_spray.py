"""A spray law of one's own: proportional, saturated at a rate limit.

``u_s = max(-h_pr phibar, -limit)``: the proportional term of eq. (26) without the integral,
clamped so that no robot sprays faster than ``limit`` (amount per second), as a real pump
does. fodiff still clips positive rates to 0 and enforces ``spray.capacity``.

Use it from a scenario file, with the repository root on ``PYTHONPATH``::

    spray:
      law: "examples.saturated_spray:SaturatedSpray"
      law_params: "limit=0.5"

The interface (docs/core_api.md, "Control laws"): built as ``SaturatedSpray(gains, dt,
robots, **law_params)``; from ``control.t_on`` on, ``rate(means)`` once a step with one mean
per robot, returning one rate per robot.
"""

from __future__ import annotations

import numpy as np
from fodiff_core.control import SprayGains
from fodiff_core.errors import check_real


class SaturatedSpray:
    """Proportional spray ``-h_pr phibar`` (``spray.hpr``), no faster than ``limit``."""

    def __init__(self, gains: SprayGains, dt: float, robots: int, *, limit: float) -> None:
        """Take the gain from ``spray.hpr``; ``limit`` (> 0) from ``spray.law_params``."""
        del dt, robots  # no state: the law is memoryless
        self.gain = gains.hpr
        self.limit = check_real("limit", limit, low=0.0, low_open=True)

    def rate(self, means: np.ndarray) -> np.ndarray:
        """The rates for the robots' means ``phibar``, ``(robots,)``, each >= ``-limit``."""
        rates: np.ndarray = np.maximum(-self.gain * means, -self.limit)
        return rates
