"""Collocated sensing (sensing.onboard): each robot's own reading drives its spray law."""

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.pde import Grid
from fodiff_core.scenario import Scenario, SensingSettings
from fodiff_core.sensing import OnboardSensor
from fodiff_core.system import CoordinatorStep
from fodiff_testing.runs import headless, short

GRID = Grid(30, 30)
NODES = GRID.sensor_positions()


def _onboard(kind: str, radius: float = 0.05, network: int = 0) -> Scenario:
    base = short("static")
    sensing = SensingSettings(
        network_x=network, network_y=network, onboard=kind, onboard_radius=radius
    )
    return dataclasses.replace(base, sensing=sensing)


def test_the_point_reading_interpolates_a_linear_field_exactly():
    readings = 2.0 + 3.0 * NODES[:, 0] - 5.0 * NODES[:, 1]
    robots = np.array([[0.5, 0.5], [0.123, 0.871], [0.7, 0.31]])
    got = OnboardSensor(GRID).read(readings, robots)
    assert got == pytest.approx(2.0 + 3.0 * robots[:, 0] - 5.0 * robots[:, 1], abs=1e-13)


def test_the_point_reading_is_constant_beyond_the_outermost_nodes():
    readings = 3.0 * NODES[:, 0]
    at_wall = OnboardSensor(GRID).read(readings, np.array([[0.0, 0.5], [1.0, 0.02]]))
    assert at_wall == pytest.approx([3.0 / 30, 3.0 * 29 / 30], abs=1e-13)


def test_the_footprint_is_the_mean_of_the_nodes_strictly_inside_it():
    readings = np.arange(NODES.shape[0], dtype=np.float64)
    robot = np.array([[0.5, 0.5]])
    radius = 0.06  # the centre node, 4 neighbours at 0.033, 4 diagonals at 0.047 (not 0.067)
    inside = np.hypot(*(NODES - robot).T) < radius
    assert inside.sum() == 9
    got = OnboardSensor(GRID, "footprint", radius).read(readings, robot)
    assert got == pytest.approx([readings[inside].mean()], rel=1e-15)


def test_a_footprint_holding_no_node_gives_the_point_reading():
    readings = np.sin(7 * NODES[:, 0]) + NODES[:, 1]
    robots = np.array([[0.51, 0.52], [0.2, 0.715]])
    tiny = OnboardSensor(GRID, "footprint", 0.001).read(readings, robots)
    assert np.array_equal(tiny, OnboardSensor(GRID).read(readings, robots))


def test_onboard_sensing_replaces_the_cells_mean_only():
    sensors = np.exp(3.0 * NODES[:, 0]) * NODES[:, 1] ** 2  # not linear: a mean is no point value
    positions = {0: (0.3, 0.3), 1: (0.71, 0.64)}
    network = CoordinatorStep(Scenario()).update(0, sensors, positions)
    onboard = CoordinatorStep(_onboard("point")).update(0, sensors, positions)
    expected = OnboardSensor(GRID).read(sensors, np.array(list(positions.values())))
    area = GRID.hx * GRID.hy
    for cell, own, reading in zip(network.cells, onboard.cells, expected, strict=True):
        assert (own.mass, own.centroid) == (cell.mass, cell.centroid)
        assert own.mean == reading * area
        assert own.mean != cell.mean


def test_onboard_sensing_with_a_tiny_radius_sprays_less_than_the_network():
    # The robots start away from the source: their own reading is lower than the mean over
    # the part of their cell within 0.25, which reaches towards the source.
    network = headless("static")
    onboard = driver.run(_onboard("footprint", 0.001))
    k_on = 250
    assert np.all(onboard.spray_rates[k_on + 1 :] < 0)
    assert np.all(onboard.spray_rates[k_on + 1 :] > network.spray_rates[k_on + 1 :])
    assert onboard.amount[-1] > network.amount[-1]


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        ({"sensing.onboard": "disc"}, r"sensing\.onboard = 'disc'.*'off', 'point', 'footprint'"),
        ({"sensing.onboard_radius": 0.0}, r"sensing\.onboard_radius = 0\.0 is outside"),
        (
            {"sensing.onboard": "point", "sensing.network_x": 30},
            r"sensing\.network_x = 30 is finer than the grid: field\.nx = 30 has 29 interior",
        ),
        (
            {"sensing.onboard": "footprint", "sensing.network_y": 31},
            r"sensing\.network_y = 31 is finer than the grid: field\.ny = 30",
        ),
    ],
)
def test_bad_onboard_keys_are_refused_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


def test_onboard_sensing_over_a_9x9_network_reads_the_networks_sensors():
    scenario = _onboard("point", network=9)
    coarse = Grid(10, 10)
    sensor = OnboardSensor.of(scenario)
    assert sensor == OnboardSensor(coarse, "point", 0.05)
    sensors = np.exp(3.0 * coarse.sensor_positions()[:, 0])  # 81 readings, as FieldState's
    positions = {0: (0.3, 0.3), 1: (0.71, 0.64)}
    snapshot = CoordinatorStep(scenario).update(0, sensors, positions)
    expected = OnboardSensor(coarse).read(sensors, np.array(list(positions.values())))
    assert [cell.mean for cell in snapshot.cells] == (expected * (GRID.hx * GRID.hy)).tolist()
    linear = 1.0 + 2.0 * coarse.sensor_positions()[:, 0]  # interpolated exactly between sensors
    assert OnboardSensor(coarse).read(linear, np.array([[0.45, 0.5]])) == pytest.approx([1.9])


def test_onboard_sensing_with_a_9x9_network_runs_and_sprays_on_its_own_reading():
    full = driver.run(_onboard("point"))
    coarse = driver.run(_onboard("point", network=9))
    k_on = 250
    assert np.all(coarse.spray_rates[k_on + 1 :] < 0)
    assert not np.array_equal(coarse.spray_rates, full.spray_rates)
    # the robots start on no sensor of the 9x9 network: interpolated between its sensors
    assert np.array_equal(coarse.amount[: k_on + 1], full.amount[: k_on + 1])
