"""What ``report`` reads: bags and summary JSON files, as time series with a label.

A bag recorded by fodiff stores its scenario as custom data (``fodiff.scenario``, a parameter
file); older bags are read with a scenario given by the caller, cut to the bag's last step. A
summary JSON file (``run_system --summary-json``) holds samples every 0.2 s.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml
from fodiff_core.driver import RunResult, paper_table
from fodiff_core.errors import FodiffError
from fodiff_core.scenario import Scenario, load_scenario
from fodiff_core.scenario.yaml_io import flat_parameters
from fodiff_ros.events import RunEventData
from fodiff_ros.graph import COVERAGE_STATE_TOPIC, FIELD_STATE_TOPIC

from fodiff_bringup.bag import messages, read_run, run_events
from fodiff_bringup.bag_recovery import finished
from fodiff_bringup.recorder import SCENARIO_KEY

FloatArray = npt.NDArray[np.float64]


class ReportError(FodiffError):
    """An input cannot be read or the report cannot be written."""


@dataclass(frozen=True)
class FinalState:
    """The last FieldState and CoverageState of a bag (for the coverage figure)."""

    t: float
    x: FloatArray  # (nx-1,) sensor x
    y: FloatArray  # (ny-1,) sensor y
    concentration: FloatArray  # (ny-1, nx-1) phi, row j = y index
    polygons: tuple[FloatArray, ...]  # one (k, 2) cell per live robot
    centroids: FloatArray  # (m, 2)
    robot_ids: tuple[int, ...]


@dataclass(frozen=True)
class Series:
    """One input of the report: its label, scenario, metrics over time and table rows."""

    label: str
    source: Path
    scenario_name: str
    control: bool
    t: FloatArray
    amount: FloatArray
    l2_norm_nodal: FloatArray
    table: tuple[tuple[float, float, float], ...]  # (t, amount, l2_norm_nodal) at t = 1..T s
    result: RunResult | None = None  # bags only
    final: FinalState | None = None  # bags only
    events: tuple[RunEventData, ...] = ()  # bags only: robots lost and rejoined, refusals


def default_label(scenario_name: str, control: bool) -> str:
    """``static``, ``static_uncontrolled``, or ``static (no control)`` for a renamed run."""
    if control or "uncontrolled" in scenario_name:
        return scenario_name
    return f"{scenario_name} (no control)"


def stored_scenario(path: Path) -> Scenario | None:
    """The scenario a fodiff recorder stored in the bag, or None for an older or cut bag."""
    if not finished(path):
        return None  # cut short by a crash: the metadata was never written
    try:
        metadata = yaml.safe_load((path / "metadata.yaml").read_text(encoding="utf-8"))
        custom = metadata["rosbag2_bagfile_information"].get("custom_data") or {}
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError) as err:
        raise ReportError(f"{path}: unreadable bag metadata ({err})") from err
    text = custom.get(SCENARIO_KEY)
    if not isinstance(text, str):
        return None
    return Scenario.from_parameters(flat_parameters(yaml.safe_load(text), f"{path} custom data"))


def _last_field_step(path: Path) -> int:
    last = -1
    for topic, _, message in messages(path):
        if topic == FIELD_STATE_TOPIC:
            last = max(last, int(message.step))
    if last <= 0:
        raise ReportError(f"{path}: the bag holds no FieldState past step 0")
    return last


def bag_scenario(path: Path, fallback: str) -> Scenario:
    """The bag's stored scenario, else ``fallback`` (preset or file) cut to the bag's length."""
    scenario = stored_scenario(path)
    if scenario is not None:
        return scenario
    guess = load_scenario(fallback)
    duration = _last_field_step(path) * guess.field.dt
    print(
        f"report: {path} stores no scenario; reading it as {fallback!r} for {duration:g} s "
        "(pass --scenario to choose another)",
        file=sys.stderr,
    )
    return dataclasses.replace(guess, run=dataclasses.replace(guess.run, duration=duration))


def final_state(path: Path) -> FinalState:
    """The last FieldState and CoverageState recorded in the bag."""
    field: Any = None
    coverage: Any = None
    for topic, _, message in messages(path):
        if topic == FIELD_STATE_TOPIC:
            field = message
        elif topic == COVERAGE_STATE_TOPIC:
            coverage = message
    if field is None or coverage is None:
        raise ReportError(f"{path}: the bag has no FieldState or no CoverageState")
    nx, ny = int(field.nx), int(field.ny)
    x = field.x_min + np.arange(1, nx) * (field.x_max - field.x_min) / nx
    y = field.y_min + np.arange(1, ny) * (field.y_max - field.y_min) / ny
    phi = np.frombuffer(field.concentration, dtype=np.float64).reshape(ny - 1, nx - 1)
    return FinalState(
        t=field.header.stamp.sec + field.header.stamp.nanosec * 1e-9,
        x=x,
        y=y,
        concentration=phi.copy(),
        polygons=tuple(
            np.frombuffer(cell.polygon, dtype=np.float64).reshape(-1, 2)
            for cell in coverage.cells
        ),
        centroids=np.array(
            [(cell.centroid.x, cell.centroid.y) for cell in coverage.cells], dtype=np.float64
        ).reshape(-1, 2),
        robot_ids=tuple(int(cell.robot_id) for cell in coverage.cells),
    )


def load_bag(path: Path, fallback_scenario: str = "static") -> Series:
    """A bag as a report input (its whole RunResult and its final state)."""
    scenario = bag_scenario(path, fallback_scenario)
    result = read_run(path, scenario)
    return Series(
        label=default_label(scenario.run.name, scenario.control.enabled),
        source=path,
        scenario_name=scenario.run.name,
        control=scenario.control.enabled,
        t=result.t,
        amount=result.amount,
        l2_norm_nodal=result.l2_norm_nodal,
        table=tuple((row.t, row.amount, row.l2_norm_nodal) for row in paper_table(result)),
        result=result,
        final=final_state(path),
        events=tuple(run_events(path, scenario.robots.count)),
    )


def _whole_second(t: float) -> bool:
    """True at t = 1, 2, ... s (the rows of the paper's tables)."""
    return t >= 1.0 - 1e-9 and math.isclose(t, round(t), abs_tol=1e-9)


def load_json(path: Path) -> Series:
    """A summary JSON file (``RunResult.to_json``) as a report input."""
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
        samples = document["samples"]
        t = np.array([float(sample["t"]) for sample in samples])
        amount = np.array([float(sample["amount"]) for sample in samples])
        norm = np.array([float(sample["l2_norm_nodal"]) for sample in samples])
        name, control = str(document["scenario"]), bool(document["control"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ReportError(f"{path}: not a fodiff summary JSON file ({err})") from err
    whole = [k for k, value in enumerate(t) if _whole_second(value)]
    return Series(
        label=default_label(name, control),
        source=path,
        scenario_name=name,
        control=control,
        t=t,
        amount=amount,
        l2_norm_nodal=norm,
        table=tuple((float(t[k]), float(amount[k]), float(norm[k])) for k in whole),
    )


def load_input(path: Path, fallback_scenario: str = "static") -> Series:
    """A bag folder or a summary JSON file as a report input.

    Raises:
        ReportError: ``path`` is neither, or cannot be read.
    """
    if path.is_dir():
        if not (path / "metadata.yaml").is_file() and not any(path.glob("*.mcap")):
            raise ReportError(f"{path}: a folder but not a bag (no metadata.yaml, no .mcap)")
        return load_bag(path, fallback_scenario)
    if path.suffix == ".json" and path.is_file():
        return load_json(path)
    raise ReportError(f"{path}: expected a bag folder or a summary .json file")
