"""Scenario parameters and YAML files, fuzzed: each is a scenario of in-range finite values,
or a ParameterError with a message; never another exception, never a hang."""

import math
import tempfile
from pathlib import Path

import pytest
import yaml
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import Scenario, load_scenario
from fodiff_core.scenario.model import parameter_specs
from hypothesis import given, settings
from hypothesis import strategies as st

SPECS = {spec.name: spec for spec in parameter_specs()}
FUZZ = settings(max_examples=300, deadline=2000)

values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.booleans(),
    st.text(max_size=12),
    st.none(),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=10),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)
names = st.sampled_from(sorted(SPECS)) | st.text(min_size=1, max_size=20)


def scenario_or_error(make):
    """``make()``, or the message of the ParameterError it raised (any other one fails)."""
    try:
        return make()
    except ParameterError as err:
        return str(err)


def assert_sound(scenario: Scenario) -> None:
    for name, value in scenario.to_parameters().items():
        numbers = value if isinstance(value, tuple) else (value,)
        for number in numbers:
            if isinstance(number, float):
                assert math.isfinite(number), name
        assert SPECS[name].check(value) == value, name  # within its range


@FUZZ
@given(flat=st.dictionaries(names, values, max_size=4))
def test_fuzzed_parameters_give_a_sound_scenario_or_a_parameter_error(flat):
    scenario = scenario_or_error(lambda: Scenario.from_parameters(flat))
    if isinstance(scenario, str):
        assert scenario  # a message
        return
    assert_sound(scenario)
    for name, value in flat.items():
        assert scenario.to_parameters()[name] == SPECS[name].check(value)


def nested(flat):
    """The ros__parameters document of a flat mapping (as a node's parameter file)."""
    tree = {}
    for name, value in flat.items():
        *path, leaf = name.split(".")
        node = tree
        for part in path:
            node = node.setdefault(part, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node[leaf] = value
    return {"/**": {"ros__parameters": tree}}


documents = st.one_of(
    st.text(max_size=200),
    st.dictionaries(st.sampled_from(sorted(SPECS)), values, max_size=4).map(
        lambda flat: yaml.safe_dump(nested(flat))
    ),
    st.sampled_from(["{", "- a\n- b", "/**: 3", "/**:\n  ros__parameters: [1]", "\x00\xff"]),
)


@FUZZ
@given(text=documents | st.binary(max_size=100))
def test_fuzzed_yaml_files_give_a_sound_scenario_or_a_parameter_error(text):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scenario.yaml"
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text, encoding="utf-8")
        scenario = scenario_or_error(lambda: load_scenario(path))
    if isinstance(scenario, str):
        assert scenario  # a message
        return
    assert_sound(scenario)


def test_a_folder_is_no_parameter_file(tmp_path):
    with pytest.raises(ParameterError, match="is a folder, not a parameter file"):
        load_scenario(tmp_path)
