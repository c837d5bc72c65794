"""The Oustaloup keys (``field.oustaloup_*``, ``control.oustaloup_*``): their settings, and
the checks that need more than one key (the bands' order, Nyquist, fractional orders)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from fodiff_core.errors import ParameterError, check_band
from fodiff_core.scenario.params import setting

if TYPE_CHECKING:
    from fodiff_core.scenario.model import Scenario


def oustaloup_band(default: tuple[float, float], whose: str, switch: str, limit: str = "") -> Any:
    """The setting of an Oustaloup filter's band, used when ``switch`` is ``oustaloup``."""
    return setting(
        default,
        "float_list",
        f"band [w_low, w_high] of the {whose} Oustaloup filter ({switch}: oustaloup), rad/s, "
        f"0 < w_low < w_high{limit}",
        low=0.0,
        low_open=True,
    )


def oustaloup_order(whose: str) -> Any:
    """The setting of an Oustaloup filter's number of zero/pole pairs."""
    return setting(11, "int", f"zero/pole pairs of the {whose} Oustaloup filter", low=1, high=60)


def check_oustaloup(scenario: Scenario) -> None:
    """Refuse a bad Oustaloup band or order at start, naming the key.

    Both bands must be pairs ``0 < w_low < w_high``. With ``control.integral_method:
    oustaloup`` the controllers' Tustin filters also need ``w_high < pi/field.dt`` and
    fractional orders ``motion.beta, spray.gamma < 1``.

    Raises:
        ParameterError: naming the key, its value and the allowed range.
    """
    check_band("field.oustaloup_band", scenario.field.oustaloup_band)
    control = scenario.control
    if control.integral_method != "oustaloup":
        check_band("control.oustaloup_band", control.oustaloup_band)
        return
    check_band("control.oustaloup_band", control.oustaloup_band, high=math.pi / scenario.field.dt)
    for key, order in (
        ("motion.beta", scenario.motion.beta),
        ("spray.gamma", scenario.spray.gamma),
    ):
        if order >= 1.0:
            raise ParameterError(
                f"{key} = {order!r} with control.integral_method = 'oustaloup': Oustaloup's "
                "filter realises fractional integrals only; allowed range (0.0, 1.0), or "
                "control.integral_method 'trapezoid' or 'grunwald'"
            )
