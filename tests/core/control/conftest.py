"""Shared drivers for the control tests."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from fodiff_core.control import Robot

Drive = Callable[..., dict[str, np.ndarray]]


def _drive(
    robot: Robot, steps: int, centroid: object, mass: float = 1.0, mean: float = 0.0
) -> dict[str, np.ndarray]:
    """Run ``steps`` lockstep steps with fixed inputs; return the trajectories.

    ``positions``/``velocities`` hold the states at t_0..t_steps, ``motion``/``spray`` the
    commands at t_0..t_{steps-1}.
    """
    positions, velocities, motion, spray = [robot.position], [robot.velocity], [], []
    for _ in range(steps):
        command = robot.control(robot.t, centroid, mass, mean)
        robot.advance(command.motion)
        motion.append(command.motion)
        spray.append(command.spray_rate)
        positions.append(robot.position)
        velocities.append(robot.velocity)
    return {
        "positions": np.array(positions),
        "velocities": np.array(velocities),
        "motion": np.array(motion),
        "spray": np.array(spray),
    }


@pytest.fixture
def drive() -> Drive:
    """The fixed-input driver."""
    return _drive
