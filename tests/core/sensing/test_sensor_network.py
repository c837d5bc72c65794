"""The sensor network (sensing.network_x/y): where its sensors are, what they read, its keys."""

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.pde import FieldSolver, Grid
from fodiff_core.scenario import Scenario, SensingSettings, preset
from fodiff_core.sensing import SensorNetwork
from fodiff_core.system import FieldStep, field_model, point_sources


def _with_network(scenario: Scenario, per_row: int, per_column: int) -> Scenario:
    return dataclasses.replace(scenario, sensing=SensingSettings(per_row, per_column))


def _short(per_row: int, per_column: int) -> Scenario:
    scenario = _with_network(preset("static"), per_row, per_column)
    return dataclasses.replace(scenario, run=dataclasses.replace(scenario.run, duration=1.4))


def _phi_after(scenario: Scenario, steps: int) -> np.ndarray:
    solver = FieldSolver(field_model(scenario), point_sources(scenario))
    for _ in range(steps):
        solver.advance()
    return np.array(solver.phi)


def test_default_network_is_every_interior_node():
    scenario = Scenario()
    network = SensorNetwork.of(scenario)
    grid = Grid(30, 30)
    assert network.subdivisions == (30, 30)
    assert np.array_equal(network.positions(), grid.sensor_positions())
    assert network.area == grid.hx * grid.hy
    phi = _phi_after(scenario, 3)
    assert np.array_equal(network.read(phi), phi[1:-1, 1:-1].ravel())


def test_a_9x9_network_reads_every_third_node_of_the_29x29_grid():
    scenario = _with_network(Scenario(), 9, 4)  # 30 = 10 * 3 along x, 30 = 5 * 6 along y
    network = SensorNetwork.of(scenario)
    assert network.subdivisions == (10, 5)
    assert network.area == pytest.approx(1 / 50)
    positions = network.positions()
    assert positions.shape == (9 * 4, 2)
    assert np.allclose(np.unique(positions[:, 0]), np.arange(1, 10) / 10)
    assert np.allclose(np.unique(positions[:, 1]), np.arange(1, 5) / 5)
    phi = _phi_after(scenario, 3)
    expected = [phi[6 * j, 3 * i] for j in range(1, 5) for i in range(1, 10)]
    assert np.array_equal(network.read(phi), expected)


def test_the_network_picks_its_sensors_out_of_every_interior_node():
    scenario = _with_network(Scenario(), 9, 4)
    network = SensorNetwork.of(scenario)
    phi = _phi_after(scenario, 3)
    nodes = phi[1:-1, 1:-1]
    assert np.array_equal(network.pick(nodes.ravel()), network.read(phi))
    assert np.array_equal(network.pick(nodes), network.read(phi))
    assert np.array_equal(nodes[network.among_nodes].ravel(), network.read(phi))


def test_field_state_carries_the_network():
    step = FieldStep(_with_network(Scenario(), 9, 9))
    snapshot = step.state()
    assert (snapshot.nx, snapshot.ny, snapshot.sensors.shape) == (10, 10, (81,))


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        ({"sensing.network_x": 30}, r"sensing\.network_x = 30 is finer than the grid: field\.nx"),
        ({"sensing.network_y": 8}, r"sensing\.network_y = 8 puts sensors between the grid nodes"),
        (
            {"field.nx": 20, "sensing.network_x": 29},
            r"sensing\.network_x = 29 is finer than the grid: field\.nx = 20 .* allowed "
            r"\[1, 3, 4, 9, 19\] or 0",
        ),
        ({"sensing.network_x": -1}, r"sensing\.network_x = -1 is outside the allowed range"),
    ],
)
def test_bad_networks_are_refused_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


def test_every_allowed_network_is_accepted():
    for count in (1, 2, 4, 5, 9, 14, 29, 0):
        Scenario.from_parameters({"sensing.network_x": count, "sensing.network_y": count})


def test_a_single_central_sensor_leaves_three_robots_blind_and_sprays_less():
    # One sensor at (0.5, 0.5): robot 3, at (0.66, 0.66), is nearest and owns it; the others
    # see no concentration and spray nothing; the field keeps more pollutant than with 29x29.
    full = driver.run(_short(0, 0))
    single = driver.run(_short(1, 1))
    k_on = 250
    assert np.all(single.spray_rates[:, :3] == 0)
    assert np.all(single.spray_rates[k_on + 1 :, 3] < 0)
    assert np.all(full.spray_rates[k_on + 1 :] < 0)
    assert single.spray_rates.sum() > full.spray_rates.sum()
    assert single.amount[-1] > full.amount[-1]
    assert np.array_equal(single.amount[: k_on + 1], full.amount[: k_on + 1])
