"""The paper's scenarios (sections 5.2, 5.3), with and without control.

These are the single source of truth: the YAML files in ``fodiff_bringup/config`` are
written from them by :func:`fodiff_core.scenario.yaml_io.export_presets` and a test checks
that the files still match.
"""

from __future__ import annotations

import dataclasses
import math

from fodiff_core.errors import check_choice
from fodiff_core.scenario.model import Scenario


def _uncontrolled(scenario: Scenario, name: str) -> Scenario:
    control = dataclasses.replace(scenario.control, enabled=False)
    run = dataclasses.replace(scenario.run, name=name)
    return dataclasses.replace(scenario, control=control, run=run)


def _moving() -> Scenario:
    """Section 5.3: the source moves on eq. (29); gains of eqs. (31), (32)."""
    static = Scenario()
    return dataclasses.replace(
        static,
        source=dataclasses.replace(static.source, kind="moving"),
        motion=dataclasses.replace(static.motion, hp=9.0, hv=1.0, hi=1.0, beta=0.9),  # eq. (31)
        spray=dataclasses.replace(static.spray, hpr=10.0, hir=10.0, gamma=0.5),  # eq. (32)
        run=dataclasses.replace(static.run, name="moving"),
    )


_STATIC = Scenario()  # section 5.2, eqs. (27), (28)
_MOVING = _moving()

PRESETS: dict[str, Scenario] = {
    "static": _STATIC,
    "moving": _MOVING,
    "static_uncontrolled": _uncontrolled(_STATIC, "static_uncontrolled"),
    "moving_uncontrolled": _uncontrolled(_MOVING, "moving_uncontrolled"),
}
"""Preset scenarios by name; each preset's ``run.name`` is its key."""


def preset(name: str) -> Scenario:
    """Return the preset called ``name``.

    Raises:
        ParameterError: ``name`` is not a preset.
    """
    return PRESETS[check_choice("scenario", name, tuple(PRESETS))]


def swarm(scenario: Scenario, count: int) -> Scenario:
    """``scenario`` with ``count`` robots started on a regular grid (swarm benchmarks, tests).

    The robots sit row by row at ``((c + 1) / (side + 1), (r + 1) / (side + 1))`` with
    ``side = ceil(sqrt(count))``; four robots give the paper's 2 x 2 layout at 1/3 and 2/3.

    Raises:
        ParameterError: ``count`` is outside ``robots.count``'s range.
    """
    side = math.isqrt(count - 1) + 1 if count > 0 else 1
    axis = [(i + 1) / (side + 1) for i in range(side)]
    cells = [(x, y) for y in axis for x in axis][: max(count, 0)]
    robots = dataclasses.replace(
        scenario.robots, count=count, initial_positions=tuple(v for cell in cells for v in cell)
    )
    return dataclasses.replace(scenario, robots=robots)


def with_run_options(
    scenario: Scenario, *, duration: float | None = None, no_control: bool = False
) -> Scenario:
    """``scenario`` cut to ``duration`` seconds and, with ``no_control``, uncontrolled: what
    the ``--duration`` and ``--no-control`` options of the command lines ask for."""
    if no_control:
        scenario = dataclasses.replace(
            scenario, control=dataclasses.replace(scenario.control, enabled=False)
        )
    if duration is not None:
        scenario = dataclasses.replace(
            scenario, run=dataclasses.replace(scenario.run, duration=duration)
        )
    return scenario
