"""``FieldSolver.settle`` does ahead the spray-free part of the next step, changing no number."""

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import SOEHistory
from fodiff_core.pde import CircularPath, FieldModel, FieldSolver, Grid, PointSource, Spray

MODEL = FieldModel(dt=0.01, grid=Grid(nx=8, ny=6), history=SOEHistory(tolerance=1e-9))
CIRCLE = CircularPath(cx=0.5, cy=0.5, radius=0.3, period=1.0)


def _sprays(step: int) -> list[Spray]:
    return [Spray(position=(0.2 + 0.01 * step, 0.7), rate=-3.0), Spray((0.6, 0.4), -1.5)]


def test_settling_after_every_step_gives_bit_identical_fields():
    plain = FieldSolver(MODEL, [PointSource(path=CIRCLE)])
    settled = FieldSolver(MODEL, [PointSource(path=CIRCLE)])
    for step in range(60):
        plain.advance(_sprays(step))
        settled.advance(_sprays(step))
        settled.settle()
        if step % 3 == 0:
            settled.settle()  # a second call has nothing left to do
        np.testing.assert_array_equal(settled.phi, plain.phi)
        assert settled.metrics() == plain.metrics()
    assert plain.metrics().wasted > 0.0  # the sprays were clipped: the test sees the clipping


def test_a_refused_step_leaves_the_settled_inputs_whole():
    reference = FieldSolver(MODEL, [PointSource()])
    solver = FieldSolver(MODEL, [PointSource()])
    reference.advance(_sprays(0))
    solver.settle()
    with pytest.raises(ParameterError, match=r"sprays\[1\]"):
        solver.advance([_sprays(0)[0], (0.5, 0.5, -1.0)])  # type: ignore[list-item]
    solver.advance(_sprays(0))  # the first spray of the refused step is not counted twice
    np.testing.assert_array_equal(solver.phi, reference.phi)


def test_settling_refuses_a_source_that_leaves_the_square_by_the_next_step():
    solver = FieldSolver(
        FieldModel(dt=1.0, grid=Grid(nx=4, ny=3)),
        [PointSource(path=CircularPath(cx=0.5, cy=0.2, radius=0.3, period=4.0))],
    )
    solver.advance()  # t = 1: (0.5, 0.5)
    solver.advance()  # t = 2: (0.2, 0.2); at t = 3 the source is at (0.5, -0.1)
    with pytest.raises(ParameterError, match=r"sources\[0\] at t = 3.0 is at \(.*\), outside"):
        solver.settle()
    assert solver.step == 2
