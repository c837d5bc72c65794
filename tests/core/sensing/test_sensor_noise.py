"""Sensor noise (sensing.noise_std, noise_seed): zero is exact, seeded, drawn per step."""

import dataclasses

import numpy as np
import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import Scenario, SensingSettings
from fodiff_core.sensing import SensorNoise
from fodiff_core.system import FieldStep
from fodiff_testing.runs import assert_identical, headless, short


def _noisy(std: float, seed: int, scenario: Scenario | None = None) -> Scenario:
    base = short("static") if scenario is None else scenario
    sensing = dataclasses.replace(base.sensing, noise_std=std, noise_seed=seed)
    return dataclasses.replace(base, sensing=sensing)


def test_zero_noise_returns_the_readings_unchanged():
    readings = np.linspace(0.0, 1.0, 7)
    assert np.array_equal(SensorNoise(0.0, 3).apply(readings, 5), readings)


def test_noise_has_the_given_spread_and_no_bias():
    # 20 steps x 841 sensors of a field that is 0 at t = 0: the readings are the noise alone.
    noise = SensorNoise(0.3, 11)
    draws = np.concatenate([noise.apply(np.zeros(841), step) for step in range(20)])
    assert abs(draws.mean()) < 4 * 0.3 / np.sqrt(draws.size)
    assert draws.std() == pytest.approx(0.3, rel=0.03)


def test_a_steps_noise_depends_on_the_seed_and_the_step_only():
    noise = SensorNoise(0.1, 4)
    late_first = noise.apply(np.zeros(5), 9)
    for step in range(9):
        noise.apply(np.zeros(5), step)
    assert np.array_equal(noise.apply(np.zeros(5), 9), late_first)
    assert not np.array_equal(noise.apply(np.zeros(5), 8), late_first)
    assert not np.array_equal(SensorNoise(0.1, 5).apply(np.zeros(5), 9), late_first)


def test_a_stream_draws_noise_of_its_own_and_none_is_the_networks():
    network = SensorNoise(0.1, 4).apply(np.zeros(5), 9)
    assert np.array_equal(network, np.random.default_rng([4, 9]).normal(0.0, 0.1, 5))
    onboard = SensorNoise(0.1, 4, (1,)).apply(np.zeros(5), 9)
    assert np.array_equal(onboard, np.random.default_rng([4, 9, 1]).normal(0.0, 0.1, 5))
    assert not np.any(onboard == network)


def test_the_field_publishes_noisy_readings_and_exact_metrics():
    exact = FieldStep(short("static")).state()
    noisy = FieldStep(_noisy(0.2, 1)).state()
    assert np.all(exact.sensors == 0.0)  # phi = 0 at t = 0
    assert np.array_equal(noisy.sensors, SensorNoise(0.2, 1).apply(exact.sensors, 0))
    assert (noisy.amount, noisy.peak, noisy.l2_norm) == (exact.amount, exact.peak, exact.l2_norm)


def test_zero_noise_equals_no_noise_bit_for_bit():
    assert_identical(driver.run(_noisy(0.0, 12345)), headless("static"))


def test_the_same_seed_gives_the_same_run_and_another_seed_another():
    first = driver.run(_noisy(0.05, 7))
    assert_identical(driver.run(_noisy(0.05, 7)), first)
    other = driver.run(_noisy(0.05, 8))
    k_on = 250  # before control the noise reaches no number of the run
    assert np.array_equal(other.amount[: k_on + 1], first.amount[: k_on + 1])
    assert not np.array_equal(other.spray_rates[k_on:], first.spray_rates[k_on:])
    assert not np.array_equal(other.amount, first.amount)
    assert not np.array_equal(first.spray_rates, headless("static").spray_rates)


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        ({"sensing.noise_std": -0.1}, r"sensing\.noise_std = -0\.1 is outside the allowed range"),
        ({"sensing.noise_seed": -1}, r"sensing\.noise_seed = -1 is outside the allowed range"),
        ({"sensing.noise_seed": 0.5}, r"sensing\.noise_seed = 0\.5 is not an integer"),
    ],
)
def test_bad_noise_keys_are_refused_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


def test_noise_settings_default_to_exact_readings():
    assert SensingSettings().noise_std == 0.0
    assert SensorNoise.of(Scenario()) == SensorNoise(0.0, 0)
