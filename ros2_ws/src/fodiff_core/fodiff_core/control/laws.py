"""Control laws by name: the built-in motion and spray laws, and a user's own classes.

``motion.law`` and ``spray.law`` name a law: ``fopi`` (eq. 20 / 23, eq. 26), ``pi`` (the same
of integer order, beta = 1 / gamma = 1), ``p`` (without the integral term, h_i = 0 /
h_ir = 0), or ``module.path:ClassName``: a user's class, whose interface docs/core_api.md
("Control laws") describes, imported and checked by ``fodiff_core.scenario.laws``. Each step
a user's law gets its inputs read-only and its output is checked. A spray law's output goes
through ``SprayLaw``'s sign and capacity limits, whichever the law.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, Protocol, TypeVar

import numpy as np

from fodiff_core.control.motion import MotionGains, MotionLaw
from fodiff_core.control.spray import FOPISpray, RateLaw, SprayGains, SprayLaw
from fodiff_core.errors import ParameterError
from fodiff_core.scenario.laws import FOPI, MOTION_KIND, PI, SPRAY_KIND, LawKind, P, check_law


class ForceLaw(Protocol):
    """A motion law as ``RobotBatch`` steps it (``MotionLaw``, or a user's class checked)."""

    @property
    def integral(self) -> np.ndarray:
        """The law's integral term, ``(robots, 2)`` (NaN for a law that has none)."""

    def force(self, positions: np.ndarray, centroids: np.ndarray, masses: np.ndarray) -> np.ndarray:
        """The forces of this step, ``(robots, 2)``."""


Gains = TypeVar("Gains", MotionGains, SprayGains)
Law = TypeVar("Law")


def _with(
    law: Callable[[Gains, float, int], Law], **changes: Any
) -> Callable[[Gains, float, int], Law]:
    """``law`` built on its gains with ``changes`` (``pi``: integer order; ``p``: no integral)."""
    return lambda gains, dt, robots: law(dataclasses.replace(gains, **changes), dt, robots)


#: The built-in motion laws, by name: ``(gains, dt, robots) -> law``.
MOTION_LAWS: Mapping[str, Callable[[MotionGains, float, int], ForceLaw]] = MappingProxyType(
    {
        FOPI: MotionLaw,  # eq. (20) / eq. (23)
        PI: _with(MotionLaw, beta=1.0),
        P: _with(MotionLaw, hi=0.0),
    }
)

#: The built-in spray laws, by name: ``(gains, dt, robots) -> law`` (before the limits).
SPRAY_LAWS: Mapping[str, Callable[[SprayGains, float, int], RateLaw]] = MappingProxyType(
    {
        FOPI: FOPISpray,  # eq. (26)
        PI: _with(FOPISpray, gamma=1.0),
        P: _with(FOPISpray, hir=0.0),
    }
)


def motion_law(gains: MotionGains, dt: float, robots: int) -> ForceLaw:
    """The motion law ``gains.law`` of ``robots`` robots (a user's class checked each step).

    Raises:
        ParameterError: the law cannot be built (see ``check_law``), or its constructor
            raised (the error names ``motion.law`` and holds the constructor's).
    """
    law = check_law(MOTION_KIND, gains.law, gains.law_params)
    if law is None:
        return MOTION_LAWS[gains.law](gains, dt, robots)
    instance = _construct(MOTION_KIND, law, gains, dt, robots)
    return _PluginForce(MOTION_KIND, gains.law, instance, robots)


def spray_law(gains: SprayGains, dt: float, robots: int) -> SprayLaw:
    """The spray law ``gains.law`` of ``robots`` robots within ``SprayLaw``'s limits.

    Raises:
        ParameterError: as ``motion_law``, naming ``spray.law``.
    """
    law = check_law(SPRAY_KIND, gains.law, gains.law_params)
    if law is None:
        return SprayLaw(gains, dt, robots, SPRAY_LAWS[gains.law](gains, dt, robots))
    instance = _construct(SPRAY_KIND, law, gains, dt, robots)
    return SprayLaw(gains, dt, robots, _PluginRate(SPRAY_KIND, gains.law, instance, robots))


def _construct(
    kind: LawKind, law: type, gains: MotionGains | SprayGains, dt: float, robots: int
) -> Any:
    """The user's class ``law`` built as ``law(gains, dt, robots, **gains.law_params)``."""
    try:
        return law(gains, dt, robots, **dict(gains.law_params))
    except Exception as err:  # whatever the user's constructor raises, named and kept
        raise ParameterError(
            f"{kind.key} = {gains.law!r}: {law.__name__}(gains, dt, robots, **"
            f"{kind.params_key}) failed: {type(err).__name__}: {err}"
        ) from err


def _read_only(array: np.ndarray) -> np.ndarray:
    """A view of ``array`` the law cannot write through."""
    view = array.view()
    view.flags.writeable = False
    return view


class _Plugin:
    """A user's law: inputs passed read-only, outputs checked (float64, shape, finite)."""

    def __init__(self, kind: LawKind, name: str, law: Any, robots: int) -> None:
        self._kind = kind
        self._name = name
        self._law = law
        self._shape = (robots, *kind.columns)
        self._step = getattr(law, kind.method)

    @property
    def integral(self) -> np.ndarray:
        """The law's ``integral`` attribute, if it has one; NaN otherwise."""
        value = getattr(self._law, "integral", None)
        if value is None:
            return np.full(self._shape, np.nan)
        integral: np.ndarray = np.array(value, dtype=np.float64)
        return integral

    def _call(self, *inputs: np.ndarray) -> np.ndarray:
        result = self._step(*(_read_only(value) for value in inputs))
        refused = f"{self._kind.key} = {self._name!r}: {self._kind.method}() returned"
        expected = f"expected finite reals of shape {self._shape}"
        try:
            output = np.asarray(result, dtype=np.float64)
        except (TypeError, ValueError):
            raise ParameterError(f"{refused} {result!r}; {expected}") from None
        if output.shape != self._shape:
            raise ParameterError(f"{refused} an array of shape {output.shape}; {expected}")
        if not np.isfinite(output).all():
            raise ParameterError(f"{refused} a non-finite value; {expected}")
        return output


class _PluginForce(_Plugin):
    """A user's motion law."""

    def force(self, positions: np.ndarray, centroids: np.ndarray, masses: np.ndarray) -> np.ndarray:
        """The law's forces, checked."""
        return self._call(positions, centroids, masses)


class _PluginRate(_Plugin):
    """A user's spray law."""

    def rate(self, means: np.ndarray) -> np.ndarray:
        """The law's rates, checked."""
        return self._call(means)
