"""Boundary conditions per wall: Neumann/Robin ``dphi/dn = p1 + p2 phi`` or Dirichlet."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import check_choice, check_real
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

WALL_KINDS = ("neumann", "dirichlet")


@dataclass(frozen=True)
class Wall:
    """The condition on one wall.

    Attributes:
        kind: ``"neumann"``: ``dphi/dn = p1 + p2 phi`` with ``n`` the outward normal (the
            paper's section 5.2 uses ``p1 = p2 = 0``); ``"dirichlet"``: ``phi = value``.
        p1: Constant part of the outward normal derivative (neumann only).
        p2: Robin coefficient (neumann only); ``p2 < 0`` absorbs, ``p2 > 0`` feeds back.
        value: Fixed concentration (dirichlet only).
    """

    kind: str = "neumann"
    p1: float = 0.0
    p2: float = 0.0
    value: float = 0.0

    def __post_init__(self) -> None:
        check_choice("kind", self.kind, WALL_KINDS)
        check_real("p1", self.p1)
        check_real("p2", self.p2)
        check_real("value", self.value)


@dataclass(frozen=True)
class Boundary:
    """The four walls of the unit square (default: zero flux everywhere, as in the paper)."""

    left: Wall = Wall()
    right: Wall = Wall()
    bottom: Wall = Wall()
    top: Wall = Wall()


@dataclass(frozen=True)
class BoundaryTerms:
    """What the walls add to the weighted equations, on flat row-major nodes.

    The net boundary inflow (per unit ``k``) into node ``p`` is
    ``robin_const[p] + robin_diag[p] * phi[p]`` (outward derivative times the node's face
    length on the wall). Nodes with ``fixed[p]`` keep ``phi[p] = fixed_values[p]``.
    """

    fixed: BoolArray
    fixed_values: FloatArray
    robin_diag: FloatArray
    robin_const: FloatArray


def _wall_nodes(grid: Grid) -> dict[str, tuple[npt.NDArray[np.intp], FloatArray]]:
    """Flat indices of each wall's nodes and their face lengths on that wall."""
    index = np.arange((grid.ny + 1) * (grid.nx + 1)).reshape(grid.shape)
    return {
        "left": (index[:, 0], grid.weights_y()),
        "right": (index[:, -1], grid.weights_y()),
        "bottom": (index[0, :], grid.weights_x()),
        "top": (index[-1, :], grid.weights_x()),
    }


_Accumulators = dict[str, FloatArray]
_WallRule = Callable[[Wall, npt.NDArray[np.intp], FloatArray, _Accumulators], None]


def _add_neumann(
    wall: Wall, nodes: npt.NDArray[np.intp], lengths: FloatArray, acc: _Accumulators
) -> None:
    acc["robin_diag"][nodes] += wall.p2 * lengths
    acc["robin_const"][nodes] += wall.p1 * lengths


def _add_dirichlet(
    wall: Wall, nodes: npt.NDArray[np.intp], lengths: FloatArray, acc: _Accumulators
) -> None:
    del lengths
    acc["value_sum"][nodes] += wall.value
    acc["value_count"][nodes] += 1.0


_WALL_RULES: dict[str, _WallRule] = {"neumann": _add_neumann, "dirichlet": _add_dirichlet}


def assemble_boundary(grid: Grid, boundary: Boundary) -> BoundaryTerms:
    """Collect the walls' terms on the grid's nodes.

    A Dirichlet wall fixes all its nodes, corners included; a corner shared by two
    Dirichlet walls takes the mean of their values (it does not enter any neighbour's
    equation, only the amount). A corner between two Neumann walls gets both walls' terms.
    """
    size = (grid.ny + 1) * (grid.nx + 1)
    acc = {
        name: np.zeros(size) for name in ("robin_diag", "robin_const", "value_sum", "value_count")
    }
    for name, (nodes, lengths) in _wall_nodes(grid).items():
        wall: Wall = getattr(boundary, name)
        _WALL_RULES[wall.kind](wall, nodes, lengths, acc)
    fixed = acc["value_count"] > 0
    values = np.divide(acc["value_sum"], acc["value_count"], out=np.zeros(size), where=fixed)
    free = ~fixed
    return BoundaryTerms(
        fixed=fixed,
        fixed_values=values,
        robin_diag=np.where(free, acc["robin_diag"], 0.0),
        robin_const=np.where(free, acc["robin_const"], 0.0),
    )
