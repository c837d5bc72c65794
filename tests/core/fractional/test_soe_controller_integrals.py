"""The controllers' RL integrals with the SOE history, at the paper's step and orders.

The scenario's ``field.history = "soe"`` gives the FOPI integrals of eqs. (20), (26) the
same fast history as the field (``system.builders.robot_params``). These tests bound their
error against the exact full-history integral over 20,000 steps (80 s at dt = 0.004) and
check that it falls with the SOE tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest
from fodiff_core.fractional import ExactHistory, IntegralSpec, SOEHistory, make_integral

DT = 0.004  # section 5.1
STEPS = 20_000


def controller_like_signal() -> np.ndarray:
    """An error 2-vector as the motion law sees it: a decaying offset with a slow wobble."""
    t = DT * np.arange(STEPS + 1)
    return np.stack([0.3 * np.exp(-0.5 * t) + 0.01 * np.sin(0.7 * t), 0.2 * np.cos(0.1 * t)], 1)


def integrate(order: float, history, samples: np.ndarray) -> np.ndarray:
    operator = make_integral(IntegralSpec(order, "trapezoid", history), DT, (2,))
    return np.array([operator.update(sample) for sample in samples])


@pytest.fixture(scope="module")
def samples() -> np.ndarray:
    return controller_like_signal()


@pytest.fixture(scope="module")
def exact(samples: np.ndarray) -> dict[float, np.ndarray]:
    return {order: integrate(order, ExactHistory(), samples) for order in (0.5, 0.7, 0.9)}


@pytest.mark.parametrize("order", [0.5, 0.7, 0.9])  # gamma of eq. (32), gamma and beta of (27)
def test_soe_integral_at_the_scenario_tolerance_is_within_2e_10_of_exact(samples, exact, order):
    # the scenario's default: SOEHistory(1e-9, t_max=1e4), as robot_params builds it
    # (measured over 80 s: 3e-12 for 0.5, 3e-11 for 0.7, 1.2e-10 for 0.9, relative)
    fast = integrate(order, SOEHistory(1e-9), samples)
    error = np.max(np.abs(fast - exact[order]))
    assert error <= 2e-10 * np.max(np.abs(exact[order]))
    assert error > 0.0  # really another computation


@pytest.mark.parametrize("order", [0.5, 0.9])
def test_soe_integral_error_falls_with_the_tolerance(samples, exact, order):
    tolerances = (1e-4, 1e-6, 1e-8)
    errors = [
        np.max(np.abs(integrate(order, SOEHistory(tolerance), samples) - exact[order]))
        for tolerance in tolerances
    ]
    scale = np.max(np.abs(exact[order]))
    for tolerance, error in zip(tolerances, errors, strict=True):
        assert error <= tolerance * scale
    # each hundredfold tighter tolerance gains at least a factor of ten
    assert errors[1] < errors[0] / 10.0
    assert errors[2] < errors[1] / 10.0
