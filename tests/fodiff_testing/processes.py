"""Entry scripts as subprocesses: run one to its end, or stop one we started, by its PID."""

from __future__ import annotations

import os
import subprocess
import sys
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
