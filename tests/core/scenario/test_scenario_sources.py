"""The source and initial-field keys: source.extra's list of sources and field.initial."""

import math
import os
from pathlib import Path

import numpy as np
import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.pde import CircularPath, ExponentialStrength, StaticPath
from fodiff_core.scenario import PRESETS, Scenario, load_scenario, scenario_yaml
from fodiff_core.system import FieldStep, check_sources_in_square, point_sources

TWO = "[{kind: static, x: 0.2, y: 0.7, amplitude: 10}, {kind: moving, radius: 0.1, rate: 0.0}]"


def test_extra_sources_follow_the_single_one_with_the_defaults_of_source():
    scenario = Scenario.from_parameters({"source.extra": TWO})
    keys = [key for key, _ in scenario.source.sources()]
    assert keys == ["source", "source.extra[0]", "source.extra[1]"]
    single, static, moving = point_sources(scenario)
    assert single == point_sources(PRESETS["static"])[0]
    assert static.path == StaticPath(0.2, 0.7)
    assert static.strength == ExponentialStrength(10.0, 1.0)
    assert moving.path == CircularPath(0.5, 0.2, 0.1, 50.0)  # eq. (29) with its own radius
    assert moving.strength == ExponentialStrength(20.0, 0.0)


def test_with_source_kind_none_the_list_is_every_source():
    scenario = Scenario.from_parameters({"source.kind": "none", "source.extra": TWO})
    assert [key for key, _ in scenario.source.sources()] == ["source.extra[0]", "source.extra[1]"]
    assert len(point_sources(scenario)) == 2


def test_a_block_yaml_list_reads_as_the_flow_one():
    block = "- {kind: static, x: 0.2, y: 0.7, amplitude: 10}\n- kind: moving\n  radius: 0.1\n"
    block += "  rate: 0.0\n"
    assert point_sources(Scenario.from_parameters({"source.extra": block})) == point_sources(
        Scenario.from_parameters({"source.extra": TWO})
    )


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("[{kind: static}, {kind: static, x: 1.5}]", r"source\.extra\[1\]\.x = 1\.5 is outside"),
        ("[{kind: moving, period: 0.0}]", r"source\.extra\[0\]\.period = 0\.0 is outside"),
        ("[{kind: static, amplitude: -1.0}]", r"source\.extra\[0\]\.amplitude = -1\.0 is out"),
        ("[{kind: none}]", r"source\.extra\[0\]\.kind = 'none' is not one of 'static', 'moving'"),
        ("[{kind: static, y: high}]", r"source\.extra\[0\]\.y = 'high' is not a real number"),
        ("[{kind: static, amplitud: 2.0}]", r"source\.extra\[0\]: unknown key 'amplitud'; did "),
        ("[{kind: static}, {extra: '[]'}]", r"source\.extra\[1\]: unknown key 'extra'"),
        ("{kind: static}", r"source\.extra = .* is not a YAML list of maps"),
        ("[static, moving]", r"source\.extra = .* is not a YAML list of maps"),
        ("[{kind: static", r"source\.extra = .* is not YAML"),
    ],
)
def test_a_bad_extra_source_is_refused_at_start_naming_its_key(extra, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters({"source.extra": extra})


def test_each_moving_source_leaving_the_square_is_refused_naming_it():
    # an extra circle of radius 0.3 about (0.5, 0.5), period 4 s: inside; about (0.5, 0.1):
    # y = 0.1 + 0.3 sin(pi t / 2) < 0 from t = 2 + 2 asin(1/3) / pi = 2.216 s
    extra = "[{kind: moving, cy: 0.5, period: 4.0}, {kind: moving, cy: 0.1, period: 4.0}]"
    scenario = Scenario.from_parameters({"source.kind": "none", "source.extra": extra})
    first_outside = math.ceil((2.0 + 2.0 * math.asin(1.0 / 3.0) / math.pi) / 0.004)
    check_sources_in_square(scenario, first_outside - 1)
    with pytest.raises(ParameterError, match=r"source\.extra\[1\] \(moving\) leaves the unit sq"):
        FieldStep(scenario, first_outside)


def test_the_extra_sources_and_initial_field_round_trip_through_a_parameter_file(tmp_path: Path):
    values = np.linspace(0.0, 1.0, 31 * 31).reshape(31, 31)
    np.save(tmp_path / "phi0.npy", values)
    scenario = Scenario.from_parameters(
        {"source.extra": TWO, "field.initial": str(tmp_path / "phi0.npy")}
    )
    path = tmp_path / "scenario.yaml"
    path.write_text(scenario_yaml(scenario), encoding="utf-8")
    assert load_scenario(path) == scenario
    block = Scenario.from_parameters({"source.extra": "- {kind: static, x: 0.2}\n- kind: moving\n"})
    path.write_text(scenario_yaml(block), encoding="utf-8")  # written with \n escapes
    assert load_scenario(path) == block
    assert len(point_sources(load_scenario(path))) == 3


def test_a_relative_npy_path_is_made_absolute_where_the_scenario_is_read(tmp_path: Path):
    np.save(tmp_path / "phi0.npy", np.ones((31, 31)))
    (tmp_path / "elsewhere").mkdir()
    here = Path.cwd()
    try:
        os.chdir(tmp_path)
        scenario = Scenario.from_parameters({"field.initial": "phi0.npy"})
        os.chdir(tmp_path / "elsewhere")  # another process's directory: the same file
        again = Scenario.from_parameters(scenario.to_parameters())
    finally:
        os.chdir(here)
    assert scenario.field.initial == again.field.initial == str(tmp_path / "phi0.npy")
    initial = again.field.initial_phi()
    assert initial is not None
    np.testing.assert_array_equal(initial, np.ones((31, 31)))


@pytest.mark.parametrize(
    ("flat", "message"),
    [
        ({"field.initial": "x + import"}, r"field\.initial = 'x \+ import' is neither"),
        ({"field.initial": "exp(x).T"}, r"field\.initial: 'exp\(x\)\.T' is not allowed"),
        ({"field.initial": "missing.npy"}, r"field\.initial = '/.*missing\.npy' cannot be read"),
        ({"field.initial": "x - 0.5"}, r"field\.initial has the negative value -0\.5"),
    ],
)
def test_a_bad_initial_field_is_refused_at_start_naming_the_key(flat, message):
    with pytest.raises(ParameterError, match=message):
        Scenario.from_parameters(flat)


def test_a_wrong_shape_for_the_scenarios_grid_is_refused(tmp_path: Path):
    np.save(tmp_path / "phi0.npy", np.ones((31, 31)))
    with pytest.raises(ParameterError, match=r"has shape \(31, 31\); allowed shape \(11, 21\)"):
        Scenario.from_parameters(
            {"field.nx": 20, "field.ny": 10, "field.initial": str(tmp_path / "phi0.npy")}
        )


def test_a_signed_initial_field_is_allowed_without_clipping():
    scenario = Scenario.from_parameters({"field.initial": "x - 0.5", "field.clip_negative": False})
    initial = scenario.field.initial_phi()
    assert initial is not None
    assert initial[0, 0] == -0.5
    assert Scenario().field.initial_phi() is None  # the default: phi = 0, as before
