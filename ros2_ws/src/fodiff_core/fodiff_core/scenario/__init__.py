"""Scenarios: the typed description of a run, its parameter table, presets and YAML files."""

from fodiff_core.scenario.model import (
    BoundarySettings,
    ControlSettings,
    CoverageSettings,
    FieldSettings,
    MotionSettings,
    RobotSettings,
    RunSettings,
    Scenario,
    SensingSettings,
    SourceSettings,
    SpraySettings,
    WallSettings,
    parameter_specs,
    steps_in,
)
from fodiff_core.scenario.params import ParamSpec, ParamType, ParamValue
from fodiff_core.scenario.paths import PATHS, check_paths, robot_path, waypoint_rows
from fodiff_core.scenario.presets import PRESETS, preset, swarm, with_run_options
from fodiff_core.scenario.yaml_io import (
    export_presets,
    flat_parameters,
    load_scenario,
    scenario_yaml,
)

__all__ = [
    "PATHS",
    "PRESETS",
    "BoundarySettings",
    "ControlSettings",
    "CoverageSettings",
    "FieldSettings",
    "MotionSettings",
    "ParamSpec",
    "ParamType",
    "ParamValue",
    "RobotSettings",
    "RunSettings",
    "Scenario",
    "SensingSettings",
    "SourceSettings",
    "SpraySettings",
    "WallSettings",
    "check_paths",
    "export_presets",
    "flat_parameters",
    "load_scenario",
    "parameter_specs",
    "preset",
    "robot_path",
    "scenario_yaml",
    "steps_in",
    "swarm",
    "waypoint_rows",
    "with_run_options",
]
