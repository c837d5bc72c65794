"""Scenario parameters: the spec table, the flat round trip and validation naming the key."""

import array
import dataclasses
import math

import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS, ParamSpec, Scenario, parameter_specs
from fodiff_core.scenario.params import walk


def _leaf_fields(obj, prefix=""):
    """Dotted names of every non-dataclass field, found independently of the spec walk."""
    names = []
    for item in dataclasses.fields(obj):
        value = getattr(obj, item.name)
        if dataclasses.is_dataclass(value):
            names += _leaf_fields(value, f"{prefix}{item.name}.")
        else:
            names.append(f"{prefix}{item.name}")
    return names


def test_parameter_specs_cover_every_scenario_field_once():
    names = [spec.name for spec in parameter_specs()]
    assert names == _leaf_fields(Scenario())
    assert len(set(names)) == len(names) == 83


def test_spec_defaults_are_the_papers_static_scenario():
    specs = {spec.name: spec.default for spec in parameter_specs()}
    assert specs["field.alpha"] == 0.7
    assert specs["field.lam"] == 1.0
    assert specs["field.k"] == 0.01
    assert specs["field.dt"] == 0.004
    assert specs["source.amplitude"] == 20.0
    assert (specs["source.x"], specs["source.y"]) == (0.8, 0.2)
    assert specs["robots.initial_positions"] == (0.33, 0.33, 0.33, 0.66, 0.66, 0.33, 0.66, 0.66)
    assert (specs["motion.hv"], specs["motion.hp"], specs["motion.hi"]) == (1.0, 6.0, 1.0)
    assert (specs["motion.beta"], specs["spray.hpr"], specs["spray.hir"]) == (0.9, 10.0, 15.0)
    assert specs["spray.gamma"] == 0.7
    assert specs["control.t_on"] == 1.0
    assert specs["control.cvt_period"] == 0.2
    assert specs["run.duration"] == 6.0
    assert specs["coverage.sensing_radius"] == 0.25
    assert specs["field.spray_sigma"] == 0.05
    assert specs["control.unit"] == "nodal"
    assert (specs["field.history"], specs["field.soe_tolerance"]) == ("soe", 1e-9)


def test_spec_types_match_the_python_types_of_the_defaults():
    python = {"bool": bool, "int": int, "float": float, "str": str, "float_list": tuple}
    for spec in parameter_specs():
        assert type(spec.default) is python[spec.type], spec.name
        assert spec.description, spec.name


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_to_parameters_then_from_parameters_is_the_identity(name):
    scenario = PRESETS[name]
    flat = scenario.to_parameters()
    assert Scenario.from_parameters(flat) == scenario
    assert Scenario.from_parameters(flat).to_parameters() == flat


def test_from_parameters_changes_only_the_given_keys():
    scenario = Scenario.from_parameters({"field.boundary.top.kind": "dirichlet", "spray.hir": 3.0})
    assert scenario.field.boundary.top.kind == "dirichlet"
    assert scenario.field.boundary.left.kind == "neumann"
    assert scenario.spray.hir == 3.0
    changed = {
        key
        for key, value in scenario.to_parameters().items()
        if value != Scenario().to_parameters()[key]
    }
    assert changed == {"field.boundary.top.kind", "spray.hir"}


def test_unknown_key_is_named_with_a_suggestion():
    with pytest.raises(ParameterError, match=r"unknown parameter 'field\.alfa'.*'field\.alpha'"):
        Scenario.from_parameters({"field.alfa": 0.5})


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("field.alpha", 1.0, r"field\.alpha = 1\.0 is outside the allowed range \(0\.0, 1\.0\)"),
        ("field.alpha", "0.7", r"field\.alpha = '0\.7' has type str; expected float"),
        ("field.k", 1, r"field\.k = 1 has type int; expected float.*write e\.g\. 20\.0"),
        ("field.nx", 30.0, r"field\.nx = 30\.0 is not an integer; allowed range \[2, 1000\]"),
        ("field.nx", 1, r"field\.nx = 1 is outside the allowed range \[2, 1000\]"),
        ("field.history", "fast", r"field\.history = 'fast' is not one of 'exact', 'soe'"),
        ("control.enabled", "yes", r"control\.enabled = 'yes' has type str; expected bool"),
        ("field.boundary.left.kind", "open", r"field\.boundary\.left\.kind = 'open'"),
        ("source.x", 1.5, r"source\.x = 1\.5 is outside the allowed range \[0\.0, 1\.0\]"),
        ("field.lam", math.nan, r"field\.lam = nan is not finite"),
    ],
)
def test_bad_value_is_rejected_naming_key_value_and_range(key, value, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters({key: value})


def test_robot_outside_the_square_names_the_key_and_element():
    positions = [0.33, 0.33, 0.33, 0.66, 0.66, 1.2, 0.66, 0.66]
    with pytest.raises(
        ParameterError, match=r"robots\.initial_positions\[5\] = 1\.2 is outside .*\[0\.0, 1\.0\]"
    ):
        Scenario.from_parameters({"robots.initial_positions": positions})


def test_robot_count_must_match_the_positions():
    with pytest.raises(ParameterError, match=r"robots\.initial_positions has 8 numbers.*needs 6"):
        Scenario.from_parameters({"robots.count": 3})
    three = Scenario.from_parameters(
        {"robots.count": 3, "robots.initial_positions": [0.1, 0.1, 0.5, 0.5, 0.9, 0.9]}
    )
    assert three.robots.positions() == ((0.1, 0.1), (0.5, 0.5), (0.9, 0.9))


def test_float_list_accepts_the_array_type_rclpy_returns():
    positions = array.array("d", [0.2, 0.2, 0.8, 0.8])
    scenario = Scenario.from_parameters({"robots.count": 2, "robots.initial_positions": positions})
    assert scenario.robots.initial_positions == (0.2, 0.2, 0.8, 0.8)


def test_two_robots_at_one_point_are_rejected():
    with pytest.raises(ParameterError, match=r"robots\.initial_positions .*same point"):
        Scenario.from_parameters(
            {"robots.count": 2, "robots.initial_positions": [0.5, 0.5, 0.5, 0.5]}
        )


@pytest.mark.parametrize(
    ("key", "value"),
    [("control.t_on", 1.001), ("control.cvt_period", 0.21), ("run.duration", 6.002)],
)
def test_times_must_be_whole_numbers_of_steps(key, value):
    with pytest.raises(ParameterError, match=rf"{key} = {value!r} is not a whole number of time"):
        Scenario.from_parameters({key: value})


def test_step_counts_use_integer_arithmetic():
    scenario = Scenario()
    assert (scenario.n_steps, scenario.control_start_step, scenario.cvt_steps) == (1500, 250, 50)
    coverage = [k for k in range(scenario.n_steps + 1) if scenario.is_coverage_step(k)]
    assert coverage == list(range(250, 1501, 50))


def test_direct_construction_accepts_ints_for_floats_and_normalises_them():
    settings = dataclasses.replace(Scenario().field, k=1)
    assert settings.k == 1.0
    assert type(settings.k) is float


def test_spec_allowed_text_reads_as_an_interval_or_choices():
    spec = ParamSpec("a", "float", 0.5, "x", low=0.0, high=1.0, low_open=True)
    assert spec.allowed() == "(0.0, 1.0]"
    assert ParamSpec("b", "str", "p", "x", choices=("p", "q")).allowed() == "'p', 'q'"


def test_walk_yields_values_of_the_instance_not_the_defaults():
    moving = PRESETS["moving"]
    values = {spec.name: value for spec, value in walk(moving)}
    assert values["motion.hp"] == 9.0
    assert values["spray.hir"] == 10.0
    assert values["spray.gamma"] == 0.5
    assert values["source.kind"] == "moving"
