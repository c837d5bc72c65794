"""Declare ROS parameters from fodiff_core's parameter specs and read them back validated.

Every parameter gets a ParameterDescriptor with its type, its range (where both bounds are
finite) and a description that states units and the allowed range. Values are checked again by
the core's ParamSpec, which also enforces open bounds that ROS ranges cannot express.
"""

from __future__ import annotations

import array
import difflib
import math
from collections.abc import Iterable
from typing import Any

from fodiff_core.errors import ParameterError
from fodiff_core.scenario import ParamSpec, Scenario, parameter_specs
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType
from rclpy.exceptions import (
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterException,
)
from rclpy.node import Node
from rclpy.parameter import Parameter

_ROS_TYPES = {
    "bool": ParameterType.PARAMETER_BOOL,
    "int": ParameterType.PARAMETER_INTEGER,
    "float": ParameterType.PARAMETER_DOUBLE,
    "str": ParameterType.PARAMETER_STRING,
    "float_list": ParameterType.PARAMETER_DOUBLE_ARRAY,
}


def descriptor(spec: ParamSpec) -> ParameterDescriptor:
    """Return the ROS descriptor of ``spec``: type, description, range."""
    result = ParameterDescriptor(
        name=spec.name,
        type=_ROS_TYPES[spec.type],
        description=spec.description,
        additional_constraints=f"allowed: {spec.allowed()}",
        read_only=True,
    )
    low, high = spec.low, spec.high
    if low is None or high is None:
        return result
    if spec.type == "float" and math.isfinite(low) and math.isfinite(high):
        result.floating_point_range = [
            FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)
        ]
    if spec.type == "int":
        result.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
    return result


def _plain(value: Any) -> Any:
    """ROS returns arrays as array.array; the core's checks take lists."""
    return list(value) if isinstance(value, array.array) else value


def declare(node: Node, specs: Iterable[ParamSpec]) -> dict[str, Any]:
    """Declare every spec on ``node`` and return the values, validated by the specs.

    Raises:
        ParameterError: a value has the wrong type or lies outside its range; the message
            names the parameter, the value and the allowed range.
    """
    values: dict[str, Any] = {}
    for spec in specs:
        default: Any = list(spec.default) if isinstance(spec.default, tuple) else spec.default
        try:
            parameter: Parameter[Any] = node.declare_parameter(
                spec.name, default, descriptor(spec)
            )
        except (InvalidParameterTypeException, InvalidParameterValueException) as err:
            raise ParameterError(
                f"{spec.name}: {err}; expected {spec.type}, allowed {spec.allowed()}"
            ) from err
        except ParameterException as err:
            raise ParameterError(f"{spec.name}: {err}") from err
        values[spec.name] = spec.check(_plain(parameter.value))
    return values


def reject_unknown(node: Node) -> None:
    """Refuse parameters given to ``node`` (file or command line) that it never declared.

    ROS ignores such values silently, so a typo in a parameter file would go unnoticed.

    Raises:
        ParameterError: naming the first unknown parameter and the closest known one.
    """
    given = getattr(node, "_parameter_overrides", {})  # rclpy keeps no public view of them
    unknown = sorted(name for name in given if not node.has_parameter(name))
    if unknown:
        close = difflib.get_close_matches(unknown[0], node.get_parameters_by_prefix(""), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ParameterError(
            f"unknown parameter {unknown[0]!r} for node {node.get_name()!r}{hint}"
        )


def declare_scenario(node: Node) -> Scenario:
    """Declare every scenario parameter on ``node`` and build the validated Scenario."""
    return Scenario.from_parameters(declare(node, parameter_specs()))
