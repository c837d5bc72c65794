"""Control laws by name: the built-in fopi/pi/p, a user's class, and every refusal."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.control import (
    MOTION_LAWS,
    SPRAY_LAWS,
    MotionGains,
    RobotBatch,
    RobotParams,
    SprayGains,
)
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import BUILT_IN_LAWS, Scenario
from fodiff_testing import user_laws
from fodiff_testing.runs import short

DT = 0.004
ROBOTS = 5
STEPS = 200
USER = "fodiff_testing.user_laws"


def _run(params: RobotParams, seed: int = 7) -> dict[str, np.ndarray]:
    """Step a batch of ROBOTS robots STEPS steps on random inputs; return what it did."""
    rng = np.random.default_rng(seed)
    batch = RobotBatch(params, DT, rng.uniform(0.1, 0.9, (ROBOTS, 2)))
    motion, spray = [], []
    for _ in range(STEPS):
        command = batch.control(
            batch.t,
            rng.uniform(0.0, 1.0, (ROBOTS, 2)),
            rng.uniform(0.5, 2.0, ROBOTS),
            rng.normal(0.1, 0.2, ROBOTS),
        )
        batch.advance(command.motion)
        motion.append(command.motion)
        spray.append(command.spray_rates)
    return {
        "motion": np.array(motion),
        "spray": np.array(spray),
        "positions": batch.positions,
        "sprayed": batch.sprayed,
    }


def _params(motion: MotionGains, spray: SprayGains) -> RobotParams:
    return RobotParams(motion=motion, spray=spray, t_on=0.2)


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    for name, value in a.items():
        assert np.array_equal(value, b[name]), name


def test_the_built_in_laws_are_fopi_pi_and_p():
    assert tuple(MOTION_LAWS) == tuple(SPRAY_LAWS) == BUILT_IN_LAWS == ("fopi", "pi", "p")
    assert MotionGains().law == SprayGains().law == "fopi"


def test_pi_by_name_is_fopi_of_order_one_bit_for_bit():
    named = _run(_params(MotionGains(law="pi", beta=0.6), SprayGains(law="pi", gamma=0.4)))
    ordered = _run(_params(MotionGains(beta=1.0), SprayGains(gamma=1.0)))
    fractional = _run(_params(MotionGains(beta=0.6), SprayGains(gamma=0.4)))
    _same(named, ordered)
    assert not np.array_equal(named["spray"], fractional["spray"])


def test_p_by_name_is_fopi_without_integral_gain_bit_for_bit():
    named = _run(_params(MotionGains(law="p", hi=3.0), SprayGains(law="p", hir=20.0)))
    zero = _run(_params(MotionGains(hi=0.0), SprayGains(hir=0.0)))
    _same(named, zero)
    assert not np.array_equal(named["motion"], _run(_params(MotionGains(), SprayGains()))["motion"])


def test_a_users_motion_law_is_stepped_as_the_built_in_it_restates():
    user = _run(_params(MotionGains(law=f"{USER}:ProportionalMotion"), SprayGains()))
    built_in = _run(_params(MotionGains(law="p"), SprayGains()))
    _same(user, built_in)
    batch = RobotBatch(
        _params(MotionGains(law=f"{USER}:ProportionalMotion"), SprayGains()), DT, [(0.5, 0.5)]
    )
    assert np.isnan(batch.motion_integrals).all()  # the law has no integral term


def test_a_users_spray_law_gets_one_mean_per_robot_from_t_on_within_the_limits():
    spray = SprayGains(law=f"{USER}:CountingSpray", law_params=(("rate", 5.0),), capacity=0.123)
    batch = RobotBatch(_params(MotionGains(), spray), DT, [(0.2, 0.2), (0.8, 0.8)])
    rates = []
    for _ in range(100):
        command = batch.control(batch.t, [(0.5, 0.5)] * 2, [1.0, 1.0], [0.1, -0.2])
        batch.advance(command.motion)
        rates.append(command.spray_rates)
    law = user_laws.CountingSpray.made[-1]
    assert len(law.seen) == 50  # t_on = 0.2 s is step 50
    assert all(np.array_equal(means, [0.1, -0.2]) for means in law.seen)
    # -5 spends 0.02 a step: six full steps from t_on, the seventh cut to 0.003, then none
    assert np.all(np.array(rates[:50]) == 0.0)
    assert np.all(np.array(rates[50:56]) == -5.0)
    assert np.array(rates[56]) == pytest.approx(-0.75, rel=1e-12)
    assert np.all(np.array(rates[57:]) == 0.0)
    assert np.array_equal(batch.sprayed, [0.123, 0.123])
    assert np.isnan(batch.spray_integrals).all()


def test_a_users_positive_rates_are_clipped_to_zero():
    spray = SprayGains(law=f"{USER}:CountingSpray", law_params=(("rate", -3.0),))
    assert np.all(_run(_params(MotionGains(), spray))["spray"] == 0.0)


def _at_once(spray: SprayGains, robots: int) -> RobotBatch:
    """A batch of ``robots`` robots whose control starts at t = 0."""
    return RobotBatch(
        RobotParams(spray=spray, t_on=0.0), DT, [(0.1 * (i + 1), 0.5) for i in range(robots)]
    )


def test_a_law_cannot_write_into_its_inputs():
    batch = _at_once(SprayGains(law=f"{USER}:Writer"), 1)
    with pytest.raises(ValueError, match="read-only"):
        batch.control(0.0, [(0.5, 0.5)], [1.0], [0.3])


def test_a_laws_output_of_the_wrong_shape_is_refused_naming_the_key():
    batch = _at_once(SprayGains(law=f"{USER}:WrongShape"), 2)
    with pytest.raises(
        ParameterError,
        match=r"spray\.law = .*WrongShape.*rate\(\) returned an array of shape \(\); expected "
        r"finite reals of shape \(2,\)",
    ):
        batch.control(0.0, [(0.5, 0.5)] * 2, [1.0, 1.0], [0.1, 0.1])


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        (
            {"spray.law": "fopii"},
            r"spray\.law = 'fopii' is neither a built-in law \('fopi', "
            r"'pi', 'p'\) nor 'module\.path:ClassName'; did you mean 'fopi'\?",
        ),
        (
            {"motion.law": "nosuch_module_xyz:Law"},
            r"motion\.law = 'nosuch_module_xyz:Law': "
            r"module 'nosuch_module_xyz' does not load \(ModuleNotFoundError: No module named",
        ),
        (
            {"spray.law": f"{USER}:Missing"},
            rf"spray\.law = '{USER}:Missing': module '{USER}' "
            r"has no 'Missing'",
        ),
        ({"spray.law": f"{USER}:not_a_class"}, r"has no class, but an object of type 'function'"),
        (
            {"spray.law": f"{USER}:NoRate"},
            r"spray\.law = .*: class NoRate lacks the spray law's "
            r"method rate\(means\)",
        ),
        (
            {"motion.law": f"{USER}:CountingSpray"},
            r"motion\.law = .*: class CountingSpray lacks "
            r"the motion law's method force\(positions, centroids, masses\)",
        ),
        ({"spray.law": f"{USER}:RateOfTwo"}, r"RateOfTwo\.rate cannot be called as rate\(means\)"),
        (
            {"spray.law": f"{USER}:NoArguments"},
            r"spray\.law = .*NoArguments.* the constructor "
            r"NoArguments\(\) cannot be called as NoArguments\(gains, dt, robots, "
            r"\*\*spray\.law_params\)",
        ),
        (
            {"spray.law": f"{USER}:CountingSpray"},
            r"spray\.law_params = '': .*missing a required "
            r"argument: 'rate'",
        ),
        (
            {"spray.law": f"{USER}:CountingSpray", "spray.law_params": "rate=1, pace=2"},
            r"spray\.law_params = 'rate=1\.0, pace=2\.0'.*unexpected keyword argument 'pace'",
        ),
        (
            {"spray.law_params": "limit=1"},
            r"spray\.law_params = 'limit=1\.0': the built-in "
            r"spray\.law 'fopi' takes no parameters",
        ),
        (
            {"motion.law": "p", "motion.law_params": "k=1"},
            r"motion\.law_params .* the built-in "
            r"motion\.law 'p' takes no parameters",
        ),
        (
            {"spray.law_params": "limit 0.5"},
            r"spray\.law_params = 'limit 0\.5': 'limit 0\.5' is "
            r"not 'name=number'",
        ),
        ({"spray.law_params": "limit=fast"}, r"'limit=fast' is not 'name=number'"),
        (
            {"spray.law_params": "limit=1, limit=2"},
            r"spray\.law_params = .*'limit' is given 2 "
            r"times",
        ),
        ({"spray.law_params": "2x=1"}, r"'2x' is not a parameter name"),
        ({"spray.law_params": "limit=inf"}, r"limit = inf is not finite"),
        ({"spray.law": 3}, r"spray\.law = 3 has type int; expected str"),
    ],
)
def test_bad_law_keys_are_refused_at_start_naming_the_key_and_the_reason(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


@pytest.mark.parametrize(
    ("source", "error"),
    [
        ("def broken(:\n", "SyntaxError"),
        ("raise ImportError('needs a library this machine lacks')\n", "ImportError: needs a "),
        ("import numpy\nnumpy.no_such_function()\n", "AttributeError"),
    ],
)
def test_a_module_that_does_not_load_is_refused_with_its_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, source: str, error: str
):
    name = f"broken_law_{tmp_path.name}"  # a module name of its own: imports are cached
    (tmp_path / f"{name}.py").write_text(source, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(
        ParameterError,
        match=rf"spray\.law = '{name}:Law': module '{name}' "
        rf"does not load \({error}",
    ):
        Scenario.from_parameters({"spray.law": f"{name}:Law"})


def test_a_users_law_runs_headless_and_moves_the_numbers():
    base = short("static")
    user = dataclasses.replace(
        base,
        spray=dataclasses.replace(base.spray, law=f"{USER}:CountingSpray", law_params="rate=0.2"),
    )
    result = driver.run(user)
    on = base.control_start_step
    assert np.all(result.spray_rates[:on] == 0.0)
    assert np.all(result.spray_rates[on:] == -0.2)
    assert (
        result.amount[-1]
        < driver.run(
            dataclasses.replace(base, control=dataclasses.replace(base.control, enabled=False))
        ).amount[-1]
    )
