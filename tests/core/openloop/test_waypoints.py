"""Open-loop motion (motion.path = waypoints): the path, its keys, and what it does."""

import dataclasses

import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import Scenario, robot_path
from fodiff_testing.runs import short

# Every robot parked around the source (0.8, 0.2), or in the far corner, by t = 0.9 s.
ON_SOURCE = "0.9, 0.78, 0.18, 0.78, 0.22, 0.82, 0.18, 0.82, 0.22"
IN_CORNER = "0.9, 0.04, 0.94, 0.04, 0.98, 0.08, 0.94, 0.08, 0.98"
ROW = "0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4"  # four robots' points


def _along(waypoints: str) -> Scenario:
    base = short("static")
    motion = dataclasses.replace(base.motion, path="waypoints", waypoints=waypoints)
    return dataclasses.replace(base, motion=motion)


def test_the_path_is_linear_between_waypoints_and_holds_after_the_last():
    path = robot_path(
        _along("0.5, 0.5, 0.5, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6; 1.5, 1, 1, 0, 0, 1, 0, 0, 1"), 1
    )
    assert path is not None
    assert path.times == (0.0, 0.5, 1.5)
    assert path.position(0.0) == (0.33, 0.66)
    assert path.position(0.25) == pytest.approx(((0.33 + 0.1) / 2, (0.66 + 0.2) / 2))
    assert path.position(1.0) == pytest.approx((0.05, 0.1))
    assert path.position(9.0) == (0.0, 0.0)
    assert path.velocity(0.1) == pytest.approx(((0.1 - 0.33) / 0.5, (0.2 - 0.66) / 0.5))
    assert path.velocity(0.5) == pytest.approx((-0.1, -0.2))
    assert path.velocity(2.0) == (0.0, 0.0)


def test_no_path_under_cvt_motion():
    assert robot_path(Scenario(), 0) is None


def test_a_path_parking_the_robots_on_the_source_beats_one_parking_them_in_a_corner():
    on_source = driver.run(_along(ON_SOURCE))
    in_corner = driver.run(_along(IN_CORNER))
    assert on_source.amount[-1] < in_corner.amount[-1]
    assert on_source.l2_norm_nodal[-1] < in_corner.l2_norm_nodal[-1]
    assert on_source.spray_rates.sum() < in_corner.spray_rates.sum()  # sprays more


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        (
            {
                "motion.path": "waypoints",
                "motion.waypoints": f"1, {ROW}; 0.5, {ROW}",
            },
            r"motion\.waypoints row 1: t = 0\.5 s is not after 1\.0 s",
        ),
        (
            {
                "motion.path": "waypoints",
                "motion.waypoints": "0.5, 0.1, 0.1, 0.2, 1.2, 0.3, 0.3, 0.4, 0.4",
            },
            r"motion\.waypoints row 0 \(t = 0\.5 s\): 1\.2 is outside the unit square",
        ),
        (
            {"motion.path": "waypoints", "motion.waypoints": "0.5, 0.1, 0.1"},
            r"motion\.waypoints row 0 = '0\.5, 0\.1, 0\.1' has 3 numbers; robots\.count = 4 "
            r"needs rows of 9",
        ),
        (
            {"motion.path": "waypoints", "motion.waypoints": "0.5, a, 0.1"},
            r"motion\.waypoints row 0 = '0\.5, a, 0\.1' is not numbers",
        ),
        ({"motion.path": "waypoints"}, r"motion\.waypoints is empty"),
        ({"motion.waypoints": "1, 0.5, 0.5"}, r"motion\.waypoints is set but motion\.path = 'cvt'"),
        ({"motion.path": "spiral"}, r"motion\.path = 'spiral'"),
        (
            {
                "motion.path": "waypoints",
                "motion.waypoints": "0, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4",
            },
            r"motion\.waypoints row 0: t = 0\.0 s is not after 0\.0 s",
        ),
    ],
)
def test_bad_paths_are_refused_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)
