"""Shared pytest fixtures: a fresh ROS domain per test, rclpy contexts, bounded waits.

Every test runs with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and its own ROS_DOMAIN_ID, so
that other ROS processes on this machine (or another pytest run) never see its traffic.
"""

from __future__ import annotations

import itertools
import os
import signal
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"

# Fast DDS accepts domain ids 0..232; start from a per-run offset so concurrent runs differ.
_DOMAIN_RANGE = 200
_domain_counter = itertools.count((os.getpid() * 37) % _DOMAIN_RANGE)


def next_domain_id() -> int:
    """A domain id not used by an earlier test of this run."""
    return 10 + next(_domain_counter) % _DOMAIN_RANGE


def _sigint_ignored() -> bool:
    """Whether this process ignores SIGINT (Linux: the SigIgn mask of /proc/self/status)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("SigIgn:"):
            return bool(int(line.split()[1], 16) & (1 << (signal.SIGINT - 1)))
    return False


@pytest.fixture(autouse=True)
def sigint_for_children() -> None:
    """Start every test's child processes with SIGINT at its default, as a terminal would.

    A test run started in the background of a non-interactive shell (``scripts/test.sh &``)
    ignores SIGINT (POSIX), and its children inherit that: the Ctrl-C tests' processes then
    never stopped. rclpy, uninstalling its handler, may put the ignoring back, so this is
    checked before every test.
    """
    if Path("/proc/self/status").is_file() and _sigint_ignored():
        signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(autouse=True)
def ros_domain_id(monkeypatch: pytest.MonkeyPatch) -> int:
    """Give every test (and every process it starts) its own ROS_DOMAIN_ID."""
    domain = next_domain_id()
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return domain


@pytest.fixture
def rclpy_context(ros_domain_id: int) -> Iterator[Any]:
    """An initialised rclpy context on the test's domain, shut down afterwards."""
    rclpy = pytest.importorskip("rclpy")
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    try:
        yield context
    finally:
        context.try_shutdown()
