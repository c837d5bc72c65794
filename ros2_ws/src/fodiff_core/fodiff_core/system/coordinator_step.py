"""CoordinatorStep: the coordinator node's state machine over the coverage kernels (step 2)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np
import numpy.typing as npt

from fodiff_core.coverage import Assignment, SensorLayout, cell_polygons
from fodiff_core.errors import StepOrderError
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import FieldReadings, OnboardSensor
from fodiff_core.system.builders import sensor_area
from fodiff_core.system.snapshots import (
    CellPolygons,
    CellReport,
    CoverageSnapshot,
    Point,
)


@dataclass(frozen=True, eq=False)
class Partition:
    """Step k's cells of the live robots (eq. 11), before phi at ``t_k`` is known.

    Attributes:
        step: k.
        ids: The live robots' ids, increasing.
        assignment: Each sensor's nearest robot; ``assignment.robots`` in ``ids`` order.
        polygons: Each robot's cell clipped to the unit square, in ``ids`` order, made
            when first read.
    """

    step: int
    ids: tuple[int, ...]
    assignment: Assignment
    polygons: CellPolygons


class CoordinatorStep:
    """Partitions the sensors among the live robots every step; refreshes centroids on schedule.

    Centroids (eq. 13) are refreshed on coverage steps only (``Scenario.is_coverage_step``:
    control on, ``t_k >= t_on`` and k a multiple of ``cvt_period / dt``) and held in
    between; until its first refresh a robot's centroid is its own position (no pull).
    Masses (eq. 12) and means (section 4.5) come every step from the positions at ``t_k``.
    """

    def __init__(self, scenario: Scenario) -> None:
        """Lay out the scenario's sensor network (``sensing``).

        Each sensor weighs the area of its network cell in the masses and centroids (eqs.
        12-13). With ``sensing.onboard`` on, FieldState reads every interior node of the PDE
        grid: the network's sensors are taken from them, and the robots' own readings
        interpolate them all (``FieldReadings``, ``OnboardSensor``). The means reach the
        controllers in the PDE grid's nodal unit whatever the network (``control.unit``).
        """
        self.scenario = scenario
        self._readings = FieldReadings.of(scenario)
        network = self._readings.network
        self._layout = SensorLayout(network.positions(), network.area)
        self._scale = {"nodal": sensor_area(scenario), "density": 1.0}[scenario.control.unit]
        self._onboard = OnboardSensor.of(scenario)
        self._centroids: dict[int, Point] = {}
        self._step = 0

    @property
    def step(self) -> int:
        """The step the next ``update`` must be for."""
        return self._step

    def partition(self, step: int, positions: Mapping[int, npt.ArrayLike]) -> Partition:
        """Split the square among the live robots' positions at ``t_k`` (eq. 11).

        It needs no phi: the coordinator node computes it as soon as the robots' states of
        step k are in, while the field still computes phi at ``t_k``, and ``cover`` then
        only weighs the sensors.

        Args:
            step: k; must be the step the next ``cover`` is for.
            positions: Position at ``t_k`` of each live robot, by id.

        Raises:
            StepOrderError: ``step`` is not the expected step, or no robot is left.
        """
        self._check_step(step)
        ids = tuple(sorted(positions))
        if not ids:
            raise StepOrderError(f"step {step}: no live robot to cover the square")
        robots = np.array([positions[robot_id] for robot_id in ids], dtype=np.float64)
        assignment = self._layout.assign(robots)
        return Partition(
            step=step,
            ids=ids,
            assignment=assignment,
            polygons=CellPolygons(partial(cell_polygons, assignment.robots)),
        )

    def cover(self, partition: Partition, sensors: npt.ArrayLike) -> CoverageSnapshot:
        """Report every cell of ``partition`` for phi at ``t_k``; refresh centroids on schedule.

        Args:
            partition: This step's ``partition``; a robot missing from it is dropped
                (lost) and its held centroid forgotten.
            sensors: FieldState's readings, flat row-major (FieldState.concentration): the
                network's, or every interior node's with ``sensing.onboard`` on.

        Raises:
            StepOrderError: ``partition`` is for another step than the expected one.
        """
        step = partition.step
        self._check_step(step)
        ids = partition.ids
        robots = partition.assignment.robots
        stats = self._layout.stats(
            self._readings.of_network(sensors),
            partition.assignment,
            self.scenario.coverage.sensing_radius,
        )
        # As Python floats at once (bit-exact): indexing numpy arrays robot by robot cost more
        # than the statistics, between processes.
        masses = stats.mass.tolist()
        # sensing.onboard: each robot's own reading replaces its cell's disc mean.
        readings = stats.mean if self._onboard is None else self._onboard.read(sensors, robots)
        means = (readings * self._scale).tolist()
        refreshed = self.scenario.is_coverage_step(step)
        if refreshed:
            centroids = stats.centroid.tolist()
            self._centroids = {robot_id: tuple(centroids[n]) for n, robot_id in enumerate(ids)}
        else:  # forget lost robots; the others hold their centroid, or sit on their position
            self._centroids = {
                robot_id: self._centroids[robot_id]
                for robot_id in ids
                if robot_id in self._centroids
            }
        positions = robots.tolist()
        cells = tuple(
            CellReport(
                robot_id=robot_id,
                centroid=self._centroids.get(robot_id, tuple(positions[n])),
                mass=masses[n],
                mean=means[n],
                polygons=partition.polygons,
                entry=n,
            )
            for n, robot_id in enumerate(ids)
        )
        self._step = step + 1
        return CoverageSnapshot(
            step=step,
            t=step * self.scenario.field.dt,
            refreshed=refreshed,
            unit=self.scenario.control.unit,
            cells=cells,
        )

    def update(
        self, step: int, sensors: npt.ArrayLike, positions: Mapping[int, npt.ArrayLike]
    ) -> CoverageSnapshot:
        """Partition at ``t_k`` and report every live robot's cell: ``cover`` of ``partition``.

        Args:
            step: k; must follow the previous call's step.
            sensors: FieldState's readings, flat row-major (FieldState.concentration).
            positions: Position at ``t_k`` of each live robot, by id; a robot missing here
                is dropped (lost) and its held centroid forgotten.

        Raises:
            StepOrderError: ``step`` is not the expected step, or no robot is left.
        """
        return self.cover(self.partition(step, positions), sensors)

    def _check_step(self, step: int) -> None:
        if step != self._step:
            raise StepOrderError(f"coverage update for step {step}; expected step {self._step}")
