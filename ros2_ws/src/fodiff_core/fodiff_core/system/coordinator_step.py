"""CoordinatorStep: the coordinator node's state machine over the coverage kernels (step 2)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import partial
from itertools import count, repeat
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from fodiff_core.coverage import Assignment, SensorLayout, cell_polygons, cells
from fodiff_core.errors import ParameterError, StepOrderError
from fodiff_core.scenario import Scenario
from fodiff_core.sensing import FieldReadings, OnboardSensor
from fodiff_core.system.builders import sensor_area
from fodiff_core.system.snapshots import (
    CellPolygons,
    CellReport,
    CoverageSnapshot,
    Point,
)


class Partition(NamedTuple):
    """Step k's cells of the live robots (eq. 11), before phi at ``t_k`` is known.

    Everything here depends on the robots' positions only; a step whose robots stand where
    they stood at the step before shares that step's arrays and polygons. A named tuple:
    the coordinator makes one every step, at a third of the cost of a frozen dataclass.

    Attributes:
        step: k.
        ids: The live robots' ids, increasing.
        assignment: Each sensor's nearest robot; ``assignment.robots`` in ``ids`` order.
        discs: The sensors of each cell within its robot's sensing disc (section 4.5).
        polygons: Each robot's cell clipped to the unit square, in ``ids`` order, made
            when first read.
    """

    step: int
    ids: tuple[int, ...]
    assignment: Assignment
    discs: cells.Discs
    polygons: CellPolygons


class CoordinatorStep:
    """Partitions the sensors among the live robots every step; refreshes centroids on schedule.

    Centroids (eq. 13) are refreshed on coverage steps only (``Scenario.is_coverage_step``:
    control on, ``t_k >= t_on`` and k a multiple of ``cvt_period / dt``) and held in
    between; until its first refresh a robot's centroid is its own position (no pull).
    Masses (eq. 12) and means (section 4.5) come every step from the positions at ``t_k``.

    Its inputs are checked where they enter (FieldState and ActuatorState messages, the
    field's and the robots' own steps), so a step checks only their sizes: ``sensors`` must
    be finite and the positions finite points.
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
        nx, ny = self._readings.subdivisions
        self._n_readings = (nx - 1) * (ny - 1)  # FieldState's values: every interior node
        self._scale = {"nodal": sensor_area(scenario), "density": 1.0}[scenario.control.unit]
        self._unit = scenario.control.unit
        self._dt = scenario.field.dt
        self._onboard = OnboardSensor.of(scenario)
        radius = scenario.coverage.sensing_radius  # r_i of section 4.5, the same for all
        self._radius2 = radius * radius
        # Scenario.is_coverage_step, its three settings read once
        self._refreshing = scenario.control.enabled
        self._first_refresh = scenario.control_start_step
        self._cvt_steps = scenario.cvt_steps
        self._centroids: dict[int, Point] = {}  # in ``_held_ids`` order
        self._held_ids: tuple[int, ...] = ()  # the ids ``_centroids`` was last filtered for
        self._last: tuple[bytes, Partition] | None = None  # positions and partition of the last
        self._step = 0

    @property
    def step(self) -> int:
        """The step the next ``update`` must be for."""
        return self._step

    def partition(self, step: int, positions: Mapping[int, npt.ArrayLike]) -> Partition:
        """Split the square among the live robots' positions at ``t_k`` (eq. 11).

        It needs no phi: the coordinator node computes it as soon as the robots' states of
        step k are in, while the field still computes phi at ``t_k``, and ``cover`` then
        only weighs the sensors. Robots at the very positions (bit for bit) of the last
        partition keep its cells.

        Args:
            step: k; must be the step the next ``cover`` is for.
            positions: Position at ``t_k`` of each live robot, by id.

        Raises:
            StepOrderError: ``step`` is not the expected step, or no robot is left.
            ParameterError: a position is not a point (x, y).
        """
        self._check_step(step)
        ids = tuple(sorted(positions))
        if not ids:
            raise StepOrderError(f"step {step}: no live robot to cover the square")
        robots = np.array([positions[robot_id] for robot_id in ids], dtype=np.float64)
        if robots.shape != (len(ids), 2):
            raise ParameterError(f"positions have shape {robots.shape}; expected ({len(ids)}, 2)")
        where = robots.tobytes()
        last = self._last
        if last is not None and last[0] == where and last[1].ids == ids:
            kept = last[1]
            return Partition(step, ids, kept.assignment, kept.discs, kept.polygons)
        assignment = self._layout.assign_valid(robots)
        inside = assignment.distance2 < self._radius2
        discs = cells.discs(assignment.labels, inside, len(ids))
        made = Partition(step, ids, assignment, discs, CellPolygons(partial(cell_polygons, robots)))
        self._last = (where, made)
        return made

    def cover(self, partition: Partition, sensors: npt.ArrayLike) -> CoverageSnapshot:
        """Report every cell of ``partition`` for phi at ``t_k``; refresh centroids on schedule.

        Args:
            partition: This step's ``partition``; a robot missing from it is dropped
                (lost) and its held centroid forgotten.
            sensors: FieldState's readings, flat row-major (FieldState.concentration): the
                network's, or every interior node's with ``sensing.onboard`` on.

        Raises:
            StepOrderError: ``partition`` is for another step than the expected one.
            ParameterError: ``sensors`` does not hold one value per sensor.
        """
        step = partition.step
        self._check_step(step)
        ids = partition.ids
        robots, labels = partition.assignment.robots, partition.assignment.labels
        readings_in = np.asarray(sensors, dtype=np.float64).reshape(-1)
        if readings_in.size != self._n_readings:
            raise ParameterError(
                f"sensors has {readings_in.size} values; expected {self._n_readings}"
            )
        phi = self._readings.of_network(readings_in)
        layout = self._layout
        weights = cells.weights(phi, layout.area)
        mass = cells.masses(weights, labels, len(ids))  # eq. (12)
        # Python floats (bit-exact): indexing numpy arrays robot by robot cost more than the
        # statistics, between processes, and m numpy scalars cost more than m floats.
        scale = self._scale
        # sensing.onboard: each robot's own reading replaces its cell's disc mean.
        if self._onboard is None:
            means = cells.disc_means(phi, partition.discs, scale)
        else:
            readings = self._onboard.read(readings_in, robots).tolist()
            means = [reading * scale for reading in readings]
        refreshed = self._refreshing and step >= self._first_refresh and step % self._cvt_steps == 0
        if refreshed:  # eq. (13), on coverage steps only
            fresh = cells.centroids(weights, layout.x, layout.y, labels, robots, mass=mass)
            self._centroids = dict(zip(ids, map(tuple, fresh.tolist()), strict=True))
            self._held_ids = ids
        elif ids != self._held_ids:  # forget lost robots; the others hold their centroid
            self._centroids = {
                robot_id: self._centroids[robot_id]
                for robot_id in ids
                if robot_id in self._centroids
            }
            self._held_ids = ids
        held = self._centroids
        if len(held) == len(ids):  # every robot holds one (``held`` is in ``ids`` order)
            centroids: Iterable[Point] = held.values()
        else:  # until its first refresh a robot's centroid is its own position
            centroids = [
                held.get(robot_id, (x, y))
                for robot_id, (x, y) in zip(ids, robots.tolist(), strict=True)
            ]
        reports = tuple(
            map(
                CellReport,
                ids,
                centroids,
                mass.tolist(),
                means,
                repeat(partition.polygons),
                count(),
            )
        )
        self._step = step + 1
        return CoverageSnapshot(step, step * self._dt, refreshed, self._unit, reports)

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
