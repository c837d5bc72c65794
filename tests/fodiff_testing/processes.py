"""Subprocesses: run an entry script or Python code to its end, stop one we started by its
PID, and read the process table."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
STATIC_YAML = ROOT / "ros2_ws" / "src" / "fodiff_bringup" / "config" / "static.yaml"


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
