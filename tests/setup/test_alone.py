"""fodiff_testing.alone: a test marked alone runs while no other test of the run runs."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path

from fodiff_testing.alone import run_slot

WAIT = 10.0  # wall seconds any step of these tests may take


def _enter(folder: Path, alone: bool, order: list[str], name: str, leave: threading.Event) -> None:
    with run_slot(folder, alone=alone):
        order.append(name)
        leave.wait(WAIT)


def _started(folder: Path, alone: bool, order: list[str], name: str) -> threading.Event:
    """A thread that takes the slot, notes ``name`` in ``order`` and leaves once told."""
    leave = threading.Event()
    threading.Thread(target=_enter, args=(folder, alone, order, name, leave), daemon=True).start()
    return leave


def _until(done: Callable[[], bool], timeout: float = WAIT) -> bool:
    deadline = time.monotonic() + timeout
    while not done():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


def test_tests_not_alone_run_together(tmp_path: Path) -> None:
    order: list[str] = []
    first, second = (_started(tmp_path, False, order, name) for name in ("first", "second"))
    assert _until(lambda: len(order) == 2)
    first.set()
    second.set()


def test_a_test_alone_waits_for_the_running_ones_and_then_keeps_the_others_out(
    tmp_path: Path,
) -> None:
    order: list[str] = []
    running = _started(tmp_path, False, order, "running")
    assert _until(lambda: order == ["running"])
    lonely = _started(tmp_path, True, order, "alone")
    time.sleep(0.3)
    later = _started(tmp_path, False, order, "later")  # queues behind the waiting lonely one
    time.sleep(0.3)
    assert order == ["running"]
    running.set()
    assert _until(lambda: order == ["running", "alone"])
    time.sleep(0.3)
    assert order == ["running", "alone"]  # nobody joins it
    lonely.set()
    assert _until(lambda: order == ["running", "alone", "later"])
    later.set()
