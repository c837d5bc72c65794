"""Subprocesses: run an entry script or Python code to its end, read a running one's output
with a timeout, stop one we started by its PID, and read the process table."""

from __future__ import annotations

import os
import queue
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import IO

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
STATIC_YAML = ROOT / "ros2_ws" / "src" / "fodiff_bringup" / "config" / "static.yaml"

# The tests that start a graph of node processes (seven interpreters on two cores) or look at
# their scheduling and CPU placement: under pytest-xdist (--dist loadgroup) they run on one
# worker, one after another, never two graphs of processes at once.
NODE_PROCESSES = pytest.mark.xdist_group("node_processes")


def run_script(script: str, *args: str, timeout: float = 180.0) -> subprocess.CompletedProcess[str]:
    """Run ``scripts/<script> args`` with this test's environment; capture its output."""
    return subprocess.run(
        [sys.executable, str(SCRIPTS / script), *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=dict(os.environ),
        check=False,
    )


def run_python(
    code: str,
    *,
    env: Mapping[str, str] | None = None,
    cwd: Path | None = None,
    timeout: float = 60.0,
) -> subprocess.CompletedProcess[str]:
    """Run ``python -c code`` with ``env`` (default: this test's environment); capture output."""
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=dict(os.environ if env is None else env),
        cwd=cwd,
        check=False,
    )


def process_table() -> Iterator[tuple[int, list[str]]]:
    """Every process as (pid, the fields of /proc/PID/stat after the command name).

    Fields 0, 1 and 2 are the state, the parent's pid and the process group. A process that
    ends while the table is read is left out.
    """
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            yield int(entry.name), stat.rpartition(")")[2].split()


def stop(process: subprocess.Popen[bytes] | subprocess.Popen[str], timeout: float = 10.0) -> None:
    """End a process this test started: SIGTERM, then SIGKILL if it lingers."""
    if process.poll() is None:
        process.terminate()
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait(timeout=timeout)


class Lines:
    """The lines of a child's text stream, read by a thread so that every wait has a timeout."""

    def __init__(self, stream: IO[str]) -> None:
        self.seen: list[str] = []  # the lines taken so far
        self._queue: queue.Queue[str | None] = queue.Queue()  # None: the stream ended
        self._ended = False
        self._reader = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._reader.start()

    def _read(self, stream: IO[str]) -> None:
        for line in stream:
            self._queue.put(line)
        self._queue.put(None)

    def _take(self, timeout: float) -> str | None:
        """The next line, or None when the stream ended or ``timeout`` passed first."""
        if self._ended:
            return None
        try:
            line = self._queue.get(timeout=max(0.0, timeout))
        except queue.Empty:
            return None
        if line is None:
            self._ended = True
            return None
        self.seen.append(line)
        return line

    def until(self, match: Callable[[str], bool], timeout: float) -> str | None:
        """Take lines until one ``match``es (returned); None if the stream ends or time is up."""
        deadline = time.monotonic() + timeout
        while (line := self._take(deadline - time.monotonic())) is not None:
            if match(line):
                return line
        return None

    def text(self, timeout: float) -> str:
        """Everything the stream held, once it ends (or what came within ``timeout``)."""
        self.until(lambda _: False, timeout)
        return "".join(self.seen)
