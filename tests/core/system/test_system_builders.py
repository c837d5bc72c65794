"""Scenario parameters reach the core objects they configure."""

import dataclasses
import math

import pytest
from fodiff_core import driver
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import ExactHistory, SOEHistory
from fodiff_core.pde import CircularPath, StaticPath
from fodiff_core.scenario import PRESETS, Scenario
from fodiff_core.system import (
    FieldStep,
    check_sources_in_square,
    field_model,
    point_sources,
    robot_params,
    sensor_area,
)


def test_field_model_carries_every_field_parameter():
    scenario = Scenario.from_parameters(
        {
            "field.alpha": 0.5,
            "field.lam": 0.25,
            "field.k": 0.02,
            "field.dt": 0.002,
            "field.nx": 20,
            "field.ny": 10,
            "field.boundary.top.kind": "dirichlet",
            "field.boundary.top.value": 2.0,
            "field.boundary.left.p1": 0.5,
            "field.boundary.left.p2": -1.0,
            "field.history": "soe",
            "field.soe_tolerance": 1e-6,
            "field.spray_shape": "disc",
            "field.spray_radius": 0.1,
            "field.clip_negative": False,
        }
    )
    model = field_model(scenario)
    assert (model.alpha, model.lam, model.k, model.dt) == (0.5, 0.25, 0.02, 0.002)
    assert (model.grid.nx, model.grid.ny) == (20, 10)
    assert (model.boundary.top.kind, model.boundary.top.value) == ("dirichlet", 2.0)
    assert (model.boundary.left.p1, model.boundary.left.p2) == (0.5, -1.0)
    assert model.boundary.right.kind == "neumann"
    assert model.history == SOEHistory(tolerance=1e-6)
    assert (model.spray_shape.kind, model.spray_shape.radius) == ("disc", 0.1)
    assert model.clip_negative is False
    assert field_model(Scenario()).history == SOEHistory(tolerance=1e-9)
    exact = Scenario.from_parameters({"field.history": "exact"})
    assert field_model(exact).history == ExactHistory()
    assert sensor_area(scenario) == (1 / 20) * (1 / 10)


def test_sources_follow_the_source_kind():
    (static,) = point_sources(PRESETS["static"])
    assert static.path == StaticPath(0.8, 0.2)
    assert static.strength.value(1.0) == 20.0 * math.exp(-1.0)
    (moving,) = point_sources(PRESETS["moving"])
    assert moving.path == CircularPath(0.5, 0.2, 0.3, 50.0)  # eq. (29)
    assert moving.path.position(12.5) == (0.5 + 0.3 * math.cos(math.pi / 2), 0.5)
    assert point_sources(Scenario.from_parameters({"source.kind": "none"})) == ()


def test_robot_params_map_gains_limits_and_zero_means_unlimited():
    params = robot_params(PRESETS["moving"])
    assert (params.motion.hp, params.motion.hi, params.motion.hv, params.motion.beta) == (
        9.0,
        1.0,
        1.0,
        0.9,
    )
    assert (params.spray.hpr, params.spray.hir, params.spray.gamma) == (10.0, 10.0, 0.5)
    assert params.spray.capacity == math.inf
    assert (params.dynamics.h_vel, params.dynamics.h_acc) == (math.inf, math.inf)
    assert params.t_on == 1.0
    limited = robot_params(
        Scenario.from_parameters(
            {
                "motion.max_speed": 0.5,
                "motion.max_accel": 2.0,
                "spray.capacity": 3.0,
                "motion.order": "first",
                "motion.form": "mass",
                "control.integral_method": "grunwald",
            }
        )
    )
    assert (limited.dynamics.h_vel, limited.dynamics.h_acc) == (0.5, 2.0)
    assert limited.spray.capacity == 3.0
    assert (limited.dynamics.order, limited.motion.form) == ("first", "mass")
    assert limited.motion.method == limited.spray.method == "grunwald"


def test_a_source_path_leaving_the_square_is_refused_before_the_run():
    moving = PRESETS["moving"]
    dt = moving.field.dt
    # eq. (29): y = 0.2 + 0.3 sin(2 pi t / 50) < 0 from t = 25 + 25 asin(2/3) / pi = 30.80...
    first_outside = math.ceil((25.0 + 25.0 * math.asin(2.0 / 3.0) / math.pi) / dt)
    check_sources_in_square(moving, first_outside - 1)  # every step inside: accepted
    FieldStep(moving, first_outside - 1)
    with pytest.raises(ParameterError, match=r"leaves the unit square at t = 30\.808 s") as err:
        FieldStep(moving, first_outside)
    assert "run.duration <= 30.804 s" in str(err.value)
    with pytest.raises(ParameterError, match="leaves the unit square"):
        driver.run(moving, duration=32.0)  # refused at once, not after 30.8 s of stepping
    longer = dataclasses.replace(moving, run=dataclasses.replace(moving.run, duration=32.0))
    with pytest.raises(ParameterError, match="leaves the unit square"):
        FieldStep(longer)  # the node's case: the scenario's own duration
    check_sources_in_square(PRESETS["static"], 10**5)  # a static source never leaves


def test_robot_params_give_the_controllers_the_field_history_mode():
    # the FOPI integrals of eqs. (20), (26) use the scenario's history, as the field does
    params = robot_params(Scenario.from_parameters({"field.soe_tolerance": 1e-7}))
    assert params.motion.history == params.spray.history == SOEHistory(tolerance=1e-7)
    exact = robot_params(Scenario.from_parameters({"field.history": "exact"}))
    assert exact.motion.history == exact.spray.history == ExactHistory()
