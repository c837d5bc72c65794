"""How a run ended, whatever its layout: without ROS imports, so the headless path needs none."""

from __future__ import annotations

from dataclasses import dataclass, field

from fodiff_core.driver import RunResult
from fodiff_ros.events import RunEventData


@dataclass
class Outcome:
    """How a run on the graph ended."""

    result: RunResult
    complete: bool  # every step of the scenario was recorded
    failures: list[str] = field(default_factory=list)  # field or coordinator failed
    wall_seconds: float = 0.0
    rejected: dict[str, int] = field(default_factory=dict)  # node -> malformed messages
    events: list[RunEventData] = field(default_factory=list)  # robots lost, rejoined; refusals
    robot_exits: list[str] = field(default_factory=list)  # actuators that ended early or failed

    @property
    def exit_code(self) -> int:
        """0 when every node succeeded and the run is complete."""
        return 0 if self.complete and not self.failures else 1
