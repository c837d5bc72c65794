"""How a run ended, whatever its layout: without ROS imports, so the headless path needs none."""

from __future__ import annotations

from dataclasses import dataclass, field

from fodiff_core.driver import RunResult


@dataclass
class Outcome:
    """How a run on the graph ended."""

    result: RunResult
    complete: bool  # every step of the scenario was recorded
    failures: list[str] = field(default_factory=list)  # one line per node that failed
    wall_seconds: float = 0.0
    rejected: dict[str, int] = field(default_factory=dict)  # node -> malformed messages

    @property
    def exit_code(self) -> int:
        """0 when every node succeeded and the run is complete."""
        return 0 if self.complete and not self.failures else 1
