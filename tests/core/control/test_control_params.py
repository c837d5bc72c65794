"""Bad parameters and inputs are refused with errors naming them and their ranges."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from fodiff_core.control import Dynamics, MotionGains, Robot, RobotParams, SprayGains
from fodiff_core.errors import ParameterError


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: MotionGains(hp=-1.0), r"hp = -1\.0 is outside the allowed range \[0\.0, inf\)"),
        (lambda: MotionGains(hi=-0.5), r"hi = -0\.5 is outside the allowed range \[0\.0, inf\)"),
        (lambda: MotionGains(hv=-2.0), r"hv = -2\.0 is outside the allowed range \[0\.0, inf\)"),
        (lambda: MotionGains(beta=0.0), r"beta = 0\.0 is outside the allowed range \(0\.0, 1\.0\]"),
        (lambda: MotionGains(beta=1.2), r"beta = 1\.2 is outside the allowed range \(0\.0, 1\.0\]"),
        (lambda: MotionGains(beta=float("nan")), r"beta = nan is not finite"),
        (lambda: MotionGains(form="eq24"), r"form = 'eq24' is not one of 'mass', 'plain'"),
        (lambda: SprayGains(hpr=-1.0), r"hpr = -1\.0 is outside the allowed range \[0\.0, inf\)"),
        (lambda: SprayGains(hir=-3.0), r"hir = -3\.0 is outside the allowed range \[0\.0, inf\)"),
        (
            lambda: SprayGains(gamma=1.5),
            r"gamma = 1\.5 is outside the allowed range \(0\.0, 1\.0\]",
        ),
        (lambda: SprayGains(capacity=-0.1), r"capacity = -0\.1 is outside the allowed range \[0"),
        (lambda: SprayGains(capacity=float("nan")), r"capacity = nan is not finite"),
        (lambda: Dynamics(order="third"), r"order = 'third' is not one of 'first', 'second'"),
        (lambda: Dynamics(h_vel=0.0), r"h_vel = 0\.0 is outside the allowed range \(0, inf\]"),
        (lambda: Dynamics(h_acc=-1.0), r"h_acc = -1\.0 is outside the allowed range \(0, inf\]"),
        (lambda: Dynamics(h_vel=float("nan")), r"h_vel = nan is outside the allowed range"),
        (
            lambda: RobotParams(t_on=-1.0),
            r"t_on = -1\.0 is outside the allowed range \[0\.0, inf\)",
        ),
        (lambda: Robot(RobotParams(), 0.0, (0.5, 0.5)), r"dt = 0\.0 is outside .* \(0\.0, inf\)"),
        (lambda: Robot(RobotParams(), -0.1, (0.5, 0.5)), r"dt = -0\.1 is outside"),
        (lambda: Robot(RobotParams(), 0.01, (1.5, 0.5)), r"position = .* \[0\.0, 1\.0\]\^2"),
        (lambda: Robot(RobotParams(), 0.01, (0.5,)), r"position = .* has shape \(1,\)"),
        (
            lambda: Robot(RobotParams(dynamics=Dynamics(h_vel=1.0)), 0.01, (0.5, 0.5), (3, 4)),
            r"velocity = \(3, 4\) has speed 5\.0, outside the allowed range \[0\.0, h_vel = 1\.0\]",
        ),
    ],
)
def test_bad_parameter_is_refused_naming_value_and_range(build: Callable[[], object], match: str):
    with pytest.raises(ParameterError, match=match):
        build()


def test_unlimited_bounds_and_capacity_are_accepted():
    assert Dynamics(h_vel=float("inf")).h_vel == np.inf
    assert SprayGains(capacity=float("inf")).capacity == np.inf


@pytest.mark.parametrize(
    ("inputs", "match"),
    [
        (((np.nan, 0.5), 1.0, 0.1), r"centroid = .* is not finite"),
        (((0.5, 0.5), np.nan, 0.1), r"mass = nan is not finite"),
        (((0.5, 0.5), 1.0, np.inf), r"mean = inf is not finite"),
        (((0.5, 0.5), 1.0, "x"), r"mean = 'x' is not a real number"),
    ],
)
def test_non_finite_controller_input_is_refused(inputs: tuple[object, ...], match: str):
    robot = Robot(RobotParams(t_on=0.0), 0.01, (0.5, 0.5))
    with pytest.raises(ParameterError, match=match):
        robot.control(0.0, *inputs)


def test_non_finite_motion_input_is_refused():
    robot = Robot(RobotParams(), 0.01, (0.5, 0.5))
    robot.control(0.0, (0.5, 0.5), 1.0, 0.0)
    with pytest.raises(ParameterError, match=r"u_l = .* is not finite"):
        robot.advance((np.inf, 0.0))
