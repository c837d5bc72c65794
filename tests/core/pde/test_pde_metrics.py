"""Field metrics against closed forms."""

import math

import numpy as np
import pytest
from fodiff_core.pde import Grid, field_metrics


def test_metrics_of_a_constant_field():
    grid = Grid(nx=10, ny=10)
    w = grid.node_weights()
    metrics = field_metrics(np.full(grid.shape, 3.0), w, wasted=0.25)
    assert metrics.amount == pytest.approx(3.0)
    assert metrics.l2_norm == pytest.approx(3.0)
    assert metrics.peak == 3.0
    assert metrics.wasted == 0.25
    # nodal amounts: 81 cells of 0.03, 36 half cells, 4 quarter cells
    nodal = math.sqrt(81 * 0.03**2 + 36 * 0.015**2 + 4 * 0.0075**2)
    assert metrics.l2_norm_nodal == pytest.approx(nodal)


def test_metrics_of_a_single_spike():
    grid = Grid(nx=30, ny=30)
    phi = np.zeros(grid.shape)
    phi[6, 24] = 900.0  # amount 1 at (0.8, 0.2)
    metrics = field_metrics(phi, grid.node_weights(), wasted=0.0)
    assert metrics.amount == pytest.approx(1.0)
    assert metrics.l2_norm_nodal == pytest.approx(1.0)
    assert metrics.l2_norm == pytest.approx(30.0)
    assert metrics.peak == 900.0
