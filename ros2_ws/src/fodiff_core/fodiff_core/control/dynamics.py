"""Robot dynamics (eqs. 17-18): a point robot in the unit square with speed limits (eq. 15).

Second order (eq. 17): ``l'' = u``. First order: ``l' = u``. The viscous term of eq. (18),
``u = f - h_v l'``, belongs to the control law but its meaning depends on the order, so each
order closes it here: second order uses the current velocity; first order solves the
algebraic loop ``l' = f - h_v l'`` exactly, ``u = f / (1 + h_v)``.

Integration (deterministic, semi-implicit Euler): from the requested velocity
``v* = v + dt a`` with ``|a| <= h_acc``, ``v_{k+1} = sat(v*, h_vel)`` and
``x_{k+1} = x_k + dt v_{k+1}``; then the position is clamped to [0, 1]^2 and any velocity
component pointing out through a wall the robot touches is zeroed. Bounds are on the
Euclidean norm (eq. 15) and saturate by scaling, keeping the direction. The wall contact is
an impulse: it may change the velocity by more than ``dt h_acc``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Protocol

import numpy as np

from fodiff_core.control.checks import check_bound
from fodiff_core.errors import check_choice


def _overlong(vectors: np.ndarray, bound: float) -> tuple[np.ndarray, np.ndarray] | None:
    """The rows of ``vectors`` (``(..., 2)``) longer than ``bound`` and their ``bound / norm``.

    None when no row is longer (always for ``inf``).

    Row by row (``np.hypot`` and one division per row), so a row's result does not depend
    on the other rows: a batch of robots gets the bits of each robot alone.
    """
    if bound == math.inf:
        return None
    norms = np.hypot(vectors[..., 0], vectors[..., 1])
    long = ~(norms <= bound)
    if not long.any():
        return None
    return long, (bound / norms[long])[..., np.newaxis]


def saturate(vectors: np.ndarray, bound: float) -> np.ndarray:
    """Return ``vectors`` (shape ``(..., 2)``) with rows longer than ``bound`` scaled to it."""
    found = _overlong(vectors, bound)
    if found is None:
        return vectors
    long, factors = found
    result = vectors.copy()
    result[long] = vectors[long] * factors
    return result


class DynamicsOrder(Protocol):
    """How one dynamics order closes the viscous term and maps the input to a velocity."""

    def viscous_input(self, force: np.ndarray, velocity: np.ndarray, hv: float) -> np.ndarray:
        """Return the input ``u`` of eq. (18) for the force ``f`` of eq. (19)/(23)."""

    def requested_velocity(
        self, u: np.ndarray, velocity: np.ndarray, dt: float, h_acc: float
    ) -> np.ndarray:
        """Return the velocity the input asks for at the end of the step, with |a| <= h_acc."""


class SecondOrder:
    """``l'' = u`` (eq. 17): the input is the acceleration."""

    def viscous_input(self, force: np.ndarray, velocity: np.ndarray, hv: float) -> np.ndarray:
        """Eq. (18): ``u = f - h_v l'``."""
        return force - hv * velocity

    def requested_velocity(
        self, u: np.ndarray, velocity: np.ndarray, dt: float, h_acc: float
    ) -> np.ndarray:
        """``v + dt sat(u, h_acc)``."""
        return velocity + dt * saturate(u, h_acc)


class FirstOrder:
    """``l' = u``: the input is the velocity, reached within the acceleration bound."""

    def viscous_input(self, force: np.ndarray, velocity: np.ndarray, hv: float) -> np.ndarray:
        """Eq. (18) with ``l' = u`` solved for ``u``: ``u = f / (1 + h_v)``."""
        return force / (1.0 + hv)

    def requested_velocity(
        self, u: np.ndarray, velocity: np.ndarray, dt: float, h_acc: float
    ) -> np.ndarray:
        """``u`` where within ``dt h_acc`` of ``velocity``, else a step that long towards it."""
        change = u - velocity
        found = _overlong(change, dt * h_acc)
        if found is None:
            return u
        long, factors = found
        result = u.copy()
        result[long] = velocity[long] + change[long] * factors
        return result


ORDERS: Mapping[str, DynamicsOrder] = MappingProxyType(
    {"first": FirstOrder(), "second": SecondOrder()}
)


@dataclass(frozen=True)
class Dynamics:
    """Parameters of the robot dynamics.

    Attributes:
        order: ``"second"`` (eq. 17, the paper's) or ``"first"``.
        h_vel: speed bound of eq. (15); ``inf`` means no limit.
        h_acc: acceleration bound of eq. (15); ``inf`` means no limit.
    """

    order: str = "second"
    h_vel: float = float("inf")
    h_acc: float = float("inf")

    def __post_init__(self) -> None:
        check_choice("order", self.order, tuple(sorted(ORDERS)))
        object.__setattr__(self, "h_vel", check_bound("h_vel", self.h_vel))
        object.__setattr__(self, "h_acc", check_bound("h_acc", self.h_acc))

    @property
    def law(self) -> DynamicsOrder:
        """The registered implementation of ``order``."""
        return ORDERS[self.order]


_FEW_COORDINATES = 16  # up to 8 robots: checked as Python floats


def _inside(points: np.ndarray) -> bool:
    """Whether every coordinate lies in [0, 1]; True only if it does (NaN aside, see below).

    Cheaper than numpy's clip and masks: two reductions, or for a few robots ``min`` and
    ``max`` of Python floats (numpy's reductions over a few entries cost more than the
    step's arithmetic). A NaN may read as inside: ``integrate``'s clipping would leave it
    and the other, inside, coordinates as they are, so the result is the same.
    """
    if points.size <= _FEW_COORDINATES:
        values = points.ravel().tolist()
        return bool(min(values) >= 0.0 and max(values) <= 1.0)
    return bool(points.min() >= 0.0 and points.max() <= 1.0)


def integrate(
    dynamics: Dynamics, position: np.ndarray, velocity: np.ndarray, u: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Advance ``(position, velocity)`` by one step ``dt`` under input ``u``; return new copies.

    The arrays are one robot's 2-vectors or ``(robots, 2)`` rows, one robot per row; every
    operation is row by row, so each row gets the bits of that robot integrated alone.
    """
    wanted = dynamics.law.requested_velocity(u, velocity, dt, dynamics.h_acc)
    new_velocity = saturate(wanted, dynamics.h_vel)
    if new_velocity is u:  # the input itself (first order, within the bounds): not shared
        new_velocity = u.copy()
    moved = position + dt * new_velocity
    if _inside(moved):  # no wall touched, the usual case
        return moved, new_velocity
    new_position = np.clip(moved, 0.0, 1.0)
    outward = ((moved < 0.0) & (new_velocity < 0.0)) | ((moved > 1.0) & (new_velocity > 0.0))
    new_velocity[outward] = 0.0
    return new_position, new_velocity
