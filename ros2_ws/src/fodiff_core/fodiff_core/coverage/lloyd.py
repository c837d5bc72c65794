"""Lloyd's method for a static density (section 4.1, Fig. 1a): move each generator to its
cell's centroid until the largest move falls below a tolerance.

On a finite point set each iteration lowers H (eq. 15) or leaves it unchanged: the centroid
minimises the cell's moment of inertia, and re-partitioning by nearest generator can only
lower every point's term.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fodiff_core.coverage import cells
from fodiff_core.coverage.layout import SensorLayout
from fodiff_core.coverage.validation import as_positions
from fodiff_core.errors import ParameterError, check_int, check_real

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LloydResult:
    """The run of Lloyd's method.

    Attributes:
        history: ``(n + 1, m, 2)`` generators, the initial ones first, then after each iteration.
        cost: ``(n + 1,)`` H (eq. 15) of each entry of ``history`` with its own partition.
        moves: ``(n,)`` largest distance a generator moved in each iteration.
        converged: Whether the last move is below the tolerance.
    """

    history: FloatArray
    cost: FloatArray
    moves: FloatArray
    converged: bool

    def __post_init__(self) -> None:
        n = self.moves.shape[0]
        if self.history.shape[0] != n + 1 or self.cost.shape != (n + 1,):
            raise ParameterError(
                f"LloydResult shapes disagree: history {self.history.shape}, "
                f"cost {self.cost.shape}, moves {self.moves.shape}"
            )
        for array in (self.history, self.cost, self.moves):
            array.flags.writeable = False

    @property
    def generators(self) -> FloatArray:
        """``(m, 2)`` final generators."""
        final: FloatArray = self.history[-1]
        return final

    @property
    def iterations(self) -> int:
        """Number of iterations run."""
        return int(self.moves.shape[0])


def lloyd(
    points: npt.ArrayLike,
    density: npt.ArrayLike,
    area: npt.ArrayLike,
    robots: npt.ArrayLike,
    *,
    tol: float = 1e-9,
    max_iter: int = 1000,
) -> LloydResult:
    """Run Lloyd's method from ``robots`` on the static ``density`` sampled at ``points``.

    Args:
        points: ``(n, 2)`` sample points in [0, 1]^2.
        density: ``n`` density values (the CVT weight is max(density, 0) * area).
        area: Area per point, a scalar or ``(n,)``.
        robots: ``(m, 2)`` initial generators.
        tol: Stop once no generator moves farther than this, > 0.
        max_iter: At most this many iterations, >= 1.
    """
    tolerance = check_real("tol", tol, low=0.0, low_open=True)
    limit = check_int("max_iter", max_iter, low=1)
    layout = SensorLayout(points, area)
    weights = layout.weights(density)
    x, y = layout.x, layout.y
    generators = as_positions("robots", robots).copy()
    labels, distance2 = cells.nearest(layout.distance2(generators))
    history = [generators]
    costs = [cells.cost(weights, distance2)]
    moves: list[float] = []
    while len(moves) < limit and not (moves and moves[-1] < tolerance):
        _, generators = cells.mass_and_centroid(weights, x, y, labels, generators)  # eq. (13)
        step = generators - history[-1]
        moves.append(float(np.sqrt((step * step).sum(axis=1)).max()))
        labels, distance2 = cells.nearest(layout.distance2(generators))  # eq. (11)
        history.append(generators)
        costs.append(cells.cost(weights, distance2))  # eq. (15)
    return LloydResult(
        history=np.stack(history),
        cost=np.array(costs),
        moves=np.array(moves),
        converged=moves[-1] < tolerance,
    )
