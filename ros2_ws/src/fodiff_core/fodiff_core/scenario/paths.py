"""The open-loop paths the ``motion.*`` keys describe (``motion.path``), built and checked.

``robot_path(scenario, robot_id)`` is robot ``robot_id``'s path (None under CVT motion);
``check_paths`` refuses, when the scenario is made, a path that is malformed or leaves the
unit square during the run, naming the key.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING

from fodiff_core.errors import ParameterError
from fodiff_core.openloop import CirclePath, LinePath, OpenLoopPath, WaypointPath, first_exit

if TYPE_CHECKING:
    from fodiff_core.scenario.model import MotionSettings, Scenario


def waypoint_rows(motion: MotionSettings, count: int) -> tuple[tuple[float, ...], ...]:
    """The rows ``(t, x0, y0, ..., x_{m-1}, y_{m-1})`` of ``motion.waypoints``, validated.

    Raises:
        ParameterError: naming ``motion.waypoints``: rows given while ``motion.path`` is not
            ``waypoints``, none while it is, a row of the wrong length or not numbers, times
            not increasing from > 0, or a point outside the unit square.
    """
    text = motion.waypoints.strip()
    if motion.path != "waypoints":
        if text:
            raise ParameterError(
                f"motion.waypoints is set but motion.path = {motion.path!r}; set motion.path "
                "to 'waypoints' to follow it, or leave motion.waypoints empty"
            )
        return ()
    width = 1 + 2 * count
    shape = f"rows of {width} numbers (t, x0, y0, ..., x{count - 1}, y{count - 1}) separated by ';'"
    if not text:
        raise ParameterError(f"motion.waypoints is empty; motion.path = 'waypoints' needs {shape}")
    rows = []
    previous = 0.0
    for number, line in enumerate(text.split(";")):
        try:
            row = tuple(float(item) for item in line.replace(",", " ").split())
        except ValueError:
            raise ParameterError(
                f"motion.waypoints row {number} = {line.strip()!r} is not numbers; {shape}"
            ) from None
        if len(row) != width or not all(math.isfinite(value) for value in row):
            raise ParameterError(
                f"motion.waypoints row {number} = {line.strip()!r} has {len(row)} numbers; "
                f"robots.count = {count} needs {shape}"
            )
        if not row[0] > previous:
            raise ParameterError(
                f"motion.waypoints row {number}: t = {row[0]!r} s is not after {previous!r} s; "
                "times must increase (t = 0 is robots.initial_positions)"
            )
        outside = [value for value in row[1:] if not 0.0 <= value <= 1.0]
        if outside:
            raise ParameterError(
                f"motion.waypoints row {number} (t = {row[0]!r} s): {outside[0]!r} is outside "
                "the unit square; allowed range [0.0, 1.0]"
            )
        rows.append(row)
        previous = row[0]
    return tuple(rows)


def _waypoints(scenario: Scenario, robot_id: int) -> WaypointPath:
    """From the robot's initial position at t = 0 through its points of ``motion.waypoints``."""
    rows = waypoint_rows(scenario.motion, scenario.robots.count)
    start = scenario.robots.positions()[robot_id]
    return WaypointPath(
        times=(0.0, *(row[0] for row in rows)),
        points=(start, *((row[1 + 2 * robot_id], row[2 + 2 * robot_id]) for row in rows)),
    )


def _circle(scenario: Scenario, robot_id: int) -> CirclePath:
    """Eq. (29) on ``motion.circle_*``, the robots spread evenly: robot i at phase 2 pi i / m."""
    motion = scenario.motion
    return CirclePath(
        cx=motion.circle_cx,
        cy=motion.circle_cy,
        radius=motion.circle_radius,
        period=motion.circle_period,
        phase=2.0 * math.pi * robot_id / scenario.robots.count,
    )


def _line(scenario: Scenario, robot_id: int) -> LinePath:
    """From the robot's initial position at ``motion.line_vx``, ``motion.line_vy``."""
    x0, y0 = scenario.robots.positions()[robot_id]
    return LinePath(x0=x0, y0=y0, vx=scenario.motion.line_vx, vy=scenario.motion.line_vy)


Curve = CirclePath | LinePath

#: The closed-form paths (eq. 29), by ``motion.path``: the builder and the keys it reads.
CURVES: Mapping[str, tuple[Callable[[Scenario, int], Curve], tuple[str, ...]]] = MappingProxyType(
    {
        "circle": (_circle, ("circle_cx", "circle_cy", "circle_radius", "circle_period")),
        "line": (_line, ("line_vx", "line_vy")),
    }
)

#: The paths of ``motion.path``, by name: ``(scenario, robot_id) -> path`` (None: CVT motion).
PATHS: Mapping[str, Callable[[Scenario, int], OpenLoopPath | None]] = MappingProxyType(
    {
        "cvt": lambda scenario, robot_id: None,
        "waypoints": _waypoints,
        **{name: build for name, (build, _) in CURVES.items()},
    }
)


def robot_path(scenario: Scenario, robot_id: int) -> OpenLoopPath | None:
    """Robot ``robot_id``'s open-loop path (``motion.path``), None under CVT motion.

    Every path runs from t = 0, whatever ``control.t_on``.
    """
    return PATHS[scenario.motion.path](scenario, robot_id)


def check_paths(scenario: Scenario) -> None:
    """Refuse a malformed path, or one leaving the unit square at a step of the run.

    Raises:
        ParameterError: naming ``motion.waypoints`` (see ``waypoint_rows``), or
            ``motion.path`` and the keys of its path, the robot, the time and the point.
    """
    motion = scenario.motion
    count = scenario.robots.count
    waypoint_rows(motion, count)  # its points are checked row by row
    if motion.path not in CURVES:
        return
    build, keys = CURVES[motion.path]
    settings = ", ".join(f"motion.{key} = {getattr(motion, key)!r}" for key in keys)
    if motion.path == "circle" and motion.circle_radius == 0.0 and count > 1:
        raise ParameterError(
            f"motion.circle_radius = 0.0 puts the {count} robots of motion.path = 'circle' at "
            "the same point; allowed range (0.0, 1.0] for more than one robot"
        )
    dt, steps = scenario.field.dt, scenario.n_steps
    exits = []
    for robot_id in range(count):
        path = build(scenario, robot_id)
        exit_ = None if path.surely_inside(steps * dt) else first_exit(path, dt, steps)
        if exit_ is not None:
            exits.append((exit_[0], robot_id, exit_[1]))
    if exits:
        t, robot_id, (x, y) = min(exits)  # the first robot out
        raise ParameterError(
            f"motion.path = {motion.path!r} ({settings}) takes robot {robot_id} out of the "
            f"unit square at t = {t:.6g} s, to ({x:.6g}, {y:.6g}); the run lasts "
            f"{steps * dt:.6g} s: choose a path inside [0, 1] x [0, 1] or a shorter "
            "run.duration"
        )
