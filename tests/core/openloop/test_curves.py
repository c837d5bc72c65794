"""Open-loop paths of eq. (29)'s form (motion.path = circle | line): the path, its keys, and
what it does; every open-loop path followed in the driver."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.openloop import CirclePath, LinePath
from fodiff_core.pde import CircularPath
from fodiff_core.scenario import Scenario, robot_path
from fodiff_testing.runs import short


def _along(path: str, **keys: float | str) -> Scenario:
    base = short("static")
    motion = dataclasses.replace(base.motion, path=path, **keys)  # type: ignore[arg-type]
    return dataclasses.replace(base, motion=motion)


def test_robot_0_on_the_papers_circle_is_where_the_moving_source_is_bit_for_bit():
    source = CircularPath(cx=0.5, cy=0.2, radius=0.3, period=50.0)  # eq. (29)
    robot = CirclePath(cx=0.5, cy=0.2, radius=0.3, period=50.0)
    for t in np.linspace(0.0, 6.0, 61):
        assert robot.position(t) == source.position(t)


def test_the_circles_velocity_is_the_derivative_of_its_position():
    path = CirclePath(cx=0.5, cy=0.5, radius=0.2, period=3.0, phase=1.0)
    h = 1e-6
    for t in (0.0, 0.7, 2.9):
        (x0, y0), (x1, y1) = path.position(t - h), path.position(t + h)
        vx, vy = path.velocity(t)
        assert vx == pytest.approx((x1 - x0) / (2 * h), rel=1e-8)
        assert vy == pytest.approx((y1 - y0) / (2 * h), rel=1e-8)
        assert math.hypot(vx, vy) == pytest.approx(2 * math.pi * 0.2 / 3.0, rel=1e-14)


def test_the_robots_are_spread_evenly_on_the_circle_and_start_on_it():
    scenario = _along("circle", circle_cx=0.5, circle_cy=0.5, circle_radius=0.25)
    starts = [robot_path(scenario, robot).position(0.0) for robot in range(4)]
    np.testing.assert_allclose(
        starts, [(0.75, 0.5), (0.5, 0.75), (0.25, 0.5), (0.5, 0.25)], rtol=0, atol=1e-15
    )


def test_a_line_starts_at_the_initial_position_and_keeps_its_velocity():
    scenario = _along("line", line_vx=0.1, line_vy=-0.05)
    path = robot_path(scenario, 2)
    assert path == LinePath(x0=0.66, y0=0.33, vx=0.1, vy=-0.05)
    assert path.position(1.4) == (0.66 + 0.1 * 1.4, 0.33 - 0.05 * 1.4)
    assert path.velocity(0.3) == (0.1, -0.05)


@pytest.mark.parametrize("path", ["waypoints", "circle", "line"])
def test_the_robots_follow_the_path_and_still_spray_closed_loop(path: str):
    keys = {  # waypoints: every robot parked around the source by t = 0.9 s
        "waypoints": dict(waypoints="0.9, 0.78, 0.18, 0.78, 0.22, 0.82, 0.18, 0.82, 0.22"),
        "circle": dict(circle_cx=0.5, circle_cy=0.5, circle_radius=0.2, circle_period=2.0),
        "line": dict(line_vx=0.1, line_vy=-0.1),
    }[path]
    result = driver.run(_along(path, **keys))
    dt = result.scenario.field.dt
    for k in (0, 100, 225, 250, 350):
        for robot in range(4):
            expected = robot_path(result.scenario, robot).position(k * dt)
            assert tuple(result.positions[k, robot]) == expected
    assert np.all(result.spray_rates[:250] == 0)  # the spray law waits for t_on
    assert np.all(result.spray_rates[251:] < 0)


def test_a_line_at_rest_leaves_the_robots_where_they_started():
    result = driver.run(_along("line"))
    assert np.array_equal(
        result.positions, np.broadcast_to(result.positions[0], result.positions.shape)
    )
    assert result.positions[0].tolist() == [[0.33, 0.33], [0.33, 0.66], [0.66, 0.33], [0.66, 0.66]]


def test_circling_the_source_beats_circling_the_far_corner():
    near = driver.run(
        _along("circle", circle_cx=0.8, circle_cy=0.2, circle_radius=0.05, circle_period=1.0)
    )
    far = driver.run(
        _along("circle", circle_cx=0.2, circle_cy=0.8, circle_radius=0.05, circle_period=1.0)
    )
    assert near.amount[-1] < far.amount[-1]
    assert near.l2_norm_nodal[-1] < far.l2_norm_nodal[-1]
    assert near.spray_rates.sum() < far.spray_rates.sum()  # sprays more


def test_a_line_towards_the_source_beats_one_away_from_it():
    towards = driver.run(_along("line", line_vx=0.1, line_vy=-0.1))
    away = driver.run(_along("line", line_vx=-0.1, line_vy=0.1))
    assert towards.amount[-1] < away.amount[-1]
    assert towards.spray_rates.sum() < away.spray_rates.sum()


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        (  # the paper's circle (eq. 29) with four robots: robot 3 starts at y = -0.1
            {"motion.path": "circle"},
            r"motion\.path = 'circle' \(motion\.circle_cx = 0\.5, motion\.circle_cy = 0\.2, "
            r"motion\.circle_radius = 0\.3, motion\.circle_period = 50\.0\) takes robot 3 out "
            r"of the unit square at t = 0 s, to \(0\.5, -0\.1\)",
        ),
        (  # robot 2 starts at (0.2, 0.2) and turns down, below y = 0 from t = 5.67 s
            {
                "motion.path": "circle",
                "robots.count": 2,
                "robots.initial_positions": [0.3, 0.3, 0.6, 0.6],
            },
            r"takes robot 1 out of the unit square at t = 5\.\d+ s",
        ),
        (
            {"motion.path": "line", "motion.line_vx": 0.1},
            r"motion\.path = 'line' \(motion\.line_vx = 0\.1, motion\.line_vy = 0\.0\) takes "
            r"robot 2 out of the unit square at t = 3\.404 s, to \(1\.0004, 0\.33\); the run "
            r"lasts 6 s",
        ),
        (
            {"motion.path": "circle", "motion.circle_radius": 0.0},
            r"motion\.circle_radius = 0\.0 puts the 4 robots of motion\.path = 'circle' at the "
            r"same point",
        ),
        (
            {"motion.circle_period": 0.0},
            r"motion\.circle_period = 0\.0 is outside the allowed "
            r"range \(0\.0, inf\)",
        ),
        (
            {"motion.circle_cx": 1.5},
            r"motion\.circle_cx = 1\.5 is outside the allowed range "
            r"\[0\.0, 1\.0\]",
        ),
        ({"motion.circle_radius": -0.1}, r"motion\.circle_radius = -0\.1 is outside"),
        ({"motion.line_vx": 1}, r"motion\.line_vx = 1 has type int; expected float"),
        (
            {"motion.path": "circle", "motion.waypoints": "1, 0.5, 0.5"},
            r"motion\.waypoints is set but motion\.path = 'circle'",
        ),
    ],
)
def test_bad_paths_are_refused_at_start_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


def test_a_circle_leaving_the_square_after_the_run_is_accepted():
    # robot 1 of the two-robot case above leaves at t = 5.67 s: a 5 s run never gets there
    scenario = Scenario.from_parameters(
        {
            "motion.path": "circle",
            "robots.count": 2,
            "robots.initial_positions": [0.3, 0.3, 0.6, 0.6],
            "run.duration": 5.0,
        }
    )
    assert robot_path(scenario, 1).position(5.0)[1] > 0.0
