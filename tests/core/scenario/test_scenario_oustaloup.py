"""The Oustaloup keys (field.history, field.oustaloup_*, control.integral_method,
control.oustaloup_*): defaults, what they build, and bad values refused naming the key."""

from __future__ import annotations

from pathlib import Path

import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import OustaloupHistory, SOEHistory
from fodiff_core.scenario import Scenario, load_scenario
from fodiff_core.system import field_model, robot_params

ON = {"field.history": "oustaloup", "control.integral_method": "oustaloup"}


def test_the_defaults_keep_todays_methods() -> None:
    scenario = Scenario()
    assert (scenario.field.history, scenario.control.integral_method) == ("soe", "trapezoid")
    assert isinstance(field_model(scenario).history, SOEHistory)
    assert robot_params(scenario).spray.method == "trapezoid"


def test_the_keys_build_the_filters_they_name() -> None:
    scenario = Scenario.from_parameters(
        ON
        | {
            "field.oustaloup_band": [1e-4, 1e4],
            "field.oustaloup_order": 20,
            "control.oustaloup_band": [1e-2, 2e2],
            "control.oustaloup_order": 8,
        }
    )
    assert field_model(scenario).history == OustaloupHistory((1e-4, 1e4), 20)
    params = robot_params(scenario)
    for gains in (params.motion, params.spray):
        assert gains.method == "oustaloup"
        assert gains.history == OustaloupHistory((1e-2, 2e2), 8)


def test_quadratures_beside_an_oustaloup_field_keep_a_sum_of_exponentials() -> None:
    scenario = Scenario.from_parameters({"field.history": "oustaloup", "field.soe_tolerance": 1e-8})
    assert robot_params(scenario).motion.history == SOEHistory(tolerance=1e-8)


@pytest.mark.parametrize(
    ("given", "match"),
    [
        ({"field.history": "crone"}, r"field\.history = 'crone' is not one of .*'oustaloup'"),
        ({"control.integral_method": "tustin"}, r"control\.integral_method = 'tustin'"),
        ({"field.oustaloup_band": [1.0]}, r"field\.oustaloup_band = \(1\.0,\) is not a pair"),
        (
            {"field.oustaloup_band": [10.0, 1.0]},
            r"field\.oustaloup_band\[1\] = 1\.0 is outside the allowed range \(10\.0, inf\)",
        ),
        (
            {"field.oustaloup_band": [0.0, 1.0]},
            r"field\.oustaloup_band\[0\] = 0\.0 is outside the allowed range \(0\.0, inf\)",
        ),
        ({"field.oustaloup_order": 0}, r"field\.oustaloup_order = 0 .*\[1, 60\]"),
        ({"control.oustaloup_order": 61}, r"control\.oustaloup_order = 61 .*\[1, 60\]"),
        (
            {"control.oustaloup_band": [1.0, 0.5]},
            r"control\.oustaloup_band\[1\] = 0\.5 is outside the allowed range \(1\.0, inf\)",
        ),
        (
            {"control.integral_method": "oustaloup", "control.oustaloup_band": [1e-3, 1e3]},
            r"control\.oustaloup_band\[1\] = 1000\.0 is outside the allowed range "
            r"\(0\.001, 785\.39",
        ),
        (
            {"control.integral_method": "oustaloup", "spray.gamma": 1.0},
            r"spray\.gamma = 1\.0 with control\.integral_method = 'oustaloup'.*\(0\.0, 1\.0\)",
        ),
        (
            {"control.integral_method": "oustaloup", "motion.beta": 1.0},
            r"motion\.beta = 1\.0 with control\.integral_method = 'oustaloup'",
        ),
    ],
)
def test_a_bad_value_is_refused_naming_its_key(given: dict, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        Scenario.from_parameters(given)


def test_the_nyquist_limit_binds_only_the_filters_in_use() -> None:
    # w_high above pi/dt is refused only with control.integral_method: oustaloup (Tustin);
    # the field's filter, integrated exactly per mode, takes any band
    fine = Scenario.from_parameters(
        {"control.oustaloup_band": [1e-3, 1e3], "field.oustaloup_band": [1e-6, 1e6]}
        | {"field.history": "oustaloup"}
    )
    assert fine.control.oustaloup_band == (1e-3, 1e3)


def test_a_yaml_file_with_a_bad_band_fails_at_load_naming_the_key(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(
        "/**:\n  ros__parameters:\n    control:\n      integral_method: oustaloup\n"
        "      oustaloup_band: [0.001, 900.0]\n"
    )
    with pytest.raises(ParameterError, match=r"control\.oustaloup_band\[1\] = 900\.0"):
        load_scenario(path)
