"""The reproduction's sweeps: each one a ``sweep.py`` command (its points, its figure)."""

from __future__ import annotations

from dataclasses import dataclass

from fodiff_core.scenario import ParamValue, preset

from fodiff_experiments.points import Point, make_point
from fodiff_experiments.specs import parse_axis


@dataclass(frozen=True)
class Experiment:
    """A one-parameter sweep of a preset, as ``sweep.py PRESET --set SPEC`` runs it."""

    name: str
    scenario: str
    spec: str
    title: str = ""
    fixed: tuple[str, ...] = ()  # further KEY=VALUE settings, one value each

    @property
    def key(self) -> str:
        """The swept parameter."""
        return self.spec.partition("=")[0]

    def command(self) -> str:
        """The equivalent sweep command line."""
        sets = "".join(f" --set {spec}" for spec in (*self.fixed, self.spec))
        return f"python scripts/sweep.py {self.scenario}{sets} --out out/{self.name}"

    def points(self) -> list[tuple[ParamValue, Point]]:
        """(value, point) for each value of the spec, in order."""
        axis = parse_axis(self.spec)
        fixed = {item.key: item.values[0] for item in map(parse_axis, self.fixed)}
        base = preset(self.scenario)
        return [(value, make_point(base, {**fixed, axis.key: value})) for value in axis.values]


def _both(name: str, spec_static: str, spec_moving: str, what: str) -> list[Experiment]:
    return [
        Experiment(f"{name}-static", "static", spec_static, f"{what}, static source"),
        Experiment(f"{name}-moving", "moving", spec_moving, f"{what}, moving source"),
    ]


TABLES = _both("table", "control.enabled=true,false", "control.enabled=true,false",
               "FO-PI against no control")
BETA = _both("beta", "motion.beta=0.1:1.0:0.1", "motion.beta=0.1:1.0:0.1",
             "Figs. 2/7: order beta of the motion integral")
HIR = _both("hir", "spray.hir=0:35:5", "spray.hir=0:30:5", "Figs. 4/8: spray gain h_ir")
GAMMA = _both("gamma", "spray.gamma=0.1:1.0:0.1", "spray.gamma=0.1:1.0:0.1",
              "Figs. 5/9: order gamma of the spray integral")
# The spray law's input three times larger (as if measured in other units): the gains x3.
GAMMA_STRONG = [
    Experiment("gamma-static-x3", "static", "spray.gamma=0.1:1.0:0.1",
               "gamma, spray input x3, static source", ("spray.hpr=30", "spray.hir=45")),
    Experiment("gamma-moving-x3", "moving", "spray.gamma=0.1:1.0:0.1",
               "gamma, spray input x3, moving source", ("spray.hpr=30", "spray.hir=30")),
]
CHOICES = [
    *_both("sigma", "field.spray_sigma=0.025,0.05,0.1", "field.spray_sigma=0.025,0.05,0.1",
           "free choice: spray footprint (gaussian sigma)"),
    *_both("radius", "coverage.sensing_radius=0.1,0.25,0.5",
           "coverage.sensing_radius=0.1,0.25,0.5", "free choice: sensing radius"),
    *_both("unit", "control.unit=nodal,density", "control.unit=nodal,density",
           "free choice: unit of the spray law's input"),
]
ALL = [*TABLES, *BETA, *HIR, *GAMMA, *GAMMA_STRONG, *CHOICES]
