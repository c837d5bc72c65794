"""Build the core objects (field model, sources, robot parameters) a scenario describes.

Choices go through registries keyed by the scenario's strings, not through if-chains.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from types import MappingProxyType

from fodiff_core.control import Dynamics, MotionGains, RobotParams, SprayGains
from fodiff_core.errors import ParameterError
from fodiff_core.fractional import ExactHistory, HistoryMode, OustaloupHistory, SOEHistory
from fodiff_core.pde import (
    Boundary,
    CircularPath,
    ExponentialStrength,
    FieldModel,
    Grid,
    PointSource,
    SprayShape,
    StaticPath,
    Wall,
)
from fodiff_core.scenario import (
    MOTION_KIND,
    SPRAY_KIND,
    FieldSettings,
    Scenario,
    SourceSettings,
    WallSettings,
    parse_law_params,
)

HISTORIES: Mapping[str, Callable[[FieldSettings], HistoryMode]] = MappingProxyType(
    {
        "exact": lambda settings: ExactHistory(),
        "soe": lambda settings: SOEHistory(tolerance=settings.soe_tolerance),
        "oustaloup": lambda settings: OustaloupHistory(
            band=(settings.oustaloup_band[0], settings.oustaloup_band[1]),
            order=settings.oustaloup_order,
        ),
    }
)


def integral_history(scenario: Scenario) -> HistoryMode:
    """The history of the FOPI integrals: the field's, unless either uses Oustaloup's filter.

    ``control.integral_method: oustaloup`` gives the filter of ``control.oustaloup_band``
    and ``control.oustaloup_order``; beside a field on Oustaloup's filter the quadratures
    keep a sum-of-exponentials history (``field.soe_tolerance``).
    """
    control, field = scenario.control, scenario.field
    if control.integral_method == "oustaloup":
        band = control.oustaloup_band
        return OustaloupHistory(band=(band[0], band[1]), order=control.oustaloup_order)
    return HISTORIES["soe" if field.history == "oustaloup" else field.history](field)


def _strength(source: SourceSettings) -> ExponentialStrength:
    return ExponentialStrength(amplitude=source.amplitude, rate=source.rate)


SOURCES: Mapping[str, Callable[[SourceSettings], tuple[PointSource, ...]]] = MappingProxyType(
    {
        "none": lambda source: (),
        "static": lambda source: (PointSource(_strength(source), StaticPath(source.x, source.y)),),
        "moving": lambda source: (  # eqs. (29)-(30)
            PointSource(
                _strength(source),
                CircularPath(source.cx, source.cy, source.radius, source.period),
            ),
        ),
    }
)


def _wall(settings: WallSettings) -> Wall:
    return Wall(kind=settings.kind, p1=settings.p1, p2=settings.p2, value=settings.value)


def field_model(scenario: Scenario) -> FieldModel:
    """The field of eq. (10) the scenario describes."""
    settings = scenario.field
    walls = settings.boundary
    return FieldModel(
        alpha=settings.alpha,
        lam=settings.lam,
        k=settings.k,
        dt=settings.dt,
        grid=Grid(nx=settings.nx, ny=settings.ny),
        boundary=Boundary(
            left=_wall(walls.left),
            right=_wall(walls.right),
            bottom=_wall(walls.bottom),
            top=_wall(walls.top),
        ),
        history=HISTORIES[settings.history](settings),
        spray_shape=SprayShape(
            kind=settings.spray_shape, sigma=settings.spray_sigma, radius=settings.spray_radius
        ),
        clip_negative=settings.clip_negative,
    )


def point_sources(scenario: Scenario) -> tuple[PointSource, ...]:
    """The pollution sources ``f_d`` of the scenario: ``source.*``'s (none, static, or eqs.
    29-30), then each of ``source.extra``; their inflows add up in eq. (10)."""
    return tuple(
        point for _, source in scenario.source.sources() for point in SOURCES[source.kind](source)
    )


def check_sources_in_square(scenario: Scenario, n_steps: int) -> None:
    """Refuse, before the run, a source path that leaves the unit square by step ``n_steps``.

    The solver can place a source only inside the square. The paper's circle of eq. (29)
    leaves it for part of its period (from about t = 30.8 s).

    Raises:
        ParameterError: the first time t_k, k <= n_steps, at which a source is outside.
    """
    dt = scenario.field.dt
    for (key, settings), source in zip(
        scenario.source.sources(), point_sources(scenario), strict=True
    ):
        if isinstance(source.path, StaticPath):
            continue  # checked when built
        for k in range(n_steps + 1):
            x, y = source.path.position(k * dt)
            if not (0.0 <= x <= 1.0 and 0.0 <= y <= 1.0):
                raise ParameterError(
                    f"{key} ({settings.kind}) leaves the unit square at "
                    f"t = {k * dt:.6g} s, at ({x:.6g}, {y:.6g}); the run lasts "
                    f"{n_steps * dt:.6g} s: allowed run.duration <= {(k - 1) * dt:.6g} s for "
                    "this path, or a path inside [0, 1] x [0, 1]"
                )


def _unlimited_if_zero(value: float) -> float:
    """ROS parameters cannot say infinity cleanly: 0 means no limit."""
    return math.inf if value == 0.0 else value


def robot_params(scenario: Scenario) -> RobotParams:
    """Dynamics and FOPI gains of every robot (eqs. 15, 17-20, 23, 26).

    The FOPI integrals take the field's history mode (``field.history``,
    ``field.soe_tolerance``): with SOE a controller step costs the same at any time, and at
    the default tolerance the paper's runs agree with the exact history to about 1e-12.
    Oustaloup's filters: see ``integral_history``.
    """
    motion = scenario.motion
    spray = scenario.spray
    method = scenario.control.integral_method
    history = integral_history(scenario)
    return RobotParams(
        motion=MotionGains(
            hp=motion.hp,
            hi=motion.hi,
            hv=motion.hv,
            beta=motion.beta,
            form=motion.form,
            method=method,
            history=history,
            law=motion.law,
            law_params=parse_law_params(MOTION_KIND.params_key, motion.law_params),
        ),
        spray=SprayGains(
            hpr=spray.hpr,
            hir=spray.hir,
            gamma=spray.gamma,
            capacity=_unlimited_if_zero(spray.capacity),
            method=method,
            history=history,
            law=spray.law,
            law_params=parse_law_params(SPRAY_KIND.params_key, spray.law_params),
        ),
        dynamics=Dynamics(
            order=motion.order,
            h_vel=_unlimited_if_zero(motion.max_speed),
            h_acc=_unlimited_if_zero(motion.max_accel),
        ),
        t_on=scenario.control.t_on,
    )


def sensor_area(scenario: Scenario) -> float:
    """Area ``h_x h_y`` each sensor (interior node) stands for: the nodal-amount factor."""
    grid = Grid(nx=scenario.field.nx, ny=scenario.field.ny)
    return grid.hx * grid.hy
