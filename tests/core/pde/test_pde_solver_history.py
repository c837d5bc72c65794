"""The sum-of-exponentials history gives the exact-history field within its tolerance."""

import numpy as np
from fodiff_core.fractional import ExactHistory, SOEHistory
from fodiff_core.pde import FieldModel, FieldSolver, Grid, PointSource, Spray


def _trajectory(model: FieldModel, steps: int) -> np.ndarray:
    solver = FieldSolver(model, [PointSource()])
    spray = [Spray(position=(0.7, 0.3), rate=-0.5)]
    fields = []
    for step in range(steps):
        solver.advance(spray if step % 7 == 0 else ())
        if step % 500 == 499:
            fields.append(solver.phi.copy())
    return np.array(fields)


def test_soe_history_matches_exact_history_over_10000_steps():
    tolerance = 1e-9
    base = FieldModel(dt=0.004, grid=Grid(nx=4, ny=4), clip_negative=False)
    exact = _trajectory(base, 10000)
    fast = _trajectory(
        FieldModel(
            dt=0.004,
            grid=Grid(nx=4, ny=4),
            clip_negative=False,
            history=SOEHistory(tolerance=tolerance, t_max=100.0),
        ),
        10000,
    )
    assert isinstance(base.history, ExactHistory)
    scale = np.abs(exact).max(axis=(1, 2), keepdims=True)
    assert np.abs(fast - exact).max() > 0.0  # the two histories are really different
    np.testing.assert_array_less(np.abs(fast - exact) / scale, tolerance)
