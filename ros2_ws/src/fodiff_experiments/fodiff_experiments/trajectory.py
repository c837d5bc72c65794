"""Robot paths of a run for the figures (a worker task: only the sampled arrays come back)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt
from fodiff_core import driver
from fodiff_core.coverage import cell_polygons
from fodiff_core.scenario import Scenario

FloatArray = npt.NDArray[np.float64]


class Paths(NamedTuple):
    """Positions and held centroids every ``every`` steps, and the final Voronoi cells."""

    t: FloatArray
    positions: FloatArray
    centroids: FloatArray
    final_cells: list[FloatArray]


def paths(scenario: Scenario, every: int = 5) -> Paths:
    """Run ``scenario`` headless and keep every ``every``-th row of its robot series."""
    result = driver.run(scenario)
    rows = slice(None, None, every)
    return Paths(
        result.t[rows], result.positions[rows], result.centroids[rows],
        cell_polygons(result.positions[-1]),
    )
