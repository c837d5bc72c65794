"""Robustness of a controller: its objective on perturbed models, against its own nominal.

Each perturbation changes one thing of the nominal scenario: the order alpha, the diffusion
coefficient k (scaled), the tempering lambda, or where the source is (the static point, or
the centre of the moving source's circle, eq. 29).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from fodiff_core.scenario import ParamValue, Scenario

ALPHAS = (0.6, 0.7, 0.8)
K_SCALES = (0.5, 1.0, 2.0)
LAMBDAS = (0.5, 1.0, 2.0)
# Not (0.2, 0.8): it is (0.8, 0.2) mirrored in x = y, like the robots' starts, so the same run.
STATIC_SOURCES = ((0.8, 0.2), (0.5, 0.5), (0.25, 0.4))
MOVING_CENTRES = ((0.5, 0.2), (0.5, 0.5), (0.3, 0.6))  # the circle stays in the square to 6 s


@dataclass(frozen=True)
class Perturbation:
    """A named change of the model."""

    label: str
    changes: Mapping[str, ParamValue]


def perturbations(nominal: Scenario) -> list[Perturbation]:
    """The perturbations of ``nominal`` (those equal to it included, labelled as such)."""
    result = [Perturbation(f"alpha {alpha}", {"field.alpha": alpha}) for alpha in ALPHAS]
    result += [
        Perturbation(f"k x{scale}", {"field.k": nominal.field.k * scale}) for scale in K_SCALES
    ]
    result += [Perturbation(f"lambda {lam}", {"field.lam": lam}) for lam in LAMBDAS]
    if nominal.source.kind == "moving":
        result += [
            Perturbation(f"circle centre ({x}, {y})", {"source.cx": x, "source.cy": y})
            for x, y in MOVING_CENTRES
        ]
    else:
        result += [
            Perturbation(f"source at ({x}, {y})", {"source.x": x, "source.y": y})
            for x, y in STATIC_SOURCES
        ]
    return result
