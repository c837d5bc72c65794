"""Sweep points: a scenario per grid combination, keyed by its full parameter set.

A point's key is a hash of every scenario parameter (not only the swept ones), so two
sweeps that reach the same run share its result, and a changed base scenario or duration
never reuses a stale one.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from fodiff_core.errors import ParameterError
from fodiff_core.scenario import ParamValue, Scenario
from fodiff_core.system import check_sources_in_square

from fodiff_experiments.errors import SpecError


@dataclass(frozen=True)
class Point:
    """One run of a sweep: the swept values, the whole scenario and its key."""

    parameters: tuple[tuple[str, ParamValue], ...]
    scenario: Scenario
    key: str

    def label(self) -> str:
        """The swept values as ``key=value`` text (the key for a sweep of no axis)."""
        return describe(self.parameters) or self.key


def describe(parameters: Iterable[tuple[str, ParamValue]]) -> str:
    """``key=value`` pairs joined by spaces."""
    return " ".join(f"{name}={value}" for name, value in parameters)


def scenario_key(scenario: Scenario) -> str:
    """A stable 16-hex-digit hash of every parameter of ``scenario``."""
    text = json.dumps(scenario.to_parameters(), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def with_parameters(base: Scenario, changes: Mapping[str, ParamValue]) -> Scenario:
    """``base`` with the dotted parameters in ``changes`` replaced (validated together)."""
    return Scenario.from_parameters({**base.to_parameters(), **changes})


def make_point(base: Scenario, changes: Mapping[str, ParamValue]) -> Point:
    """The point of ``base`` with ``changes``, checked as a whole scenario.

    Raises:
        SpecError: the combination is not a valid scenario (e.g. a t_on that is not a whole
            number of steps of the swept dt, or a source that leaves the square).
    """
    label = describe(changes.items())
    try:
        scenario = with_parameters(base, changes)
        check_sources_in_square(scenario, scenario.n_steps)
    except ParameterError as err:
        raise SpecError(f"point {label or '(base)'}: {err}") from err
    return Point(tuple(changes.items()), scenario, scenario_key(scenario))


def make_points(
    base: Scenario, combinations: Sequence[Mapping[str, ParamValue]]
) -> list[Point]:
    """One point per combination, in order; combinations reaching the same scenario once."""
    points: dict[str, Point] = {}
    for changes in combinations:
        point = make_point(base, changes)
        points.setdefault(point.key, point)
    return list(points.values())


