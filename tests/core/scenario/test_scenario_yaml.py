"""Scenario YAML files: presets equal the files in fodiff_bringup/config; bad files fail."""

from pathlib import Path

import pytest
import yaml
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import PRESETS, export_presets, load_scenario, scenario_yaml

CONFIG = Path(__file__).resolve().parents[3] / "ros2_ws/src/fodiff_bringup/config"


def _write(tmp_path, text, name="scenario.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_yaml_file_is_exactly_the_generated_text(name):
    assert (CONFIG / f"{name}.yaml").read_text(encoding="utf-8") == scenario_yaml(PRESETS[name])


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_loads_by_name_and_from_its_file_equally(name):
    from_file = load_scenario(CONFIG / f"{name}.yaml")
    assert from_file == load_scenario(name) == PRESETS[name]
    assert from_file.run.name == name


def test_yaml_values_keep_their_ros_types():
    document = yaml.safe_load((CONFIG / "static.yaml").read_text(encoding="utf-8"))
    params = document["/**"]["ros__parameters"]
    assert type(params["field"]["soe_tolerance"]) is float
    assert type(params["source"]["amplitude"]) is float
    assert type(params["field"]["nx"]) is int
    assert all(type(value) is float for value in params["robots"]["initial_positions"])


def test_presets_differ_as_sections_5_2_and_5_3_say():
    static, moving = PRESETS["static"], PRESETS["moving"]
    assert (moving.source.kind, moving.motion.hp, moving.spray.hir, moving.spray.gamma) == (
        "moving",
        9.0,
        10.0,
        0.5,
    )
    assert (static.source.kind, static.motion.hp, static.spray.hir, static.spray.gamma) == (
        "static",
        6.0,
        15.0,
        0.7,
    )
    assert not PRESETS["static_uncontrolled"].control.enabled
    assert not PRESETS["moving_uncontrolled"].control.enabled
    assert PRESETS["moving_uncontrolled"].source.kind == "moving"


def test_node_named_top_key_and_nested_or_dotted_keys_are_accepted(tmp_path):
    text = (
        "fodiff_field:\n  ros__parameters:\n    field:\n      alpha: 0.5\n"
        "      boundary:\n        top:\n          kind: dirichlet\n    spray.hir: 2.0\n"
    )
    scenario = load_scenario(_write(tmp_path, text))
    assert scenario.field.alpha == 0.5
    assert scenario.field.boundary.top.kind == "dirichlet"
    assert scenario.spray.hir == 2.0


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("    field:\n      alpha: 0.7\n      beta: 0.5\n", r"unknown parameter 'field\.beta'"),
        ("    field:\n      alpha: high\n", r"field\.alpha = 'high' has type str"),
        ("    source:\n      amplitude: 20\n", r"source\.amplitude = 20 has type int"),
        ("    field:\n      alpha: 1.5\n", r"field\.alpha = 1\.5 is outside the allowed range"),
        (
            "    robots:\n      initial_positions: [0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, -0.4]\n",
            r"robots\.initial_positions\[7\] = -0\.4 is outside",
        ),
    ],
)
def test_bad_yaml_fails_naming_the_dotted_key(tmp_path, body, message):
    path = _write(tmp_path, "/**:\n  ros__parameters:\n" + body)
    with pytest.raises(ParameterError, match=message):
        load_scenario(path)


def test_file_without_ros_parameters_is_rejected(tmp_path):
    with pytest.raises(ParameterError, match="must hold exactly 'ros__parameters'"):
        load_scenario(_write(tmp_path, "/**:\n  field:\n    alpha: 0.7\n"))
    with pytest.raises(ParameterError, match="one top-level key"):
        load_scenario(_write(tmp_path, "a: {ros__parameters: {}}\nb: {ros__parameters: {}}\n"))


def test_unknown_preset_name_is_a_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_scenario(str(tmp_path / "nope"))


def test_export_refuses_to_overwrite_and_writes_loadable_files(tmp_path):
    paths = export_presets(tmp_path)
    assert sorted(path.name for path in paths) == sorted(f"{name}.yaml" for name in PRESETS)
    assert all(load_scenario(path) == PRESETS[path.stem] for path in paths)
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        export_presets(tmp_path)
    assert export_presets(tmp_path, overwrite=True) == paths
