"""Collocated sensing (sensing.onboard): each robot's own reading drives its spray law."""

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.pde import FieldSolver, Grid
from fodiff_core.scenario import Scenario, SensingSettings
from fodiff_core.sensing import FieldReadings, OnboardSensor, SensorNetwork
from fodiff_core.system import CoordinatorStep, FieldStep, field_model, point_sources
from fodiff_testing.runs import short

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


@pytest.mark.parametrize("coarse", [0, 9], ids=["29x29", "9x9"])
def test_onboard_sensing_with_a_tiny_radius_sprays_less_than_the_network(coarse):
    # The robots start away from the source: their own reading is lower than the mean over
    # the part of their cell within 0.25, which reaches towards the source.
    network = driver.run(_onboard("off", network=coarse))
    onboard = driver.run(_onboard("footprint", 0.001, network=coarse))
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


def _bilinear(phi: np.ndarray, where: np.ndarray) -> np.ndarray:
    """phi of the PDE grid's nodes (ny+1, nx+1) interpolated by hand at ``where`` (m, 2)."""
    ny, nx = phi.shape[0] - 1, phi.shape[1] - 1
    u, v = where[:, 0] * nx, where[:, 1] * ny
    i, j = np.floor(u).astype(int), np.floor(v).astype(int)
    a, b = u - i, v - j
    return (
        (1 - a) * (1 - b) * phi[j, i]
        + a * (1 - b) * phi[j, i + 1]
        + (1 - a) * b * phi[j + 1, i]
        + a * b * phi[j + 1, i + 1]
    )


def test_onboard_sensing_over_a_9x9_network_reads_the_pde_field_not_the_network():
    scenario = _onboard("point", network=9)
    assert OnboardSensor.of(scenario) == OnboardSensor(GRID, "point", 0.05)
    field = FieldStep(scenario)
    solver = FieldSolver(field_model(scenario), point_sources(scenario), None)
    for _ in range(40):  # the source's plume, no spray
        field.advance([])
        solver.advance_sprays([], [])
    state = field.state()
    assert (state.nx, state.ny, state.sensors.size) == (30, 30, 29 * 29)
    positions = {0: (0.34, 0.27), 1: (0.71, 0.64), 2: (0.52, 0.18)}  # on no 9x9 sensor
    robots = np.array(list(positions.values()))
    snapshot = CoordinatorStep(scenario).update(0, state.sensors, positions)
    means = np.array([cell.mean for cell in snapshot.cells]) / (GRID.hx * GRID.hy)
    assert means == pytest.approx(_bilinear(solver.phi, robots), rel=1e-12, abs=0.0)
    coarse = SensorNetwork.of(scenario)
    of_network = OnboardSensor(coarse.layout).read(coarse.read(solver.phi), robots)
    assert np.all(np.abs(means - of_network) > 1e-3 * np.abs(means))
    # the CVT keeps the 9x9 network: the masses are those of the network's FieldState
    network_only = dataclasses.replace(scenario, sensing=SensingSettings(network_x=9, network_y=9))
    alone = FieldStep(network_only)
    for _ in range(40):
        alone.advance([])
    cells = CoordinatorStep(network_only).update(0, alone.state().sensors, positions).cells
    assert [cell.mass for cell in snapshot.cells] == [cell.mass for cell in cells]


@pytest.mark.parametrize("network", [0, 9], ids=["29x29", "9x9"])
def test_onboard_on_keeps_the_networks_readings_noise_included(network):
    noisy = SensingSettings(network_x=network, network_y=network, noise_std=0.05, noise_seed=3)
    off = dataclasses.replace(short("static"), sensing=noisy)
    on = dataclasses.replace(off, sensing=dataclasses.replace(noisy, onboard="point"))
    network_state, every_node = FieldStep(off).state(), FieldStep(on).state()
    readings = FieldReadings.of(on)
    assert np.array_equal(readings.of_network(every_node.sensors), network_state.sensors)
    assert (every_node.nx, every_node.ny) == (30, 30)
    # the other nodes: the field (0 at t = 0) plus noise of their own, seeded (seed, step, 1)
    expected = np.random.default_rng([3, 0, 1]).normal(0.0, 0.05, (29, 29))
    expected[readings.network.among_nodes] = network_state.sensors.reshape(
        readings.network.layout.ny - 1, -1
    )
    assert np.array_equal(every_node.sensors, expected.ravel())
    if network == 0:  # the full network: FieldState as with onboard off, bit for bit
        assert np.array_equal(every_node.sensors, network_state.sensors)


def test_onboard_sensing_with_a_9x9_network_runs_and_sprays_on_its_own_reading():
    full = driver.run(_onboard("point"))
    coarse = driver.run(_onboard("point", network=9))
    k_on = 250
    assert np.all(coarse.spray_rates[k_on + 1 :] < 0)
    assert not np.array_equal(coarse.spray_rates, full.spray_rates)
    assert np.array_equal(coarse.amount[: k_on + 1], full.amount[: k_on + 1])
    # the robots start where they are whatever the network: the same PDE reading, one spray
    assert np.all(coarse.spray_rates[k_on] < 0)
    assert np.array_equal(coarse.spray_rates[: k_on + 1], full.spray_rates[: k_on + 1])
