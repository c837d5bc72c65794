"""Shared pytest fixtures: a ROS domain of its own per test, rclpy contexts.

Every test runs with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a ROS_DOMAIN_ID that no
other live test on this machine holds (``fodiff_testing.domains``), so that other ROS
processes (another pytest run, another xdist worker) never see its traffic.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import rclpy
from fodiff_testing.alone import run_slot
from fodiff_testing.domains import reserved_domain

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"

# pytest-xdist (``-n 2 --dist loadgroup``) runs the tests of one group on one worker, one
# after another (see fodiff_testing.processes.NODE_PROCESSES). The tests of a session-scoped
# fixture share its group, so that it is made once.
SESSION_FIXTURE_GROUPS = {"recorded": pytest.mark.xdist_group("recorded")}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Put the tests of a session-scoped fixture in the fixture's xdist group."""
    for item in items:
        for fixture in getattr(item, "fixturenames", ()):
            if fixture in SESSION_FIXTURE_GROUPS:
                item.add_marker(SESSION_FIXTURE_GROUPS[fixture])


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
def alone_or_together(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[None]:
    """Under pytest-xdist, a test marked ``alone`` runs while no other test of the run does."""
    if "PYTEST_XDIST_WORKER" not in os.environ:  # one process: one test at a time anyway
        yield
        return
    alone = request.node.get_closest_marker("alone") is not None
    # each worker's base temporary folder lies in the run's own folder
    with run_slot(tmp_path_factory.getbasetemp().parent, alone=alone):
        yield


@pytest.fixture(autouse=True)
def ros_domain_id(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """Give every test (and every process it starts) a ROS_DOMAIN_ID held for it alone."""
    with reserved_domain() as domain:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        yield domain


@pytest.fixture
def rclpy_context(ros_domain_id: int) -> Iterator[Any]:
    """An initialised rclpy context on the test's domain, shut down afterwards."""
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    try:
        yield context
    finally:
        context.try_shutdown()
