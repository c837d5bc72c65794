"""ROS domain ids handed out machine-wide, so that no two live tests share one.

A test holds its domain id by an exclusive ``flock`` on the id's lock file in one folder
shared by every test run on the machine (as ROS 2's own test tooling does with its domain
coordinator). The kernel drops the lock when the holder closes the file or dies, so a
crashed test run frees its ids by itself. Each process scans the ids from a point of its own
and moves on after every reservation, so a released id is taken again only after the others.
"""

from __future__ import annotations

import contextlib
import fcntl
import itertools
import os
import time
from collections.abc import Iterator
from pathlib import Path

# Fast DDS accepts domain ids 0..232; 0 (everyone's default) and 1..9 are left to people.
DOMAIN_IDS = range(10, 233)
# One folder for every test run of every checkout on this machine.
LOCK_FOLDER = Path("/tmp/fodiff-ros-domains")
# Wall seconds to wait for a free id when all are held, and between two scans.
RESERVE_TIMEOUT = 60.0
RETRY_PERIOD = 0.1

_cursor = itertools.count(os.getpid() * 37)


class DomainsExhaustedError(RuntimeError):
    """Every domain id stayed held by live tests for the whole wait."""


def _try_lock(path: Path) -> int | None:
    """A descriptor of ``path`` locked exclusively by us, or None if someone holds the lock.

    Read-only, and created only when missing: another user's lock file (0o444) opens too,
    also where the kernel refuses O_CREAT on others' files in sticky folders.
    """
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except FileNotFoundError:
        descriptor = os.open(path, os.O_RDONLY | os.O_CREAT | os.O_CLOEXEC, 0o444)
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(descriptor)
        return None
    return descriptor


def _folder(folder: Path) -> Path:
    """``folder``, created writable for every user of the machine if it was missing."""
    if not folder.is_dir():
        folder.mkdir(parents=True, exist_ok=True)
        with contextlib.suppress(PermissionError):  # another user created it meanwhile
            folder.chmod(0o1777)
    return folder


def _reserve_once(folder: Path, ids: range) -> tuple[int, int] | None:
    """One scan of ``ids`` from this process's cursor: (id, its locked descriptor) or None."""
    start = next(_cursor)
    for offset in range(len(ids)):
        domain = ids[(start + offset) % len(ids)]
        descriptor = _try_lock(folder / f"{domain}.lock")
        if descriptor is not None:
            return domain, descriptor
    return None


@contextlib.contextmanager
def reserved_domain(
    folder: Path = LOCK_FOLDER,
    ids: range = DOMAIN_IDS,
    timeout: float = RESERVE_TIMEOUT,
) -> Iterator[int]:
    """A domain id from ``ids`` that no other live holder has, held until the block ends.

    Raises:
        DomainsExhaustedError: every id of ``ids`` stayed held for ``timeout`` seconds.
    """
    _folder(folder)
    deadline = time.monotonic() + timeout
    while (held := _reserve_once(folder, ids)) is None:
        if time.monotonic() > deadline:
            raise DomainsExhaustedError(
                f"all {len(ids)} ROS domain ids {ids.start}..{ids.stop - 1} stayed held "
                f"for {timeout} s (lock files in {folder})"
            )
        time.sleep(RETRY_PERIOD)
    domain, descriptor = held
    try:
        yield domain
    finally:
        os.close(descriptor)  # releases the lock
