"""RobotBatch with its FOPI laws' integrals stacked: bit for bit the laws stepped on their own."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.control import (
    Dynamics,
    MotionGains,
    RobotBatch,
    RobotParams,
    SprayGains,
    integrate,
    motion_law,
    spray_law,
)
from fodiff_core.fractional import ExactHistory, SOEHistory
from scipy.special import gamma

DT = 0.004
ROBOTS = 5
STEPS = 200

# (motion gains, spray gains): fractional PI by name and by order 1, and P by name
LAWS = {
    "fopi": (dict(beta=0.9), dict(gamma=0.7)),
    "pi": (dict(law="pi"), dict(law="pi")),
    "p": (dict(law="p"), dict(law="p")),
}


def _params(law: str, form: str, capacity: float) -> RobotParams:
    motion, spray = LAWS[law]
    return RobotParams(
        motion=MotionGains(hp=6.0, hi=1.0, hv=1.0, form=form, history=SOEHistory(), **motion),
        spray=SprayGains(hpr=10.0, hir=15.0, capacity=capacity, history=SOEHistory(), **spray),
        dynamics=Dynamics(order="second", h_vel=0.8, h_acc=20.0),
        t_on=0.0,
    )


@pytest.mark.parametrize("capacity", [float("inf"), 0.02], ids=["unlimited", "capacity"])
@pytest.mark.parametrize("form", ["plain", "mass"])
@pytest.mark.parametrize("law", sorted(LAWS))
def test_stacked_batch_equals_its_laws_stepped_with_their_own_integrals(
    law: str, form: str, capacity: float
) -> None:
    params = _params(law, form, capacity)
    rng = np.random.default_rng(7)
    position = rng.uniform(0.1, 0.9, (ROBOTS, 2))
    velocity = np.zeros((ROBOTS, 2))
    batch = RobotBatch(params, DT, position)
    assert batch._stacked is not None  # the path under test
    motion = motion_law(params.motion, DT, ROBOTS)  # each with its own RLIntegral
    spray = spray_law(params.spray, DT, ROBOTS)
    order = params.dynamics.law
    for _ in range(STEPS):
        centroids = rng.uniform(0.0, 1.0, (ROBOTS, 2))
        masses = rng.uniform(0.5, 2.0, ROBOTS)
        means = rng.normal(0.05, 0.2, ROBOTS)
        command = batch.control(batch.t, centroids, masses, means)
        force = motion.force(position, centroids, masses)
        expected = order.viscous_input(force, velocity, params.motion.hv)
        rates = spray.rate(means)
        assert np.array_equal(command.motion, expected)
        assert np.array_equal(command.spray_rates, rates)
        assert np.array_equal(batch.motion_integrals, motion.integral)
        assert np.array_equal(batch.spray_integrals, spray.integral)
        assert np.array_equal(batch.sprayed, spray.sprayed)
        batch.advance(command.motion)
        position, velocity = integrate(params.dynamics, position, velocity, expected, DT)
        assert np.array_equal(batch.positions, position)
        assert np.array_equal(batch.velocities, velocity)
    assert (batch.motion_integrals != 0.0).all()  # the integrals were stepped
    if law != "p":
        assert (batch.spray_integrals != 0.0).all()


def test_exact_history_steps_the_laws_own_integrals() -> None:
    params = RobotParams(
        motion=MotionGains(history=ExactHistory()),
        spray=SprayGains(history=ExactHistory()),
        t_on=0.0,
    )
    batch = RobotBatch(params, DT, [(0.3, 0.3), (0.6, 0.6)])
    assert batch._stacked is None
    batch.control(0.0, [(0.5, 0.5)] * 2, [1.0, 1.0], [0.1, 0.2])
    batch.advance(np.zeros((2, 2)))
    batch.control(DT, [(0.5, 0.5)] * 2, [1.0, 1.0], [0.1, 0.2])
    # I^0.7 of the constant 0.1 and 0.2 at t = dt: c dt^0.7 / Γ(1.7)
    expected = np.array([0.1, 0.2]) * DT**0.7 / gamma(1.7)
    np.testing.assert_allclose(batch.spray_integrals, expected, rtol=1e-14)
