"""The solver's state accessors and its refusal of bad input."""

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import CircularPath, FieldModel, FieldSolver, Grid, PointSource, Spray

SMALL = Grid(nx=4, ny=3)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("alpha", 1.0, r"alpha = 1.0 is outside the allowed range \(0.0, 1.0\)"),
        ("alpha", 0.0, r"alpha = 0.0 is outside the allowed range \(0.0, 1.0\)"),
        ("alpha", float("nan"), r"alpha = nan is not finite"),
        ("lam", -0.5, r"lam = -0.5 is outside the allowed range \[0.0, inf\)"),
        ("k", 0.0, r"k = 0.0 is outside the allowed range \(0.0, inf\)"),
        ("dt", -0.004, r"dt = -0.004 is outside the allowed range \(0.0, inf\)"),
        ("dt", 0.0, r"dt = 0.0 is outside the allowed range \(0.0, inf\)"),
        ("grid", (30, 30), r"grid = \(30, 30\) is not one of Grid"),
        ("history", "soe", r"history = 'soe' is not one of ExactHistory, SOEHistory"),
        ("clip_negative", 1, r"clip_negative = 1 is not one of bool"),
    ],
)
def test_bad_model_parameter_is_refused_naming_value_and_range(field, value, message):
    with pytest.raises(ParameterError, match=message):
        FieldModel(**{field: value})


def test_initial_field_with_nan_or_wrong_shape_is_refused():
    model = FieldModel(grid=SMALL)
    initial = np.zeros(SMALL.shape)
    initial[1, 2] = np.nan
    nan_message = r"initial has the non-finite value nan at index \(1, 2\)"
    with pytest.raises(ParameterError, match=nan_message):
        FieldSolver(model, initial=initial)
    with pytest.raises(ParameterError, match=r"initial has shape \(3, 4\); allowed shape \(4, 5\)"):
        FieldSolver(model, initial=np.zeros((3, 4)))


def test_bad_forcing_spray_and_source_objects_are_refused():
    model = FieldModel(grid=SMALL)
    solver = FieldSolver(model)
    inf_message = r"forcing has the non-finite value inf at index \(0, 0\)"
    with pytest.raises(ParameterError, match=inf_message):
        solver.advance(forcing=np.full(SMALL.shape, np.inf))
    with pytest.raises(ParameterError, match=r"sprays\[0\] = \(0.5, 0.5, -1.0\) is not one of"):
        solver.advance([(0.5, 0.5, -1.0)])  # type: ignore[list-item]
    with pytest.raises(ParameterError, match=r"sources\[1\] = .* is not one of PointSource"):
        FieldSolver(model, [PointSource(), (0.8, 0.2)])  # type: ignore[list-item]
    assert solver.step == 0  # refused steps do not advance


@pytest.mark.parametrize(
    ("position", "rate", "message"),
    [
        ((0.5, 1.5), -1.0, r"sprays\[1\]: position y = 1.5 is outside the allowed range"),
        ((0.5, 0.5), 2.0, r"sprays\[1\]: rate = 2.0 is outside the allowed range"),
        ((float("nan"), 0.5), -1.0, r"sprays\[1\]: position x = nan is not finite"),
        ((0.5,), -1.0, r"sprays\[1\]: position = \(0.5,\) is not a pair"),
    ],
)
def test_sprays_given_as_positions_and_rates_are_checked_as_spray_checks_them(
    position, rate, message
):
    solver = FieldSolver(FieldModel(grid=SMALL))
    with pytest.raises(ParameterError, match=message):
        solver.advance_sprays([(0.2, 0.2), position], [-1.0, rate])
    with pytest.raises(ParameterError, match=r"2 spray positions and 1 rates"):
        solver.advance_sprays([(0.2, 0.2), (0.3, 0.3)], [-1.0])
    assert solver.step == 0  # refused steps do not advance


def test_sprays_as_positions_and_rates_step_as_spray_objects_do():
    model = FieldModel(grid=SMALL)
    by_objects, by_arrays = FieldSolver(model, [PointSource()]), FieldSolver(model, [PointSource()])
    for step in range(4):
        positions, rates = [(0.1 * step, 0.3), (0.9, 0.2 * step)], [-0.5 * step, -0.25]
        by_objects.advance([Spray(p, r) for p, r in zip(positions, rates, strict=True)])
        by_arrays.advance_sprays(positions, rates)
        np.testing.assert_array_equal(by_arrays.phi, by_objects.phi)
    assert by_arrays.metrics() == by_objects.metrics()


def test_moving_source_leaving_the_square_is_refused_with_its_time_and_position():
    model = FieldModel(dt=1.0, grid=SMALL)
    solver = FieldSolver(
        model, [PointSource(path=CircularPath(cx=0.5, cy=0.2, radius=0.3, period=4.0))]
    )
    solver.advance()  # t = 1: (0.5, 0.5)
    solver.advance()  # t = 2: (0.2, 0.2)
    with pytest.raises(ParameterError, match=r"sources\[0\] at t = 3.0 is at \(.*\), outside"):
        solver.advance()  # t = 3: (0.5, -0.1)
    assert solver.step == 2


def test_state_accessors_give_time_read_only_phi_and_sensors():
    model = FieldModel(dt=0.5, grid=SMALL)
    initial = np.arange(20.0).reshape(SMALL.shape)
    solver = FieldSolver(model, initial=initial)
    np.testing.assert_array_equal(solver.phi, initial)
    np.testing.assert_array_equal(solver.sensors(), initial[1:-1, 1:-1])
    with pytest.raises(ValueError, match="read-only"):
        solver.phi[0, 0] = 1.0
    solver.advance()
    solver.advance()
    assert solver.step == 2
    assert solver.t == 1.0
    assert solver.metrics().peak == solver.phi.max()
