"""Entry scripts as subprocesses: run one to its end, or stop one we started, by its PID."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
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


def stop(process: subprocess.Popen[bytes] | subprocess.Popen[str], timeout: float = 10.0) -> None:
    """End a process this test started: SIGTERM, then SIGKILL if it lingers."""
    if process.poll() is None:
        process.terminate()
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait(timeout=timeout)


def interrupt(
    process: subprocess.Popen[str], *, group: bool = False, patience: float = 20.0, tries: int = 3
) -> str:
    """Send SIGINT (to its process group if ``group``) until ``process`` exits; bounded.

    Like a user who presses Ctrl-C again when nothing happens. On a heavily loaded host a
    direct child of pytest once in a while did not act on its first SIGINT (seen in two full
    test runs, 2026-12-12; cause not found). Returns what was seen of the process's signal
    state (``/proc/PID/status``) each time it had to be signalled again, for the assertion
    messages; an empty string when the first SIGINT did it.
    """
    notes = []
    for attempt in range(tries):
        if group:
            os.killpg(process.pid, signal.SIGINT)
        else:
            process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + patience
        while process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        if process.poll() is not None:
            break
        state = signal_state(process.pid)
        notes.append(f"still running {patience:g} s after SIGINT #{attempt + 1}: {state}")
    return "; ".join(notes)


def signal_state(pid: int) -> str:
    """The signal lines of ``/proc/PID/status`` (blocked, ignored, caught, pending)."""
    try:
        lines = Path(f"/proc/{pid}/status").read_text().splitlines()
    except OSError:
        return "gone"
    return " ".join(line.replace("\t", "") for line in lines if line.startswith(("Sig", "ShdPnd")))
