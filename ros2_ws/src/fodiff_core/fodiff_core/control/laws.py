"""Control laws by name: the built-in motion and spray laws, and a user's own classes.

``motion.law`` and ``spray.law`` name a law: ``fopi`` (eq. 20 / 23, eq. 26), ``pi`` (the same
of integer order, beta = 1 / gamma = 1), ``p`` (without the integral term, h_i = 0 /
h_ir = 0), or ``module.path:ClassName``: a class of a module Python imports (one on
``PYTHONPATH``), whose interface docs/core_api.md ("Control laws") describes. A user's class
is imported and checked when the scenario is made; each step its inputs reach it read-only
and its output is checked. The spray laws' output goes through ``SprayLaw``'s sign and
capacity limits, whichever the law.
"""

from __future__ import annotations

import dataclasses
import difflib
import importlib
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Protocol, TypeVar

import numpy as np

from fodiff_core.control.checks import check_law_params
from fodiff_core.control.motion import MotionGains, MotionLaw
from fodiff_core.control.spray import FOPISpray, RateLaw, SprayGains, SprayLaw
from fodiff_core.errors import ParameterError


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
        "fopi": MotionLaw,  # eq. (20) / eq. (23)
        "pi": _with(MotionLaw, beta=1.0),
        "p": _with(MotionLaw, hi=0.0),
    }
)

#: The built-in spray laws, by name: ``(gains, dt, robots) -> law`` (before the limits).
SPRAY_LAWS: Mapping[str, Callable[[SprayGains, float, int], RateLaw]] = MappingProxyType(
    {
        "fopi": FOPISpray,  # eq. (26)
        "pi": _with(FOPISpray, gamma=1.0),
        "p": _with(FOPISpray, hir=0.0),
    }
)


@dataclass(frozen=True)
class LawKind:
    """A kind of law: its scenario section, the method stepped, its inputs, its output.

    Attributes:
        section: ``motion`` or ``spray``: the keys are ``<section>.law``, ``.law_params``.
        method: The method called each step.
        inputs: That method's arguments, in order.
        columns: The output's shape after the rows: ``(2,)`` for forces, ``()`` for rates.
        built_ins: The built-in laws' names.
    """

    section: str
    method: str
    inputs: tuple[str, ...]
    columns: tuple[int, ...]
    built_ins: tuple[str, ...]

    @property
    def key(self) -> str:
        """The key naming the law."""
        return f"{self.section}.law"

    @property
    def params_key(self) -> str:
        """The key holding the law's own parameters."""
        return f"{self.section}.law_params"


MOTION_KIND = LawKind(
    "motion", "force", ("positions", "centroids", "masses"), (2,), tuple(MOTION_LAWS)
)
SPRAY_KIND = LawKind("spray", "rate", ("means",), (), tuple(SPRAY_LAWS))


def parse_law_params(key: str, text: str) -> tuple[tuple[str, float], ...]:
    """The pairs of ``text``, ``'name: value, name: value'`` (numbers; empty: none).

    Raises:
        ParameterError: naming ``key``: an item not ``name: value``, a name that is not a
            Python identifier, a value that is not a finite number, a name given twice.
    """
    pairs: list[tuple[str, Any]] = []
    for item in filter(None, (part.strip() for part in text.split(","))):
        name, colon, value = item.partition(":")
        try:
            number = float(value)
        except ValueError:
            number = None
        if not colon or number is None:
            raise ParameterError(
                f"{key} = {text!r}: {item!r} is not 'name: number'; write e.g. 'limit: 0.5, "
                "gain: 2.0'"
            )
        pairs.append((name.strip(), number))
    try:
        return check_law_params("law", pairs)
    except ParameterError as err:
        raise ParameterError(f"{key} = {text!r}: {err}") from err


def law_class(kind: LawKind, name: str) -> type:
    """Import the class ``name`` (``module.path:ClassName``) and check its step method.

    Raises:
        ParameterError: naming ``<section>.law`` and why: ``name`` is neither a built-in law
            nor ``module.path:ClassName``, the module does not load, it has no such class,
            or the class has no method ``kind.method`` taking ``kind.inputs``.
    """
    module_name, colon, class_name = name.partition(":")
    if not (colon and module_name and class_name.isidentifier()):
        close = difflib.get_close_matches(name, kind.built_ins, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ParameterError(
            f"{kind.key} = {name!r} is neither a built-in law "
            f"({', '.join(map(repr, kind.built_ins))}) nor 'module.path:ClassName'{hint}"
        )
    try:
        module = importlib.import_module(module_name)
    except Exception as err:  # whatever the module raises while it loads
        raise ParameterError(
            f"{kind.key} = {name!r}: module {module_name!r} does not load "
            f"({type(err).__name__}: {err}); it must be importable, e.g. from PYTHONPATH"
        ) from err
    law = getattr(module, class_name, None)
    if not isinstance(law, type):
        found = "has no" if law is None else "has no class, but an object of type"
        what = class_name if law is None else type(law).__name__
        raise ParameterError(f"{kind.key} = {name!r}: module {module_name!r} {found} {what!r}")
    signature = f"{kind.method}({', '.join(kind.inputs)})"
    method = getattr(law, kind.method, None)
    if not callable(method):
        raise ParameterError(
            f"{kind.key} = {name!r}: class {class_name} lacks the {kind.section} law's "
            f"method {signature}"
        )
    try:
        inspect.signature(method).bind(None, *kind.inputs)  # self, then the inputs
    except TypeError as err:
        raise ParameterError(
            f"{kind.key} = {name!r}: {class_name}.{kind.method} cannot be called as "
            f"{signature}: {err}"
        ) from err
    return law


def check_law(kind: LawKind, name: str, params: tuple[tuple[str, float], ...]) -> type | None:
    """Refuse a law that cannot be built: see ``law_class``, and its constructor must take
    ``(gains, dt, robots, **params)``; a built-in law takes no ``params``. Return the user's
    class (None for a built-in law).

    Raises:
        ParameterError: naming ``<section>.law`` or ``<section>.law_params``, and why.
    """
    given = ", ".join(f"{key}: {value!r}" for key, value in params)
    if name in kind.built_ins:
        if params:
            raise ParameterError(
                f"{kind.params_key} = {given!r}: the built-in {kind.key} {name!r} takes no "
                "parameters; leave it empty"
            )
        return None
    law = law_class(kind, name)
    try:
        inspect.signature(law).bind("gains", 1.0, 1, **dict(params))
    except TypeError as err:
        raise ParameterError(
            f"{kind.key} = {name!r} with {kind.params_key} = {given!r}: the constructor "
            f"{law.__name__}{inspect.signature(law)} cannot be called as "
            f"{law.__name__}(gains, dt, robots, **{kind.params_key}): {err}"
        ) from err
    return law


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
