"""RobotBatch: robots stepped as arrays give bit for bit each robot stepped alone."""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.control import (
    Dynamics,
    MotionGains,
    Robot,
    RobotBatch,
    RobotParams,
    SprayGains,
)
from fodiff_core.errors import ParameterError, StepOrderError
from fodiff_core.fractional import ExactHistory, HistoryMode, SOEHistory

DT = 0.004
ROBOTS = 9
STEPS = 300

# (motion gains, spray gains) of the three laws: fractional PI, integer PI, P
LAWS = {
    "FOPI": (dict(hp=6.0, hi=1.0, beta=0.9), dict(hpr=10.0, hir=15.0, gamma=0.7)),
    "PI": (dict(hp=6.0, hi=1.0, beta=1.0), dict(hpr=10.0, hir=15.0, gamma=1.0)),
    "P": (dict(hp=6.0, hi=0.0, beta=0.9), dict(hpr=10.0, hir=0.0, gamma=0.7)),
}


def _params(law: str, order: str, form: str, bounded: bool, history: HistoryMode) -> RobotParams:
    motion, spray = LAWS[law]
    return RobotParams(
        motion=MotionGains(**motion, hv=1.0, form=form, history=history),
        spray=SprayGains(**spray, capacity=0.05, history=history),
        dynamics=Dynamics(
            order=order,
            h_vel=0.8 if bounded else float("inf"),
            h_acc=20.0 if bounded else float("inf"),
        ),
        t_on=0.2,
    )


def _inputs(seed: int) -> tuple[np.ndarray, ...]:
    """Random float64 inputs: starts (some on walls), centroids beyond them, masses, means.

    The centroids pull some robots into the walls; the means have both signs.
    """
    rng = np.random.default_rng(seed)
    starts = rng.uniform(0.0, 1.0, (ROBOTS, 2))
    starts[0] = (0.0, 1.0)
    starts[1, 0] = 1.0
    centroids = rng.uniform(-0.6, 1.6, (STEPS, ROBOTS, 2))
    masses = rng.uniform(0.0, 3.0, (STEPS, ROBOTS))
    means = rng.normal(0.05, 0.2, (STEPS, ROBOTS))
    return starts, centroids, masses, means


@pytest.mark.parametrize("history", [ExactHistory(), SOEHistory()], ids=["exact", "soe"])
@pytest.mark.parametrize("bounded", [False, True], ids=["free", "bounded"])
@pytest.mark.parametrize("form", ["plain", "mass"])
@pytest.mark.parametrize("order", ["first", "second"])
@pytest.mark.parametrize("law", sorted(LAWS))
def test_batch_equals_robots_stepped_one_by_one_exactly(
    law: str, order: str, form: str, bounded: bool, history: HistoryMode
) -> None:
    params = _params(law, order, form, bounded, history)
    starts, centroids, masses, means = _inputs(seed=sorted(LAWS).index(law) + 10 * bounded)
    batch = RobotBatch(params, DT, starts)
    robots = [Robot(params, DT, start) for start in starts]
    clamped = cut = 0
    for k in range(STEPS):
        command = batch.control(batch.t, centroids[k], masses[k], means[k])
        alone = [
            robot.control(robot.t, centroids[k, i], masses[k, i], means[k, i])
            for i, robot in enumerate(robots)
        ]
        assert np.array_equal(command.motion, np.array([c.motion for c in alone]))
        assert np.array_equal(command.spray_rates, np.array([c.spray_rate for c in alone]))
        batch.advance(command.motion)
        for robot, single in zip(robots, alone, strict=True):
            robot.advance(single.motion)
        assert np.array_equal(batch.positions, np.array([r.position for r in robots]))
        assert np.array_equal(batch.velocities, np.array([r.velocity for r in robots]))
        assert np.array_equal(batch.sprayed, np.array([r.sprayed for r in robots]))
        assert np.array_equal(batch.motion_integrals, np.array([r.motion_integral for r in robots]))
        assert np.array_equal(batch.spray_integrals, np.array([r.spray_integral for r in robots]))
        on_wall = (batch.positions == 0.0) | (batch.positions == 1.0)
        clamped += int(on_wall.any(axis=1).sum())
        cut += int((batch.remaining == 0.0).sum())
    # the run exercised the wall clamp and the capacity cut, for some robots and not others
    assert 0 < clamped < STEPS * ROBOTS
    assert cut > 0
    assert np.array_equal(
        [robot.position_xy for robot in robots], [batch.position_xy(i) for i in range(ROBOTS)]
    )


def test_bounds_saturate_some_robots_and_not_others() -> None:
    # the bounded runs above compare saturated and free rows in one batch
    params = _params("FOPI", "second", "plain", True, ExactHistory())
    starts, centroids, masses, means = _inputs(seed=3)
    batch = RobotBatch(params, DT, starts)
    speeds = []
    for k in range(STEPS):
        batch.advance(batch.control(batch.t, centroids[k], masses[k], means[k]).motion)
        velocities = batch.velocities
        speeds.append(np.hypot(velocities[:, 0], velocities[:, 1]))
    at_bound = np.isclose(np.array(speeds), 0.8, rtol=1e-12)
    assert at_bound.any()
    assert not at_bound.all()


@pytest.mark.parametrize(
    ("inputs", "match"),
    [
        ((((0.5, 0.5), (0.5, np.nan)), (1.0, 1.0), (0.1, 0.1)), r"centroids has the non-finite"),
        ((((0.5, 0.5),), (1.0, 1.0), (0.1, 0.1)), r"centroids has shape \(1, 2\), expected"),
        ((((0.5, 0.5), (0.5, 0.5)), (1.0, np.inf), (0.1, 0.1)), r"masses has the non-finite"),
        ((((0.5, 0.5), (0.5, 0.5)), (1.0, 1.0), "xy"), r"means = 'xy' is not a real array"),
    ],
)
def test_bad_batch_input_is_refused_naming_it(inputs: tuple[object, ...], match: str) -> None:
    batch = RobotBatch(RobotParams(t_on=0.0), DT, ((0.2, 0.2), (0.7, 0.7)))
    with pytest.raises(ParameterError, match=match):
        batch.control(0.0, *inputs)


def test_bad_batch_start_and_step_order_are_refused() -> None:
    with pytest.raises(ParameterError, match=r"positions = .* outside the allowed range"):
        RobotBatch(RobotParams(), DT, ((0.2, 0.2), (1.2, 0.7)))
    with pytest.raises(ParameterError, match=r"velocities = .* outside the allowed range"):
        RobotBatch(RobotParams(dynamics=Dynamics(h_vel=1.0)), DT, ((0.2, 0.2),), ((3.0, 4.0),))
    batch = RobotBatch(RobotParams(), DT, ((0.2, 0.2), (0.7, 0.7)))
    with pytest.raises(StepOrderError, match="advance called at step 0 before control"):
        batch.advance(np.zeros((2, 2)))
    batch.control(0.0, np.full((2, 2), 0.5), np.ones(2), np.zeros(2))
    with pytest.raises(StepOrderError, match="control called twice at step 0"):
        batch.control(0.0, np.full((2, 2), 0.5), np.ones(2), np.zeros(2))
    with pytest.raises(ParameterError, match=r"motion has shape \(1, 2\), expected \(2, 2\)"):
        batch.advance(np.zeros((1, 2)))
