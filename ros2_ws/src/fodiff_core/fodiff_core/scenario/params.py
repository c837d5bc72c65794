"""Typed parameter specifications and the generic checks of scenario sections.

Every scenario setting is a dataclass field made with :func:`setting`, which stores a
:class:`ParamSpec` (type, default, range, description) in the field's metadata. The ROS nodes
declare their parameters from these specs; the sections validate themselves with them.
"""

from __future__ import annotations

import array
import dataclasses
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from fodiff_core.errors import ParameterError, check_choice, check_int, check_real

ParamType = Literal["bool", "int", "float", "str", "float_list"]
ParamValue = bool | int | float | str | tuple[float, ...]

_SPEC = "fodiff_spec"
_SECTION = "fodiff_section"


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: dotted name, type, default, allowed range and a one-line description.

    Attributes:
        name: Dotted name as ROS 2 flattens it, e.g. ``field.alpha``.
        type: ``bool``, ``int``, ``float``, ``str`` or ``float_list``.
        default: Value in the paper's static scenario.
        description: One line, with units.
        low: Lower bound (numbers and list elements), None if unbounded.
        high: Upper bound, None if unbounded.
        low_open: The lower bound itself is excluded.
        high_open: The upper bound itself is excluded.
        choices: Allowed strings (``str`` parameters only); empty means any string.
    """

    name: str
    type: ParamType
    default: ParamValue
    description: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = ()

    def check(self, value: Any, *, strict: bool = True) -> ParamValue:
        """Return ``value`` validated and normalised, or raise ParameterError naming the key.

        Args:
            value: The candidate value.
            strict: Demand the exact type ROS 2 would (no int for a float parameter). Python
                callers building dataclasses directly use ``strict=False``.
        """
        if self.type == "bool":
            if not isinstance(value, (bool, np.bool_)):
                raise self._type_error(value)
            return bool(value)
        if self.type == "int":
            return check_int(self.name, value, low=_int_bound(self.low), high=_int_bound(self.high))
        if self.type == "float":
            if strict and not isinstance(value, (float, np.floating)):
                raise self._type_error(value)
            return self._real(self.name, value)
        if self.type == "str":
            if not isinstance(value, str):
                raise self._type_error(value)
            return check_choice(self.name, value, self.choices) if self.choices else value
        return self._float_list(value, strict=strict)

    def _real(self, name: str, value: Any) -> float:
        return check_real(
            name,
            value,
            low=self.low,
            high=self.high,
            low_open=self.low_open,
            high_open=self.high_open,
        )

    def _float_list(self, value: Any, *, strict: bool) -> tuple[float, ...]:
        if isinstance(value, (np.ndarray, array.array)):  # rclpy gives double arrays as array('d')
            value = value.tolist()
        if not isinstance(value, (list, tuple)):
            raise self._type_error(value)
        items = []
        for index, item in enumerate(value):
            if strict and not isinstance(item, (float, np.floating)):
                raise self._type_error(value)
            items.append(self._real(f"{self.name}[{index}]", item))
        return tuple(items)

    def _type_error(self, value: Any) -> ParameterError:
        expected = {"float_list": "list of floats"}.get(self.type, self.type)
        hint = " (ROS 2 rejects integers for float parameters: write e.g. 20.0)"
        return ParameterError(
            f"{self.name} = {value!r} has type {type(value).__name__}; expected {expected}"
            f"{hint if self.type in ('float', 'float_list') else ''}, allowed {self.allowed()}"
        )

    def allowed(self) -> str:
        """Return the allowed range as text, e.g. ``(0.0, 1.0)`` or ``'exact', 'soe'``."""
        if self.type == "bool":
            return "true or false"
        if self.choices:
            return ", ".join(map(repr, self.choices))
        if self.type == "str":
            return "any string"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        low = "-inf" if self.low is None else repr(self.low)
        high = "inf" if self.high is None else repr(self.high)
        return f"{left}{low}, {high}{right}"


def _int_bound(bound: float | None) -> int | None:
    return None if bound is None else int(bound)


def setting(
    default: ParamValue,
    type: ParamType,
    description: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    choices: tuple[str, ...] = (),
) -> Any:
    """Return a dataclass field carrying its ParamSpec (the name is filled in by the walk)."""
    spec = ParamSpec("", type, default, description, low, high, low_open, high_open, choices)
    return dataclasses.field(default=default, metadata={_SPEC: spec})


# Metadata of a field holding a nested section: field(default_factory=..., metadata=SECTION)
SECTION: Mapping[str, bool] = MappingProxyType({_SECTION: True})


def validate_section(obj: Any, prefix: str) -> None:
    """Check and normalise every setting of a frozen section instance in place.

    Args:
        obj: The dataclass instance (called from its ``__post_init__``).
        prefix: Dotted prefix used in error messages, e.g. ``field``.
    """
    for item in dataclasses.fields(obj):
        spec = item.metadata.get(_SPEC)
        if spec is None:
            continue
        named = dataclasses.replace(spec, name=f"{prefix}.{item.name}")
        value = named.check(getattr(obj, item.name), strict=False)
        object.__setattr__(obj, item.name, value)


def walk(obj: Any, prefix: str = "") -> Iterator[tuple[ParamSpec, ParamValue]]:
    """Yield (spec with its dotted name, current value) for every setting, in field order."""
    for item in dataclasses.fields(obj):
        name = f"{prefix}{item.name}"
        value = getattr(obj, item.name)
        if item.metadata.get(_SECTION):
            yield from walk(value, f"{name}.")
        else:
            yield dataclasses.replace(item.metadata[_SPEC], name=name), value


def rebuild(obj: Any, nested: dict[str, Any]) -> Any:
    """Return a copy of section ``obj`` with the values of a nested mapping replaced."""
    changes = {}
    for item in dataclasses.fields(obj):
        if item.name not in nested:
            continue
        value = nested[item.name]
        if item.metadata.get(_SECTION):
            value = rebuild(getattr(obj, item.name), value)
        changes[item.name] = value
    return dataclasses.replace(obj, **changes)
