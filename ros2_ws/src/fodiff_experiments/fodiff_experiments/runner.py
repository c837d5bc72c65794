"""One headless run per point: what a Dask worker executes (no ROS, no files).

The document returned is the ``run_system.py --summary-json`` schema (``scenario``,
``control``, ``samples`` every 0.2 s) plus the point's ``key``, its swept ``parameters``
and its ``summary`` row; the sweep's client writes it.
"""

from __future__ import annotations

from typing import Any, TypedDict

from fodiff_core import driver
from fodiff_core.driver import Sample
from fodiff_core.scenario import ParamValue

from fodiff_experiments.metrics import PointSummary, summarise
from fodiff_experiments.points import Point

SAMPLE_EVERY = 0.2
"""Seconds between the samples of a point's JSON (as run_system writes them)."""


class PointDocument(TypedDict):
    """A point's JSON file."""

    scenario: str
    control: bool
    samples: list[Sample]
    key: str
    parameters: dict[str, ParamValue]
    summary: PointSummary


def run_point(point: Point) -> PointDocument:
    """Run ``point``'s scenario with the headless driver and return its document."""
    result = driver.run(point.scenario)
    return PointDocument(
        scenario=point.scenario.run.name,
        control=point.scenario.control.enabled,
        samples=result.samples(SAMPLE_EVERY),
        key=point.key,
        parameters=dict(point.parameters),
        summary=summarise(result),
    )


def is_document(value: Any) -> bool:
    """Whether ``value`` has the keys of a :class:`PointDocument`."""
    return isinstance(value, dict) and set(PointDocument.__annotations__) <= set(value)
