"""Coverage by centroidal Voronoi tessellations (sections 3.2, 4.1 and 4.5 of the paper).

``SensorLayout`` (or the one-shot ``partition``/``cell_stats``/``coverage_cost``) splits
the sensors among the robots by nearest robot (eq. 11) and gives each cell's mass (eq. 12),
centroid (eq. 13) and mean concentration over cell ∩ sensing disc (the phi-bar of eq. 26);
``coverage_cost`` is H of eq. (15); ``cell_polygons`` the exact cells clipped to the unit
square; ``lloyd`` runs Lloyd's method on a static density (Fig. 1a).
"""

from fodiff_core.coverage.layout import (
    Assignment,
    CellStats,
    SensorLayout,
    cell_stats,
    coverage_cost,
    partition,
)
from fodiff_core.coverage.lloyd import LloydResult, lloyd
from fodiff_core.coverage.polygons import cell_polygons

__all__ = [
    "Assignment",
    "CellStats",
    "LloydResult",
    "SensorLayout",
    "cell_polygons",
    "cell_stats",
    "coverage_cost",
    "lloyd",
    "partition",
]
