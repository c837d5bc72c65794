"""FieldStep: the field node's state machine over the FieldSolver (lockstep steps 1 and 4)."""

from __future__ import annotations

from collections.abc import Sequence

from fodiff_core.errors import StepOrderError
from fodiff_core.pde import FieldSolver
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import FieldReadings
from fodiff_core.system.builders import check_sources_in_square, field_model, point_sources
from fodiff_core.system.snapshots import FieldSnapshot, SprayCommandData, frozen_array


class FieldStep:
    """Owns the field of eq. (10); publishes its state at ``t_k`` and advances it on sprays."""

    def __init__(self, scenario: Scenario, n_steps: int | None = None) -> None:
        """Set up phi at t = 0 (``field.initial``) and the sources, for a run of ``n_steps``.

        Raises:
            ParameterError: a source leaves the unit square within the run (``n_steps``,
                default the scenario's).
        """
        self.n_steps = scenario.n_steps if n_steps is None else n_steps
        check_sources_in_square(scenario, self.n_steps)
        self.scenario = scenario
        self._solver = FieldSolver(
            field_model(scenario), point_sources(scenario), scenario.field.initial_phi()
        )
        self._readings = FieldReadings.of(scenario)

    @property
    def step(self) -> int:
        """Current step k."""
        return self._solver.step

    def state(self) -> FieldSnapshot:
        """The field at ``t_k``: the sensors' readings (flat, row-major) and metrics.

        The readings are ``FieldReadings``': the sensor network's, or with ``sensing.onboard``
        on every interior node's; ``nx``, ``ny`` are their grid's subdivisions
        (``FieldReadings.subdivisions``). They carry the sensor noise of step k
        (``sensing.noise_std``); the metrics are exact.
        """
        metrics = self._solver.metrics()
        nx, ny = self._readings.subdivisions
        readings = self._readings.read(self._solver.phi, self._solver.step)
        return FieldSnapshot(
            step=self._solver.step,
            t=self._solver.t,
            nx=nx,
            ny=ny,
            sensors=frozen_array(readings),
            amount=metrics.amount,
            l2_norm_nodal=metrics.l2_norm_nodal,
            l2_norm=metrics.l2_norm,
            peak=metrics.peak,
            wasted=metrics.wasted,
        )

    def advance(self, commands: Sequence[SprayCommandData]) -> None:
        """Apply the sprays of step k at the robots' positions at ``t_k``; advance to ``t_{k+1}``.

        The sprays are summed in increasing robot id, whatever order they arrived in, so
        the result does not depend on message timing.

        Raises:
            StepOrderError: a command for another step, or two commands from one robot.
            ParameterError: a position outside the unit square or a positive rate.
        """
        ordered = sorted(commands, key=lambda command: command.robot_id)
        ids = [command.robot_id for command in ordered]
        if len(set(ids)) != len(ids):
            raise StepOrderError(f"step {self.step}: several spray commands from robots {ids}")
        for command in ordered:
            if command.step != self.step:
                raise StepOrderError(
                    f"spray command of robot {command.robot_id} is for step {command.step}; "
                    f"the field is at step {self.step}"
                )
        self._solver.advance_sprays(
            [command.position for command in ordered], [command.rate for command in ordered]
        )

    def settle(self) -> None:
        """Do now the part of the next ``advance`` that needs no spray (``FieldSolver.settle``).

        Optional, and it changes no number: the field node calls it once it has published
        the state. Nothing is done at the run's last step, which is never advanced (a
        moving source may leave the square after it).
        """
        if self.step < self.n_steps:
            self._solver.settle()
