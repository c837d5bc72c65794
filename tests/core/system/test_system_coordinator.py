"""CoordinatorStep: refresh schedule, held centroids, units, lost robots, step order."""

import dataclasses

import numpy as np
import pytest
from fodiff_core.coverage import cell_polygons, cell_stats, cells
from fodiff_core.errors import ParameterError, StepOrderError
from fodiff_core.pde import Grid
from fodiff_core.scenario import PRESETS, Scenario
from fodiff_core.system import CellPolygons, CoordinatorStep

GRID = Grid()
POINTS = GRID.sensor_positions()
AREA = 1.0 / 900.0


def _density(step):
    """A bump drifting with the step, so centroids change from step to step."""
    cx = 0.3 + 0.0002 * step
    return np.exp(-20.0 * ((POINTS[:, 0] - cx) ** 2 + (POINTS[:, 1] - 0.6) ** 2))


def _positions(step):
    """Robots drifting slowly, as the actuators would report them."""
    base = np.array(Scenario().robots.positions())
    return {i: base[i] + 1e-4 * step * np.array([1.0, -0.5]) for i in range(4)}


def test_centroids_refresh_exactly_at_k_250_300_and_are_held_in_between():
    scenario = Scenario()
    coordinator = CoordinatorStep(scenario)
    refreshed = []
    held = None
    for k in range(0, 401):
        snapshot = coordinator.update(k, _density(k), _positions(k))
        robots = np.array([_positions(k)[i] for i in range(4)])
        if snapshot.refreshed:
            refreshed.append(k)
            stats = cell_stats(POINTS, _density(k), AREA, robots, 0.25)
            held = [cell.centroid for cell in snapshot.cells]
            assert np.array_equal(np.array(held), stats.centroid)
        elif held is None:  # before the first refresh: no pull, centroid = own position
            assert np.array_equal(np.array([c.centroid for c in snapshot.cells]), robots)
        else:
            assert [cell.centroid for cell in snapshot.cells] == held
    assert refreshed == [250, 300, 350, 400]


def test_uncontrolled_scenario_never_refreshes():
    coordinator = CoordinatorStep(PRESETS["static_uncontrolled"])
    flags = [coordinator.update(k, _density(k), _positions(k)).refreshed for k in range(301)]
    assert not any(flags)


def test_mass_and_mean_come_every_step_from_the_positions_at_t_k():
    coordinator = CoordinatorStep(Scenario())
    for k in range(3):
        snapshot = coordinator.update(k, _density(k), _positions(k))
    robots = np.array([_positions(2)[i] for i in range(4)])
    stats = cell_stats(POINTS, _density(2), AREA, robots, 0.25)
    assert [cell.mass for cell in snapshot.cells] == stats.mass.tolist()
    assert [cell.mean for cell in snapshot.cells] == (stats.mean * AREA).tolist()


def test_nodal_mean_is_the_density_mean_times_h_squared():
    density = dataclasses.replace(
        Scenario(), control=dataclasses.replace(Scenario().control, unit="density")
    )
    nodal = CoordinatorStep(Scenario()).update(0, _density(0), _positions(0))
    raw = CoordinatorStep(density).update(0, _density(0), _positions(0))
    assert (raw.unit, nodal.unit) == ("density", "nodal")
    for a, b in zip(nodal.cells, raw.cells, strict=True):
        assert a.mean == pytest.approx(b.mean / 900.0, rel=1e-15)
        assert b.mean > 0.01
        assert a.mass == b.mass


def test_lost_robot_is_dropped_and_its_area_shared_by_the_others():
    coordinator = CoordinatorStep(Scenario())
    total = float(np.sum(_density(0)) * AREA)
    full = coordinator.update(0, _density(0), _positions(0))
    assert sum(cell.mass for cell in full.cells) == pytest.approx(total, rel=1e-13)
    positions = _positions(1)
    del positions[2]
    shrunk = coordinator.update(1, _density(1), positions)
    assert [cell.robot_id for cell in shrunk.cells] == [0, 1, 3]
    assert sum(cell.mass for cell in shrunk.cells) == pytest.approx(
        float(np.sum(_density(1)) * AREA), rel=1e-13
    )
    area = sum(_polygon_area(cell.polygon) for cell in shrunk.cells)
    assert area == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(KeyError, match="robot 2 is not in the coverage snapshot of step 1"):
        shrunk.cell(2)


def _polygon_area(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_polygons_tile_the_square_counter_clockwise():
    snapshot = CoordinatorStep(Scenario()).update(0, _density(0), _positions(0))
    areas = [_polygon_area(cell.polygon) for cell in snapshot.cells]
    assert all(area > 0 for area in areas)  # CCW orientation
    assert sum(areas) == pytest.approx(1.0, abs=1e-12)


def test_polygons_are_made_only_when_first_read():
    coordinator = CoordinatorStep(Scenario())
    partition = coordinator.partition(0, _positions(0))
    snapshot = coordinator.cover(partition, _density(0))
    assert not partition.polygons.made  # the statistics need no polygon
    expected = cell_polygons(np.array(list(_positions(0).values())))
    np.testing.assert_array_equal(snapshot.cell(2).polygon, expected[2])
    assert partition.polygons.made
    for cell, polygon in zip(snapshot.cells, expected, strict=True):
        np.testing.assert_array_equal(cell.polygon, polygon)
        assert not cell.polygon.flags.writeable


def test_a_robot_missing_from_the_snapshot_is_a_key_error():
    snapshot = CoordinatorStep(Scenario()).update(0, _density(0), _positions(0))
    assert snapshot.cell(3).robot_id == 3
    with pytest.raises(KeyError, match="robot 7 is not in the coverage snapshot of step 0"):
        snapshot.cell(7)


def test_positions_given_in_any_order_give_the_same_snapshot():
    forward = CoordinatorStep(Scenario()).update(0, _density(0), _positions(0))
    items = list(_positions(0).items())[::-1]
    backward = CoordinatorStep(Scenario()).update(0, _density(0), dict(items))
    assert [c.robot_id for c in backward.cells] == [0, 1, 2, 3]
    for a, b in zip(forward.cells, backward.cells, strict=True):
        assert (a.centroid, a.mass, a.mean) == (b.centroid, b.mass, b.mean)


def test_update_for_the_wrong_step_or_without_robots_is_refused():
    coordinator = CoordinatorStep(Scenario())
    with pytest.raises(StepOrderError, match="coverage update for step 1; expected step 0"):
        coordinator.update(1, _density(0), _positions(0))
    with pytest.raises(StepOrderError, match="no live robot"):
        coordinator.update(0, _density(0), {})


def test_partition_ahead_of_the_sensors_gives_the_snapshots_of_update():
    scenario = Scenario()
    updated, split = CoordinatorStep(scenario), CoordinatorStep(scenario)
    for k in range(320):  # across the refreshes at k = 250 and 300
        partition = split.partition(k, _positions(k))  # before the step's phi is known
        assert partition.ids == (0, 1, 2, 3)
        assert not partition.polygons[0].flags.writeable
        a, b = updated.update(k, _density(k), _positions(k)), split.cover(partition, _density(k))
        assert (a.step, a.refreshed) == (b.step, b.refreshed)
        for cell_a, cell_b in zip(a.cells, b.cells, strict=True):
            assert (cell_a.centroid, cell_a.mass, cell_a.mean) == (
                cell_b.centroid,
                cell_b.mass,
                cell_b.mean,
            )
            np.testing.assert_array_equal(cell_a.polygon, cell_b.polygon)


def test_a_partition_of_another_step_is_refused():
    coordinator = CoordinatorStep(Scenario())
    with pytest.raises(StepOrderError, match="coverage update for step 1; expected step 0"):
        coordinator.partition(1, _positions(1))
    stale = coordinator.partition(0, _positions(0))
    coordinator.cover(stale, _density(0))
    with pytest.raises(StepOrderError, match="coverage update for step 0; expected step 1"):
        coordinator.cover(stale, _density(0))


def test_cell_polygons_are_equal_by_value_and_made_once():
    made = []

    def make():
        made.append(1)
        return [np.zeros((0, 2)), np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])]

    lazy = CellPolygons(make)
    assert not lazy.made
    assert made == []
    assert lazy == CellPolygons.of(make())  # reads lazy: made now, by one call
    assert lazy.made
    assert made == [1, 1]
    assert lazy[1].shape == (3, 2)
    assert made == [1, 1]
    assert lazy != CellPolygons.of([np.zeros((0, 2)), np.array([[0.0, 0.0], [1.0, 0.0]])])
    assert lazy != CellPolygons.of([np.zeros((0, 2))])


def test_robots_standing_still_share_the_last_partition_and_its_polygons():
    coordinator = CoordinatorStep(Scenario())
    still = {i: tuple(p) for i, p in _positions(0).items()}
    first = coordinator.partition(0, still)
    coordinator.cover(first, _density(0))
    second = coordinator.partition(1, dict(still))
    assert second.step == 1
    assert second.assignment is first.assignment
    assert second.discs is first.discs
    assert second.polygons is first.polygons
    snapshot = coordinator.cover(second, _density(1))
    robots = np.array([still[i] for i in range(4)])
    stats = cell_stats(POINTS, _density(1), AREA, robots, 0.25)
    assert [cell.mass for cell in snapshot.cells] == stats.mass.tolist()
    assert [cell.mean for cell in snapshot.cells] == (stats.mean * AREA).tolist()
    # one robot moved by one ulp: new cells
    moved = {**still, 3: (np.nextafter(still[3][0], 1.0), still[3][1])}
    third = coordinator.partition(2, moved)
    assert third.assignment is not first.assignment
    assert third.assignment.robots[3, 0] == moved[3][0]
    # a lost robot: new cells, even where the others stand still
    del moved[3]
    assert coordinator.partition(2, moved).ids == (0, 1, 2)


def test_centroids_are_weighed_on_coverage_steps_only(monkeypatch):
    weighed = []
    real = cells.centroids

    def counted(*args, **kwargs):
        weighed.append(coordinator.step)
        return real(*args, **kwargs)

    monkeypatch.setattr(cells, "centroids", counted)
    coordinator = CoordinatorStep(Scenario())
    for k in range(351):
        coordinator.update(k, _density(k), _positions(k))
    assert weighed == [250, 300, 350]


def test_sensors_or_positions_of_the_wrong_shape_are_refused():
    coordinator = CoordinatorStep(Scenario())
    with pytest.raises(ParameterError, match=r"sensors has 840 values; expected 841"):
        coordinator.update(0, _density(0)[:-1], _positions(0))
    with pytest.raises(ParameterError, match=r"positions have shape \(4, 3\); expected \(4, 2\)"):
        coordinator.update(0, _density(0), {i: (0.5, 0.5, 0.0) for i in range(4)})
    assert coordinator.step == 0  # nothing lost: the step is still to do
    assert coordinator.update(0, _density(0), _positions(0)).step == 0


def test_a_robot_that_rejoins_is_pulled_nowhere_until_the_next_refresh():
    # held centroids survive a loss for the others; the lost robot's is forgotten, so back
    # in the snapshot it gets its own position until the next coverage step weighs its cell
    coordinator = CoordinatorStep(Scenario())
    for k in range(251):
        snapshot = coordinator.update(k, _density(k), _positions(k))
    assert snapshot.refreshed
    held = {cell.robot_id: cell.centroid for cell in snapshot.cells}
    without_1 = {i: p for i, p in _positions(251).items() if i != 1}
    lost = coordinator.update(251, _density(251), without_1)
    assert {cell.robot_id: cell.centroid for cell in lost.cells} == {i: held[i] for i in (0, 2, 3)}
    for k in (252, 253):
        back = coordinator.update(k, _density(k), _positions(k))
        assert [cell.robot_id for cell in back.cells] == [0, 1, 2, 3]
        assert back.cell(1).centroid == tuple(_positions(k)[1].tolist())
        assert [back.cell(i).centroid for i in (0, 2, 3)] == [held[i] for i in (0, 2, 3)]
    for k in range(254, 301):
        snapshot = coordinator.update(k, _density(k), _positions(k))
    robots = np.array([_positions(300)[i] for i in range(4)])
    stats = cell_stats(POINTS, _density(300), AREA, robots, 0.25)
    assert [cell.centroid for cell in snapshot.cells] == [tuple(c) for c in stats.centroid.tolist()]
    assert snapshot.cell(1).centroid != tuple(_positions(300)[1].tolist())


def test_cell_lookup_by_id_agrees_with_the_cells_in_order():
    snapshot = CoordinatorStep(Scenario()).update(0, _density(0), _positions(0))
    assert [snapshot.cell(i) for i in (3, 0, 2, 1)] == [snapshot.cells[i] for i in (3, 0, 2, 1)]
    assert all(snapshot.cell(cell.robot_id) is cell for cell in snapshot.cells)
