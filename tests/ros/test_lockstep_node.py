"""LockstepNode: the watchdog ticks less often once the lockstep runs."""

from __future__ import annotations

from typing import Any

import pytest
from fodiff_ros.lockstep_node import (
    STARTUP_WATCHDOG_PERIOD,
    STEPPING_WATCHDOG_PERIOD,
    LockstepNode,
)

pytestmark = pytest.mark.ros


@pytest.mark.parametrize(
    ("timeout", "before", "after"),
    [
        (5.0, STARTUP_WATCHDOG_PERIOD, STEPPING_WATCHDOG_PERIOD),
        (2.0, STARTUP_WATCHDOG_PERIOD, 0.5),  # at least four ticks a timeout
        (0.2, 0.05, 0.05),
    ],
)
def test_the_watchdog_ticks_less_often_once_the_lockstep_runs(
    rclpy_context: Any, timeout: float, before: float, after: float
) -> None:
    node = LockstepNode("watched", context=rclpy_context)
    try:
        timer = node.watchdog(lambda: None, timeout)
        assert timer.timer_period_ns == round(before * 1e9)
        assert not node.started
        node.start_stepping()
        node.start_stepping()  # once is enough
        assert node.started
        assert timer.timer_period_ns == round(after * 1e9)
    finally:
        node.destroy_node()

