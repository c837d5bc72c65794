"""Shared helpers of the fractional-operator tests."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pytest


def _orders(errors: Sequence[float]) -> np.ndarray:
    """Observed orders log2(e_i / e_{i+1}) of errors measured at halved steps."""
    values = np.asarray(errors, dtype=float)
    return np.log2(values[:-1] / values[1:])


@pytest.fixture
def observed_orders() -> Callable[[Sequence[float]], np.ndarray]:
    """The orders of convergence between successive halvings of the step."""
    return _orders
