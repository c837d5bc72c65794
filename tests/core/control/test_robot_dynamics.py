"""Robot dynamics (eqs. 15, 17): bounds, the unit square, first order, the integrator."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from fodiff_core.control import Dynamics, MotionGains, Robot, RobotParams, integrate
from hypothesis import given, settings
from hypothesis import strategies as st

Drive = Callable[..., dict[str, np.ndarray]]  # the `drive` fixture (conftest.py)

DT = 0.01
vectors = st.tuples(
    st.floats(-50.0, 50.0, allow_nan=False), st.floats(-50.0, 50.0, allow_nan=False)
).map(np.array)


def _step_checks(dynamics: Dynamics, positions: np.ndarray, velocities: np.ndarray) -> None:
    """Every state in the square, every speed within h_vel, every free step within h_acc."""
    assert np.all((positions >= 0.0) & (positions <= 1.0))
    speeds = np.linalg.norm(velocities, axis=1)
    assert np.all(speeds <= dynamics.h_vel * (1 + 1e-12))
    accelerations = np.linalg.norm(np.diff(velocities, axis=0), axis=1) / DT
    inside = np.all((positions[1:] > 0.0) & (positions[1:] < 1.0), axis=1)
    assert np.all(accelerations[inside] <= dynamics.h_acc * (1 + 1e-9))


@settings(max_examples=60, deadline=None)
@given(
    order=st.sampled_from(["first", "second"]),
    start=st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0)).map(np.array),
    inputs=st.lists(vectors, min_size=1, max_size=40),
)
def test_bounds_hold_every_step_and_robot_stays_in_the_square(order, start, inputs):
    dynamics = Dynamics(order=order, h_vel=0.8, h_acc=3.0)
    positions, velocities = [start], [np.zeros(2)]
    for u in inputs:
        x, v = integrate(dynamics, positions[-1], velocities[-1], u, DT)
        positions.append(x)
        velocities.append(v)
    _step_checks(dynamics, np.array(positions), np.array(velocities))


def test_strong_pi_robot_chasing_an_outside_target_respects_bounds(drive: Drive):
    dynamics = Dynamics(h_vel=0.3, h_acc=1.5)
    params = RobotParams(motion=MotionGains(hp=40.0, hi=20.0), dynamics=dynamics, t_on=0.0)
    run = drive(Robot(params, DT, (0.5, 0.5)), 600, (1.4, -0.3))
    _step_checks(dynamics, run["positions"], run["velocities"])
    # it ends pinned in the corner (1, 0) with no outward velocity
    np.testing.assert_array_equal(run["positions"][-1], [1.0, 0.0])
    np.testing.assert_array_equal(run["velocities"][-1], [0.0, 0.0])
    # and the limits did bind: top speed and top acceleration were reached
    assert np.isclose(np.max(np.linalg.norm(run["velocities"], axis=1)), 0.3, rtol=1e-12)
    assert np.isclose(np.linalg.norm(run["velocities"][1]) / DT, 1.5)


def test_wall_zeroes_only_the_outward_velocity_component():
    x, v = integrate(Dynamics(), np.array([0.995, 0.5]), np.zeros(2), np.array([100.0, 30.0]), DT)
    np.testing.assert_array_equal(x, [1.0, 0.5 + DT * DT * 30.0])
    np.testing.assert_array_equal(v, [0.0, DT * 30.0])


def test_second_order_is_semi_implicit_euler():
    u, x0, v0 = np.array([2.0, -1.0]), np.array([0.5, 0.5]), np.array([0.1, 0.2])
    x, v = integrate(Dynamics(), x0, v0, u, DT)
    np.testing.assert_array_equal(v, v0 + DT * u)
    np.testing.assert_array_equal(x, x0 + DT * (v0 + DT * u))


def test_first_order_moves_at_the_input_bounded_by_h_vel():
    dynamics = Dynamics(order="first", h_vel=0.5)
    x0 = np.array([0.5, 0.5])
    slow = np.array([0.3, -0.2])
    x, v = integrate(dynamics, x0, np.array([-0.4, 0.1]), slow, DT)
    np.testing.assert_array_equal(v, slow)
    np.testing.assert_array_equal(x, x0 + DT * slow)
    fast = np.array([3.0, 4.0])  # speed 5 -> 0.5 in the same direction
    x, v = integrate(dynamics, x0, np.zeros(2), fast, DT)
    np.testing.assert_allclose(v, [0.3, 0.4], rtol=1e-15)
    np.testing.assert_allclose(x, x0 + DT * np.array([0.3, 0.4]), rtol=1e-15)


def test_first_order_acceleration_bound_ramps_the_velocity():
    dynamics = Dynamics(order="first", h_acc=2.0)
    x, v = np.array([0.5, 0.5]), np.zeros(2)
    speeds = []
    for _ in range(8):
        x, v = integrate(dynamics, x, v, np.array([0.1, 0.0]), DT)
        speeds.append(v[0])
    # 0.02 per step until the requested 0.1 is reached, then exactly 0.1
    np.testing.assert_allclose(speeds[:4], [0.02, 0.04, 0.06, 0.08], rtol=1e-12)
    assert speeds[4:] == [0.1, 0.1, 0.1, 0.1]


def test_first_order_p_robot_decays_exponentially_at_first_order(drive: Drive):
    # l' = u = f / (1 + hv) with f = hp (c - l): e(t) = e(0) exp(-hp t / (1 + hv))
    hp, hv, horizon = 2.0, 1.0, 2.0
    start, target = np.array([0.2, 0.3]), np.array([0.6, 0.9])
    exact = target + (start - target) * math.exp(-hp * horizon / (1 + hv))
    params = RobotParams(
        motion=MotionGains(hp=hp, hi=0.0, hv=hv), dynamics=Dynamics(order="first"), t_on=0.0
    )
    errors = []
    for n in (50, 100, 200, 400):
        final = drive(Robot(params, horizon / n, start), n, target)["positions"][-1]
        errors.append(np.linalg.norm(final - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 1.0) < 0.25), orders
