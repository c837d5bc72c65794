"""Helpers of the tools' tests: the recorded-run record and its durations."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from fodiff_core.driver import RunResult
from fodiff_core.scenario import Scenario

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

