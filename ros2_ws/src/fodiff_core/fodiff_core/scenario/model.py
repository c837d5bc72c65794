"""The typed scenario: field model, source, control settings, gains, coverage, robots, run.

Every field's default is the paper's static scenario (section 5.2); the free choices the
paper leaves open carry the defaults of docs/architecture.md ("The paper's free choices").
``Scenario.from_parameters`` reads the flat, dotted mapping ROS 2 produces from a
``ros__parameters`` YAML file.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError
from fodiff_core.pde.grid import Grid
from fodiff_core.pde.initial import initial_field, is_file
from fodiff_core.scenario.laws import MOTION_KIND, SPRAY_KIND, check_law, parse_law_params
from fodiff_core.scenario.oustaloup import check_oustaloup, oustaloup_band, oustaloup_order
from fodiff_core.scenario.params import (
    SECTION,
    ParamSpec,
    ParamValue,
    rebuild,
    setting,
    validate_section,
    walk,
)
from fodiff_core.scenario.paths import check_paths
from fodiff_core.scenario.sources import extra_source_items


@dataclass(frozen=True)
class WallSettings:
    """One wall of the square: Neumann/Robin dphi/dn = p1 + p2 phi, or Dirichlet phi = value."""

    kind: str = setting(
        "neumann", "str", "wall condition (section 5.1)", choices=("neumann", "dirichlet")
    )
    p1: float = setting(0.0, "float", "Neumann/Robin constant P1, concentration per length")
    p2: float = setting(0.0, "float", "Robin coefficient P2, 1 per length")
    value: float = setting(0.0, "float", "Dirichlet value, concentration (amount per area)")

    def __post_init__(self) -> None:
        validate_section(self, "wall")


@dataclass(frozen=True)
class BoundarySettings:
    """The four walls; the paper uses zero flux everywhere (section 5.2)."""

    left: WallSettings = dataclasses.field(default_factory=WallSettings, metadata=SECTION)
    right: WallSettings = dataclasses.field(default_factory=WallSettings, metadata=SECTION)
    bottom: WallSettings = dataclasses.field(default_factory=WallSettings, metadata=SECTION)
    top: WallSettings = dataclasses.field(default_factory=WallSettings, metadata=SECTION)


@dataclass(frozen=True)
class FieldSettings:
    """The tempered anomalous diffusion model, eq. (10), and its discretisation."""

    alpha: float = setting(
        0.7,
        "float",
        "order of the tempered Caputo derivative (eq. 10), 1",
        low=0.0,
        high=1.0,
        low_open=True,
        high_open=True,
    )
    lam: float = setting(1.0, "float", "tempering parameter lambda (eq. 10), 1/s", low=0.0)
    k: float = setting(
        0.01, "float", "diffusion coefficient (eq. 10), length^2/s^alpha", low=0.0, low_open=True
    )
    dt: float = setting(0.004, "float", "time step, s", low=0.0, high=1.0, low_open=True)
    nx: int = setting(
        30, "int", "grid subdivisions along x (sensors: nx-1 per row)", low=2, high=1000
    )
    ny: int = setting(
        30, "int", "grid subdivisions along y (sensors: ny-1 per column)", low=2, high=1000
    )
    boundary: BoundarySettings = dataclasses.field(
        default_factory=BoundarySettings, metadata=SECTION
    )
    # SOE by default: O(1) per step instead of O(n); at the default tolerance the paper's
    # runs agree with the exact history to about 1e-12 relative (tests/core/driver).
    history: str = setting(
        "soe",
        "str",
        "tempered derivative: L1 with full history or sum of exponentials, or Oustaloup's "
        "filter (section 5.1)",
        choices=("exact", "soe", "oustaloup"),
    )
    soe_tolerance: float = setting(
        1e-9,
        "float",
        "relative kernel error of the SOE history, 1",
        low=1e-14,
        high=0.1,
    )
    oustaloup_band: tuple[float, ...] = oustaloup_band((1e-3, 1e3), "field's", "field.history")
    oustaloup_order: int = oustaloup_order("field's")
    spray_shape: str = setting(
        "gaussian",
        "str",
        "spray footprint g of eq. (10), unit integral",
        choices=("gaussian", "delta", "disc"),
    )
    spray_sigma: float = setting(
        0.05,
        "float",
        "standard deviation of the gaussian footprint, length",
        low=0.0,
        high=1.0,
        low_open=True,
    )
    spray_radius: float = setting(
        0.05, "float", "radius of the disc footprint, length", low=0.0, high=1.0, low_open=True
    )
    clip_negative: bool = setting(
        True, "bool", "clip phi at 0 after each step (the clipped amount is reported as wasted)"
    )
    initial: str = setting(
        "",
        "str",
        "phi at t = 0, concentration: empty = 0; an expression of x and y (numbers, "
        "+ - * / **, pi, e, abs, arctan, cos, cosh, exp, log, sin, sinh, sqrt, tan, tanh), "
        "e.g. '2.0*exp(-((x-0.5)**2+(y-0.5)**2)/0.01)'; or a .npy file of shape "
        "(ny+1, nx+1), a relative path from the working directory",
    )

    def __post_init__(self) -> None:
        validate_section(self, "field")
        if is_file(self.initial):  # every node then reads the same file, wherever it runs
            object.__setattr__(self, "initial", os.path.abspath(self.initial.strip()))
        self.initial_phi()  # refuse a bad initial field at start

    def initial_phi(self) -> npt.NDArray[np.float64] | None:
        """phi at t = 0 on the grid's nodes (``field.initial``), None for the default 0.

        Raises:
            ParameterError: naming ``field.initial`` (``pde.initial.initial_field``).
        """
        if not self.initial.strip():
            return None
        grid = Grid(self.nx, self.ny)
        return initial_field(
            self.initial, grid, key="field.initial", nonnegative=self.clip_negative
        )


@dataclass(frozen=True)
class SourceSettings:
    """The pollution source s(t) = amplitude e^{-rate t} (eqs. 29-30)."""

    kind: str = setting(
        "static",
        "str",
        "point source at (x, y), on the circle of eq. (29), or none",
        choices=("static", "moving", "none"),
    )
    amplitude: float = setting(20.0, "float", "source strength at t = 0, amount/s", low=0.0)
    rate: float = setting(1.0, "float", "decay rate of the strength, 1/s", low=0.0)
    x: float = setting(0.8, "float", "static source x, length", low=0.0, high=1.0)
    y: float = setting(0.2, "float", "static source y, length", low=0.0, high=1.0)
    cx: float = setting(
        0.5, "float", "moving source: circle centre x (eq. 29), length", low=0.0, high=1.0
    )
    cy: float = setting(
        0.2, "float", "moving source: circle centre y (eq. 29), length", low=0.0, high=1.0
    )
    radius: float = setting(
        0.3, "float", "moving source: circle radius (eq. 29), length", low=0.0, high=1.0
    )
    period: float = setting(
        50.0, "float", "moving source: period of one turn (eq. 29), s", low=0.0, low_open=True
    )
    extra: str = setting(
        "",
        "str",
        "more point sources, besides source.kind's: a YAML list of maps with the keys kind "
        "(static or moving), amplitude, rate, x, y, cx, cy, radius, period (left out: the "
        "defaults above), e.g. '[{kind: static, x: 0.2, y: 0.7, amplitude: 10.0}]'",
    )

    def __post_init__(self) -> None:
        validate_section(self, "source")
        if self.extra.strip():  # the list is validated here, at start
            extra_source_items(self.extra, _DEFAULT_SOURCE)

    def sources(self) -> tuple[tuple[str, SourceSettings], ...]:
        """Every point source as (the key naming it in errors, its settings): ``source``
        unless ``kind`` is ``none``, then ``source.extra[0]``, ``source.extra[1]``, ..."""
        single = () if self.kind == "none" else (("source", dataclasses.replace(self, extra="")),)
        extra = extra_source_items(self.extra, _DEFAULT_SOURCE)
        return single + tuple(
            (f"source.extra[{number}]", dataclasses.replace(_DEFAULT_SOURCE, **changes))
            for number, changes in enumerate(extra)
        )


_DEFAULT_SOURCE = SourceSettings()


@dataclass(frozen=True)
class ControlSettings:
    """When control runs and in which unit the controllers see the concentration."""

    enabled: bool = setting(True, "bool", "move and spray the robots (false: uncontrolled run)")
    t_on: float = setting(1.0, "float", "time control starts (section 5.2), s", low=0.0)
    cvt_period: float = setting(
        0.2, "float", "period of the centroid (Lloyd) refresh, s", low=0.0, low_open=True
    )
    unit: str = setting(
        "nodal",
        "str",
        "controller input: nodal amount h^2 phi or density phi",
        choices=("nodal", "density"),
    )
    integral_method: str = setting(
        "trapezoid",
        "str",
        "RL integrals of eqs. (20), (26): product trapezoid, Grunwald-Letnikov or Oustaloup's "
        "filter (section 5.1)",
        choices=("trapezoid", "grunwald", "oustaloup"),
    )
    oustaloup_band: tuple[float, ...] = oustaloup_band(
        (1e-3, 5e2), "controllers'", "control.integral_method", " < pi/field.dt"
    )
    oustaloup_order: int = oustaloup_order("controllers'")

    def __post_init__(self) -> None:
        validate_section(self, "control")


@dataclass(frozen=True)
class MotionSettings:
    """Robot dynamics and the FOPI motion law, eqs. (17)-(21), (23); robots stay in the square."""

    order: str = setting(
        "second",
        "str",
        "robot dynamics: second order l'' = u (eq. 17) or first order l' = u",
        choices=("second", "first"),
    )
    hv: float = setting(1.0, "float", "viscous coefficient h_v (eq. 18), 1/s", low=0.0)
    hp: float = setting(6.0, "float", "proportional gain h_p (eq. 20), 1/s^2", low=0.0)
    hi: float = setting(1.0, "float", "integral gain h_i (eq. 20), 1/s^(2+beta)", low=0.0)
    beta: float = setting(
        0.9, "float", "order of the motion integral (eq. 20), 1", low=0.0, high=1.0, low_open=True
    )
    form: str = setting(
        "plain",
        "str",
        "motion law: plain (eq. 20) or scaled by the cell mass (eq. 23)",
        choices=("plain", "mass"),
    )
    max_speed: float = setting(
        0.0, "float", "speed limit h_vel (eq. 15), length/s; 0 = unlimited", low=0.0
    )
    max_accel: float = setting(
        0.0, "float", "acceleration limit h_acc (eq. 15), length/s^2; 0 = unlimited", low=0.0
    )
    path: str = setting(
        "cvt",
        "str",
        "motion: closed-loop towards the cell centroid (eq. 20), or open-loop along "
        "motion.waypoints, a circle (eq. 29, motion.circle_*) or a line (motion.line_*)",
        choices=("cvt", "waypoints", "circle", "line"),
    )
    waypoints: str = setting(
        "",
        "str",
        "open-loop path: rows 't, x0, y0, x1, y1, ...' (one point per robot) separated by ';', "
        "times increasing from > 0 s, linear between, from robots.initial_positions at t = 0",
    )
    circle_cx: float = setting(
        0.5, "float", "circle path: centre x (eq. 29), length", low=0.0, high=1.0
    )
    circle_cy: float = setting(
        0.2, "float", "circle path: centre y (eq. 29), length", low=0.0, high=1.0
    )
    circle_radius: float = setting(
        0.3,
        "float",
        "circle path: radius (eq. 29), length; robot i starts at the angle 2 pi i / robots.count",
        low=0.0,
        high=1.0,
    )
    circle_period: float = setting(
        50.0,
        "float",
        "circle path: period of one counter-clockwise turn (eq. 29), s",
        low=0.0,
        low_open=True,
    )
    line_vx: float = setting(
        0.0, "float", "line path: velocity x from robots.initial_positions, length/s"
    )
    line_vy: float = setting(
        0.0, "float", "line path: velocity y from robots.initial_positions, length/s"
    )
    law: str = setting(
        "fopi",
        "str",
        "motion law: fopi (eq. 20), pi (beta = 1), p (h_i = 0), or a class "
        "'module.path:ClassName' importable from PYTHONPATH (docs/core_api.md)",
    )
    law_params: str = setting(
        "", "str", "the motion law class's own parameters, 'name=number, ...'; built-ins: none"
    )

    def __post_init__(self) -> None:
        validate_section(self, "motion")
        check_law(MOTION_KIND, self.law, parse_law_params(MOTION_KIND.params_key, self.law_params))


@dataclass(frozen=True)
class SpraySettings:
    """The FOPI spray law, eq. (26)."""

    hpr: float = setting(10.0, "float", "proportional spray gain h_pr (eq. 26), 1/s", low=0.0)
    hir: float = setting(15.0, "float", "integral spray gain h_ir (eq. 26), 1/s^(1+gamma)", low=0.0)
    gamma: float = setting(
        0.7, "float", "order of the spray integral (eq. 26), 1", low=0.0, high=1.0, low_open=True
    )
    capacity: float = setting(
        0.0, "float", "neutraliser each robot carries, amount; 0 = unlimited", low=0.0
    )
    law: str = setting(
        "fopi",
        "str",
        "spray law: fopi (eq. 26), pi (gamma = 1), p (h_ir = 0), or a class "
        "'module.path:ClassName' importable from PYTHONPATH (docs/core_api.md)",
    )
    law_params: str = setting(
        "", "str", "the spray law class's own parameters, 'name=number, ...'; built-ins: none"
    )

    def __post_init__(self) -> None:
        validate_section(self, "spray")
        check_law(SPRAY_KIND, self.law, parse_law_params(SPRAY_KIND.params_key, self.law_params))


@dataclass(frozen=True)
class CoverageSettings:
    """The Voronoi partition and the sensing disc of section 4.5."""

    sensing_radius: float = setting(
        0.25,
        "float",
        "sensing radius r_i of the spray law's mean (section 4.5), length",
        low=0.0,
        high=2.0,
        low_open=True,
    )

    def __post_init__(self) -> None:
        validate_section(self, "coverage")


@dataclass(frozen=True)
class SensingSettings:
    """The static sensor network: a regular subset of the PDE grid's interior nodes."""

    network_x: int = setting(
        0,
        "int",
        "sensors per row of the network; network_x + 1 must divide field.nx; 0 = every "
        "interior node (field.nx - 1)",
        low=0,
        high=999,
    )
    network_y: int = setting(
        0,
        "int",
        "sensors per column of the network; network_y + 1 must divide field.ny; 0 = every "
        "interior node (field.ny - 1)",
        low=0,
        high=999,
    )
    noise_std: float = setting(
        0.0,
        "float",
        "standard deviation of the Gaussian noise on every sensor reading, concentration "
        "(amount per area); 0 = exact readings",
        low=0.0,
    )
    noise_seed: int = setting(
        0, "int", "seed of the sensor noise (with the step number)", low=0, high=2**31 - 1
    )
    onboard: str = setting(
        "off",
        "str",
        "spray law's reading: off (network mean, section 4.5), the robot's own, of the PDE "
        "grid's nodes whatever the network: at its position (point, bilinear) or their mean "
        "over a disc footprint",
        choices=("off", "point", "footprint"),
    )
    onboard_radius: float = setting(
        0.05,
        "float",
        "radius of the onboard footprint, length (no node inside: the point reading)",
        low=0.0,
        high=1.0,
        low_open=True,
    )

    def __post_init__(self) -> None:
        validate_section(self, "sensing")

    def counts(self, nx: int, ny: int) -> tuple[int, int]:
        """Sensors per row and per column over a grid of ``nx`` x ``ny`` subdivisions.

        Raises:
            ParameterError: a network finer than the grid, or one whose sensors do not all
                fall on grid nodes (``network_x + 1`` must divide ``nx``, likewise y).
        """
        return (
            _network_count("sensing.network_x", self.network_x, "field.nx", nx),
            _network_count("sensing.network_y", self.network_y, "field.ny", ny),
        )


def _network_count(key: str, count: int, grid_key: str, subdivisions: int) -> int:
    """Return ``count`` (0: ``subdivisions - 1``) if its sensors fall on interior grid nodes."""
    if count == 0:
        return subdivisions - 1
    allowed = [n - 1 for n in range(2, subdivisions + 1) if subdivisions % n == 0]
    if count > subdivisions - 1:
        raise ParameterError(
            f"{key} = {count} is finer than the grid: {grid_key} = {subdivisions} has "
            f"{subdivisions - 1} interior nodes per line; allowed {allowed} or 0"
        )
    if subdivisions % (count + 1) != 0:
        raise ParameterError(
            f"{key} = {count} puts sensors between the grid nodes: {key} + 1 must divide "
            f"{grid_key} = {subdivisions}; allowed {allowed} or 0"
        )
    return count


@dataclass(frozen=True)
class RobotSettings:
    """The robots and where they start (section 5.2)."""

    count: int = setting(4, "int", "number of robots m", low=1, high=64)
    initial_positions: tuple[float, ...] = setting(
        (0.33, 0.33, 0.33, 0.66, 0.66, 0.33, 0.66, 0.66),
        "float_list",
        "initial positions x0, y0, x1, y1, ... inside the unit square, length",
        low=0.0,
        high=1.0,
    )

    def __post_init__(self) -> None:
        validate_section(self, "robots")
        values = self.initial_positions
        if len(values) != 2 * self.count:
            raise ParameterError(
                f"robots.initial_positions has {len(values)} numbers; robots.count = "
                f"{self.count} needs {2 * self.count} (x0, y0, x1, y1, ...)"
            )
        pairs = self.positions()
        if len(set(pairs)) != len(pairs):
            raise ParameterError(
                f"robots.initial_positions = {list(values)!r} puts two robots at the same point"
            )

    def positions(self) -> tuple[tuple[float, float], ...]:
        """Return the initial positions as (x, y) pairs, robot 0 first."""
        values = self.initial_positions
        return tuple((values[2 * i], values[2 * i + 1]) for i in range(self.count))


@dataclass(frozen=True)
class RunSettings:
    """How long to run and what to call the run."""

    name: str = setting("static", "str", "scenario name written to results")
    duration: float = setting(
        6.0, "float", "simulated time T (section 5.2), s", low=0.0, low_open=True
    )

    def __post_init__(self) -> None:
        validate_section(self, "run")


def steps_in(name: str, seconds: float, dt: float) -> int:
    """Return ``seconds / dt`` as an int, or raise ParameterError if it is not a whole number.

    Integer step counts keep every node and the headless driver on the same steps (no float
    modulo). ``name`` is the parameter reported in the error.
    """
    count = round(seconds / dt)
    if not math.isclose(count * dt, seconds, rel_tol=1e-9, abs_tol=1e-12):
        raise ParameterError(
            f"{name} = {seconds!r} is not a whole number of time steps field.dt = {dt!r}"
        )
    return int(count)


@dataclass(frozen=True)
class Scenario:
    """Everything a run needs, validated on construction. ``Scenario()`` is the static case."""

    field: FieldSettings = dataclasses.field(default_factory=FieldSettings, metadata=SECTION)
    source: SourceSettings = dataclasses.field(default_factory=SourceSettings, metadata=SECTION)
    control: ControlSettings = dataclasses.field(default_factory=ControlSettings, metadata=SECTION)
    motion: MotionSettings = dataclasses.field(default_factory=MotionSettings, metadata=SECTION)
    spray: SpraySettings = dataclasses.field(default_factory=SpraySettings, metadata=SECTION)
    coverage: CoverageSettings = dataclasses.field(
        default_factory=CoverageSettings, metadata=SECTION
    )
    sensing: SensingSettings = dataclasses.field(default_factory=SensingSettings, metadata=SECTION)
    robots: RobotSettings = dataclasses.field(default_factory=RobotSettings, metadata=SECTION)
    run: RunSettings = dataclasses.field(default_factory=RunSettings, metadata=SECTION)

    def __post_init__(self) -> None:
        dt = self.field.dt
        steps_in("control.t_on", self.control.t_on, dt)
        steps_in("run.duration", self.run.duration, dt)
        if steps_in("control.cvt_period", self.control.cvt_period, dt) < 1:
            raise ParameterError(
                f"control.cvt_period = {self.control.cvt_period!r} is shorter than field.dt"
            )
        check_paths(self)
        check_oustaloup(self)
        self.sensing.counts(self.field.nx, self.field.ny)

    @property
    def n_steps(self) -> int:
        """Steps in ``run.duration``."""
        return steps_in("run.duration", self.run.duration, self.field.dt)

    @property
    def control_start_step(self) -> int:
        """First step of control, ``t_on / dt``."""
        return steps_in("control.t_on", self.control.t_on, self.field.dt)

    @property
    def cvt_steps(self) -> int:
        """Steps between centroid refreshes, ``cvt_period / dt``."""
        return steps_in("control.cvt_period", self.control.cvt_period, self.field.dt)

    def is_coverage_step(self, step: int) -> bool:
        """Return True if centroids are refreshed at ``step``: control on, k >= k_on, k % n = 0."""
        return (
            self.control.enabled and step >= self.control_start_step and step % self.cvt_steps == 0
        )

    def to_parameters(self) -> dict[str, ParamValue]:
        """Return the flat mapping of dotted names to values (the inverse of from_parameters)."""
        return {spec.name: value for spec, value in walk(self)}

    @classmethod
    def from_parameters(cls, flat: Mapping[str, Any]) -> Scenario:
        """Build a scenario from dotted names; missing names keep the static scenario's values.

        Raises:
            ParameterError: unknown key, wrong type (as ROS 2 types it) or value out of range;
                the message names the dotted key, the value and what is allowed.
        """
        specs = {spec.name: spec for spec in parameter_specs()}
        nested: dict[str, Any] = {}
        for name in sorted(flat):
            if name not in specs:
                close = difflib.get_close_matches(name, specs, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise ParameterError(f"unknown parameter {name!r}{hint}")
            value = specs[name].check(flat[name])
            *path, leaf = name.split(".")
            node = nested
            for part in path:
                node = node.setdefault(part, {})
            node[leaf] = value
        result: Scenario = rebuild(cls(), nested)
        return result


def parameter_specs() -> tuple[ParamSpec, ...]:
    """Return the spec of every scenario parameter, in declaration order."""
    return tuple(spec for spec, _ in walk(Scenario()))
