"""Sweep specifications: ``KEY=SPEC`` texts parsed and checked against the scenario schema.

KEY is a dotted scenario parameter (``spray.gamma``), SPEC a comma-separated list
(``0.4,0.6,0.9``) or an inclusive range ``START:STOP:STEP`` (numbers only). Several axes
make a grid. Every value is checked with the parameter's own :class:`ParamSpec`, so a bad
value gets the scenario's message, before anything runs.
"""

from __future__ import annotations

import difflib
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from fodiff_core.errors import ParameterError
from fodiff_core.scenario import ParamSpec, ParamValue, parameter_specs

from fodiff_experiments.errors import SpecError

_TRUE = {"true": True, "false": False}
_RANGE_TYPES = ("int", "float")
_DIGITS = 12  # range values are rounded to 12 significant digits: 0.4 + 2 * 0.1 is 0.6


@dataclass(frozen=True)
class Axis:
    """One swept parameter and its values, in the order given."""

    key: str
    values: tuple[ParamValue, ...]


def schema() -> dict[str, ParamSpec]:
    """Every scenario parameter by dotted name."""
    return {spec.name: spec for spec in parameter_specs()}


def parse_axis(text: str, specs: Mapping[str, ParamSpec] | None = None) -> Axis:
    """Parse ``KEY=SPEC`` into an :class:`Axis` of checked values.

    Raises:
        SpecError: no ``=``, an unknown key (the message names the nearest known keys), an
            empty spec or item, a range of a non-numeric parameter, a zero step or one of the
            wrong sign, a value of the wrong type or out of range (the scenario's message).
    """
    specs = schema() if specs is None else specs
    key, sep, body = text.partition("=")
    key, body = key.strip(), body.strip()
    if not sep or not key:
        raise SpecError(f"--set {text!r}: expected KEY=SPEC, e.g. spray.gamma=0.4,0.7,1.0")
    spec = specs.get(key)
    if spec is None:
        close = difflib.get_close_matches(key, specs, n=3, cutoff=0.6)
        hint = f"; nearest known: {', '.join(close)}" if close else ""
        raise SpecError(f"--set {text!r}: unknown parameter {key!r}{hint}")
    if spec.type == "float_list":
        raise SpecError(f"--set {text!r}: {key} is a list of floats; lists cannot be swept")
    if not body:
        raise SpecError(f"--set {text!r}: empty spec; give a list a,b,c or a range START:STOP:STEP")
    tokens = _range(text, spec, body) if ":" in body else _items(text, spec, body)
    values = tuple(_checked(text, spec, token) for token in tokens)
    return Axis(key, values)


def _items(text: str, spec: ParamSpec, body: str) -> list[str | ParamValue]:
    items = [item.strip() for item in body.split(",")]
    if not all(items):
        raise SpecError(f"--set {text!r}: empty item in the list {body!r}")
    return list(items)


def _range(text: str, spec: ParamSpec, body: str) -> list[str | ParamValue]:
    if spec.type not in _RANGE_TYPES:
        raise SpecError(f"--set {text!r}: {spec.name} is a {spec.type}; only numbers take ranges")
    parts = [part.strip() for part in body.split(":")]
    if len(parts) != 3 or not all(parts):
        raise SpecError(f"--set {text!r}: empty range part; a range is START:STOP:STEP")
    start, stop, step = (_number(text, spec, part) for part in parts)
    if step == 0:
        raise SpecError(f"--set {text!r}: the step of {body!r} is 0; the range never ends")
    if (stop - start) * step < 0:
        direction = "up" if stop > start else "down"
        raise SpecError(
            f"--set {text!r}: the range runs {direction} from {start!r} to {stop!r} but the "
            f"step {step!r} goes the other way (empty range)"
        )
    count = math.floor((stop - start) / step * (1 + 1e-9) + 1e-9) + 1
    if spec.type == "int":
        return [int(start + index * step) for index in range(count)]
    return [float(f"{start + index * step:.{_DIGITS}g}") for index in range(count)]


def _number(text: str, spec: ParamSpec, token: str) -> float:
    value = _converted(text, spec, token)
    if not isinstance(value, (int, float)):  # pragma: no cover - _converted refuses the rest
        raise SpecError(f"--set {text!r}: {token!r} is not a number")
    return float(value)


def _converted(text: str, spec: ParamSpec, token: str) -> ParamValue:
    """The token in the parameter's type; a token that is not gets the scenario's message."""
    try:
        if spec.type == "float":
            return float(token)
        if spec.type == "int":
            return int(token)
        if spec.type == "bool":
            return _TRUE[token.lower()]
    except (ValueError, KeyError):
        pass
    else:
        return token
    try:
        return spec.check(token)  # refuses a str for a number or bool, with its own message
    except ParameterError as err:
        raise SpecError(f"--set {text!r}: {err}") from err


def _checked(text: str, spec: ParamSpec, token: str | ParamValue) -> ParamValue:
    value = _converted(text, spec, token) if isinstance(token, str) else token
    try:
        return spec.check(value)
    except ParameterError as err:
        raise SpecError(f"--set {text!r}: {err}") from err


def grid(axes: Sequence[Axis]) -> list[dict[str, ParamValue]]:
    """Every combination of the axes' values, the first axis varying slowest.

    Raises:
        SpecError: two axes name the same key.
    """
    keys = [axis.key for axis in axes]
    repeated = sorted({key for key in keys if keys.count(key) > 1})
    if repeated:
        raise SpecError(f"--set names {', '.join(repeated)} more than once; give one list each")
    return [
        dict(zip(keys, combination, strict=True))
        for combination in itertools.product(*(axis.values for axis in axes))
    ]
