"""Helpers of the tools' tests: paths, the recorded-run record, running entry scripts."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
# Two table rows (t = 1, 2 s) and six centroid refreshes (k = 250, 300, ..., 500).
RECORDED_DURATION = 2.0
PROCESS_TIMEOUT = 60.0  # wall seconds any tool process of these tests may take


@dataclass(frozen=True)
class Recorded:
    """A run recorded once for the tools' tests: its scenario, result, bag and JSON."""

    scenario: Scenario
    result: RunResult
    bag: Path
    summary: Path


def run_script(name: str, args: Sequence[str], timeout: float = PROCESS_TIMEOUT) -> (
    subprocess.CompletedProcess[str]
):
    """Run ``scripts/<name>`` to the end (bounded) and capture its output."""
    return subprocess.run(
        [sys.executable, str(SCRIPTS / name), *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
