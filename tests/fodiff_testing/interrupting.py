"""Run an entry script and act on it (a signal, a kill) once a line of its stderr appears."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from collections.abc import Callable

from fodiff_testing.processes import SCRIPTS, stop


def run_and_act(
    script: str,
    args: list[str],
    line_start: str,
    act: Callable[[subprocess.Popen[str]], None],
    timeout: float = 180.0,
) -> subprocess.CompletedProcess[str]:
    """Run ``scripts/<script> args``; call ``act(process)`` at its first stderr line that
    starts with ``line_start``; return its output once it has ended (bounded by ``timeout``)."""
    process = subprocess.Popen(
        [sys.executable, str(SCRIPTS / script), *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=dict(os.environ),
    )
    assert process.stderr is not None
    assert process.stdout is not None
    lines: list[str] = []

    def read_stderr() -> None:
        assert process.stderr is not None
        acted = False
        for line in process.stderr:
            lines.append(line)
            if not acted and line.startswith(line_start):
                acted = True
                act(process)

    reader = threading.Thread(target=read_stderr)
    reader.start()
    try:
        stdout = process.stdout.read()
        process.wait(timeout=timeout)
    finally:
        stop(process)
        reader.join(timeout=10.0)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, "".join(lines))
