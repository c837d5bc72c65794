"""Bounded waits for tests that spin rclpy executors."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

DEFAULT_TIMEOUT = 20.0


def spin_until(
    executor: Any, done: Callable[[], bool], timeout: float = DEFAULT_TIMEOUT
) -> bool:
    """Spin ``executor`` until ``done()`` is true or ``timeout`` seconds have passed."""
    deadline = time.monotonic() + timeout
    while not done():
        if time.monotonic() > deadline:
            return False
        executor.spin_once(timeout_sec=0.05)
    return True
