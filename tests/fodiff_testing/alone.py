"""Tests that run alone: while one runs, no other test of the same pytest-xdist run does.

Every test of an xdist run holds the run's slot lock: shared, or exclusive for a test marked
``alone`` (one whose assertions a busy CPU can break, e.g. every sample of a depth-1 topic).
An exclusive taker first closes the gate, so that shared takers queue behind it instead of
keeping the slot forever; both are ``flock`` locks, dropped by the kernel if a worker dies.
A wait for them is bounded by the test's pytest-timeout.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path


def _locked(path: Path, operation: int) -> int:
    """A descriptor of ``path`` (created if missing) holding the flock ``operation``."""
    descriptor = os.open(path, os.O_RDONLY | os.O_CREAT | os.O_CLOEXEC, 0o444)
    try:
        fcntl.flock(descriptor, operation)
    except BaseException:  # the test's timeout, while waiting
        os.close(descriptor)
        raise
    return descriptor


@contextlib.contextmanager
def run_slot(folder: Path, *, alone: bool) -> Iterator[None]:
    """Hold the slot of the run whose workers share ``folder``: alone, or with the others."""
    mode = fcntl.LOCK_EX if alone else fcntl.LOCK_SH
    gate = _locked(folder / "fodiff-gate.lock", mode)
    try:
        slot = _locked(folder / "fodiff-slot.lock", mode)
    finally:
        if not alone:  # a shared taker only passes the gate
            os.close(gate)
    try:
        yield
    finally:
        os.close(slot)  # closing a descriptor releases its lock
        if alone:
            os.close(gate)
