"""Headless driver: the three step objects in docs/architecture.md's lockstep order, no DDS.

For each step k: the field reports phi at ``t_k``; the coordinator partitions the sensors
among the robots' positions at ``t_k``; each actuator computes its control at ``t_k``, emits
its spray command and integrates to ``t_{k+1}``; the field applies the sprays of step k and
advances to ``t_{k+1}``. The ROS nodes run the same calls on the same data.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple, TypedDict

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_int, check_real
from fodiff_core.scenario import Scenario, steps_in
from fodiff_core.system import (
    ActuatorBatch,
    CoordinatorStep,
    CoverageSnapshot,
    FieldSnapshot,
    FieldStep,
    RejoinedActuator,
    SprayCommandData,
)

FloatArray = npt.NDArray[np.float64]
Progress = Callable[[int, int], None]
"""Progress hook: called as ``progress(step, n_steps)``."""

_METRICS = ("amount", "l2_norm_nodal", "l2_norm", "peak", "wasted")


class Sample(TypedDict):
    """One row of the JSON results."""

    t: float
    amount: float
    l2_norm_nodal: float
    l2_norm: float
    wasted: float


class TableRow(NamedTuple):
    """One row of the paper's Tables 1-2: time, amount and the "state L2 norm"."""

    t: float
    amount: float
    l2_norm_nodal: float


@dataclass(frozen=True, eq=False)
class RunResult:
    """Time series of a run, one row per step k = 0..n (``t_k = k dt``).

    Attributes:
        scenario: The scenario run.
        t: ``(n+1,)`` times.
        amount: ``(n+1,)`` integral of phi.
        l2_norm_nodal: ``(n+1,)`` Euclidean norm of the nodal amounts (the paper's norm).
        l2_norm: ``(n+1,)`` ``sqrt(int phi^2)``.
        peak: ``(n+1,)`` ``max phi``.
        wasted: ``(n+1,)`` cumulative neutraliser clipped away.
        positions: ``(n+1, m, 2)`` robot positions at ``t_k`` (NaN once a robot is lost).
        centroids: ``(n+1, m, 2)`` held centroids at ``t_k`` (NaN once a robot is lost).
        spray_rates: ``(n+1, m)`` spray rates over ``[t_k, t_{k+1}]`` (NaN once lost); the
            last row is never applied (the run ends at ``t_n``).
        refreshed: ``(n+1,)`` True on coverage steps.
    """

    scenario: Scenario
    t: FloatArray
    amount: FloatArray
    l2_norm_nodal: FloatArray
    l2_norm: FloatArray
    peak: FloatArray
    wasted: FloatArray
    positions: FloatArray
    centroids: FloatArray
    spray_rates: FloatArray
    refreshed: npt.NDArray[np.bool_]

    @property
    def n_steps(self) -> int:
        """Number of steps run (rows minus one)."""
        return int(self.t.shape[0]) - 1

    def samples(self, every: float = 0.2) -> list[Sample]:
        """Rows every ``every`` seconds from t = 0 (a whole number of steps).

        Raises:
            ParameterError: ``every`` is not a positive whole number of steps.
        """
        dt = self.scenario.field.dt
        stride = steps_in("every", check_real("every", every, low=0.0, low_open=True), dt)
        return [
            Sample(
                t=float(self.t[k]),
                amount=float(self.amount[k]),
                l2_norm_nodal=float(self.l2_norm_nodal[k]),
                l2_norm=float(self.l2_norm[k]),
                wasted=float(self.wasted[k]),
            )
            for k in range(0, self.n_steps + 1, stride)
        ]

    def to_json(self, path: str | Path, *, overwrite: bool = False, every: float = 0.2) -> Path:
        """Write ``{"scenario", "control", "samples"}`` to ``path``; return the path.

        Raises:
            FileExistsError: ``path`` exists and ``overwrite`` is False.
        """
        target = Path(path)
        document = {
            "scenario": self.scenario.run.name,
            "control": self.scenario.control.enabled,
            "samples": self.samples(every),
        }
        with target.open("w" if overwrite else "x", encoding="utf-8") as stream:
            json.dump(document, stream, indent=2)
            stream.write("\n")
        return target


def paper_table(result: RunResult) -> list[TableRow]:
    """Rows at t = 1, 2, ... s up to the end of the run, as in the paper's Tables 1-2."""
    stride = steps_in("1 s", 1.0, result.scenario.field.dt)
    return [
        TableRow(float(result.t[k]), float(result.amount[k]), float(result.l2_norm_nodal[k]))
        for k in range(stride, result.n_steps + 1, stride)
    ]


class SeriesRecorder:
    """Preallocated time series, filled one step at a time (the driver's and the monitor's).

    Robot rows are indexed by robot id; a robot absent from a step (lost) leaves NaN there.
    The positions at ``t_k`` come from the spray commands of step k, which carry them (the
    position where the robot sprays), so a watcher needs no robot states.
    """

    def __init__(self, n_steps: int, robots: int) -> None:
        rows = n_steps + 1
        self.t = np.zeros(rows)
        self.metrics = {name: np.zeros(rows) for name in _METRICS}
        self.positions = np.full((rows, robots, 2), np.nan)
        self.centroids = np.full((rows, robots, 2), np.nan)
        self.spray_rates = np.full((rows, robots), np.nan)
        self.refreshed = np.zeros(rows, dtype=np.bool_)

    def record(
        self, field: FieldSnapshot, coverage: CoverageSnapshot, commands: list[SprayCommandData]
    ) -> None:
        self.record_field(field)
        k = field.step
        for cell in coverage.cells:
            self.centroids[k, cell.robot_id] = cell.centroid
        for command in commands:
            self.positions[k, command.robot_id] = command.position
            self.spray_rates[k, command.robot_id] = command.rate
        self.refreshed[k] = coverage.refreshed

    def record_field(self, field: FieldSnapshot) -> None:
        """Record the time and the field's metrics of step ``field.step`` only."""
        k = field.step
        self.t[k] = field.t
        for name, series in self.metrics.items():
            series[k] = getattr(field, name)

    def result(self, scenario: Scenario) -> RunResult:
        return RunResult(
            scenario=scenario,
            t=self.t,
            positions=self.positions,
            centroids=self.centroids,
            spray_rates=self.spray_rates,
            refreshed=self.refreshed,
            **self.metrics,
        )


def run(
    scenario: Scenario,
    duration: float | None = None,
    *,
    progress: Progress | None = None,
    progress_every: int = 100,
    lost: Mapping[int, int] | None = None,
    rejoined: Mapping[int, int] | None = None,
    lost_states: Mapping[int, int] | None = None,
) -> RunResult:
    """Run ``scenario`` headless for ``duration`` seconds (default ``run.duration``).

    Args:
        scenario: What to run.
        duration: Simulated time, a whole number of steps; None uses ``run.duration``.
        progress: Called as ``progress(k, n)`` every ``progress_every`` steps and at the end.
        progress_every: Steps between progress calls, >= 1.
        lost: Robot id -> first step it is missing (as when the ROS graph declares it lost):
            from that step on it sends no state and no spray, and the others share its cell.
        rejoined: Robot id -> step it rejoins at (after its loss, as a robot restarted with
            its id does in the ROS graph): from its start position, with fresh controller
            memory (``RejoinedActuator``).
        lost_states: Robot id -> first step without its ActuatorState when that is one step
            after its ``lost`` step, as the coordinator sees a robot that died after sending
            its state: it still has a cell at its loss step but sends no spray there.
            Default: the ``lost`` step (the robot is in no cell from then on).

    Raises:
        ParameterError: a duration that is not a positive whole number of steps, a bad
            ``progress_every``, a ``lost`` entry naming no robot, a ``rejoined`` entry for
            a robot not lost before it, a step with no robot left, or a source that leaves
            the unit square within the run.
    """
    dt = scenario.field.dt
    n_steps = (
        scenario.n_steps
        if duration is None
        else steps_in("duration", check_real("duration", duration, low=0.0), dt)
    )
    check_int("progress_every", progress_every, low=1)
    count = scenario.robots.count
    loss = {
        check_int("lost robot id", robot_id, low=0, high=count - 1): check_int(
            f"lost[{robot_id}]", step, low=0
        )
        for robot_id, step in (lost or {}).items()
    }
    rejoin = _rejoins(loss, rejoined or {})
    _check_someone_live(count, loss, rejoin, n_steps)
    states_loss = {**loss, **_late_losses(loss, lost_states or {})}
    field = FieldStep(scenario, n_steps)
    coordinator = CoordinatorStep(scenario)
    actuators = ActuatorBatch(scenario)  # every robot's ActuatorStep, as arrays
    rejoined_actuators: dict[int, RejoinedActuator] = {}  # fresh controllers, own clocks
    robots = actuators.states()  # ActuatorState(0)
    recorder = SeriesRecorder(n_steps, count)
    # who takes part changes only at these steps: the lists are made again there only
    changes = {0, *loss.values(), *rejoin.values(), *states_loss.values()}
    live: list[int] = []
    in_batch: list[int] = []
    covered: list[int] = []
    for k in range(n_steps + 1):
        if k in changes:
            for robot_id in (i for i, step in rejoin.items() if step == k):  # announced: fresh
                rejoined_actuators[robot_id] = RejoinedActuator(scenario, robot_id, k)
                robots[robot_id] = rejoined_actuators[robot_id].state()
            live = [i for i in range(count) if _live(i, k, loss, rejoin)]
            in_batch = [i for i in live if i not in rejoined_actuators]
            covered = [i for i in range(count) if _live(i, k, states_loss, rejoin)]
        snapshot = field.state()  # 1. FieldState(k)
        coverage = coordinator.update(  # 2. CoverageState(k)
            k, snapshot.sensors, {robot_id: robots[robot_id].position for robot_id in covered}
        )
        commands = actuators.control(k, coverage, in_batch)  # 3. SprayCommand(k)
        if rejoined_actuators:  # in robot id order, as the field sums the sprays
            commands += [each.control_from(coverage) for each in rejoined_actuators.values()]
            commands.sort(key=lambda command: command.robot_id)
        recorder.record(snapshot, coverage, commands)
        if k == n_steps:
            break
        robots = actuators.advance()  # ActuatorState(k+1)
        robots.update({i: actuator.advance() for i, actuator in rejoined_actuators.items()})
        field.advance(commands)  # 4. phi to t_{k+1}
        if progress is not None and (k + 1) % progress_every == 0:
            progress(k + 1, n_steps)
    if progress is not None and n_steps % progress_every != 0:
        progress(n_steps, n_steps)
    return recorder.result(scenario)


def _rejoins(loss: Mapping[int, int], rejoined: Mapping[int, int]) -> dict[int, int]:
    """``rejoined`` checked: each robot lost before the step it rejoins at."""
    checked = {}
    for robot_id, step in rejoined.items():
        if robot_id not in loss:
            raise ParameterError(f"rejoined[{robot_id}]: robot {robot_id} is not lost")
        checked[robot_id] = check_int(f"rejoined[{robot_id}]", step, low=loss[robot_id] + 1)
    return checked


def _late_losses(loss: Mapping[int, int], lost_states: Mapping[int, int]) -> dict[int, int]:
    """``lost_states`` checked: each robot lost, its states lost then or one step later."""
    checked = {}
    for robot_id, step in lost_states.items():
        if robot_id not in loss:
            raise ParameterError(f"lost_states[{robot_id}]: robot {robot_id} is not lost")
        low = loss[robot_id]
        checked[robot_id] = check_int(f"lost_states[{robot_id}]", step, low=low, high=low + 1)
    return checked


def _live(robot_id: int, step: int, loss: Mapping[int, int], rejoin: Mapping[int, int]) -> bool:
    """Whether the robot takes part in ``step``: before its loss, or from its rejoin on."""
    return step < loss.get(robot_id, step + 1) or step >= rejoin.get(robot_id, step + 1)


def _check_someone_live(
    count: int, loss: Mapping[int, int], rejoin: Mapping[int, int], n_steps: int
) -> None:
    """Raise ParameterError if some step of the run would have no robot left."""
    changes = sorted({0, *loss.values(), *rejoin.values()} & set(range(n_steps + 1)))
    for step in changes:
        if count and not any(_live(i, step, loss, rejoin) for i in range(count)):
            raise ParameterError(
                f"lost = {dict(loss)!r} with rejoined = {dict(rejoin)!r} loses every robot at "
                f"step {step}; keep at least one"
            )
