"""Shared references for the field tests."""

from collections.abc import Callable

import numpy as np
import pytest
from scipy.special import gamma

L1Reference = Callable[[np.ndarray, float, float, float], np.ndarray]


def tempered_l1(values: np.ndarray, alpha: float, lam: float, dt: float) -> np.ndarray:
    """The L1 tempered Caputo derivative at t_1..t_N of samples f_0..f_N, from its definition.

    D f(t_{n+1}) = sum_{j=0}^{n} b_j (e^{-lam j dt} f_{n+1-j} - e^{-lam (j+1) dt} f_{n-j})
                   / (Gamma(2 - alpha) dt^alpha),   b_j = (j+1)^{1-alpha} - j^{1-alpha},
    i.e. L1 on e^{lam t} f with the factor e^{-lam t_{n+1}} folded into each term.
    """
    values = np.asarray(values, dtype=np.float64)
    steps = values.shape[0] - 1
    j = np.arange(steps, dtype=np.float64)
    b = (j + 1) ** (1 - alpha) - j ** (1 - alpha)
    scale = 1.0 / (gamma(2 - alpha) * dt**alpha)
    result = np.empty_like(values[1:])
    for n in range(steps):
        lags = np.arange(n + 1)
        newer = values[n + 1 - lags]
        older = values[n - lags]
        terms = b[: n + 1] * (
            np.exp(-lam * lags * dt) * newer.T - np.exp(-lam * (lags + 1) * dt) * older.T
        )
        result[n] = scale * terms.sum(axis=-1)
    return result


@pytest.fixture
def l1_reference() -> L1Reference:
    """The scalar (or per-entry) tempered L1 derivative from its definition."""
    return tempered_l1
