"""The tempered anomalous diffusion field of eq. (10) on the unit square.

A vertex-centred grid with a finite-volume 5-point Laplacian, Neumann/Robin/Dirichlet
walls, point sources (eqs. 29-30), actuator sprays with a choice of shape function, and
``FieldSolver``, which steps the L1 scheme of the tempered Caputo derivative implicitly.
"""

from fodiff_core.pde.boundary import Boundary, BoundaryTerms, Wall, assemble_boundary
from fodiff_core.pde.grid import Grid
from fodiff_core.pde.laplacian import flux_matrix, laplacian
from fodiff_core.pde.metrics import FieldMetrics, field_metrics
from fodiff_core.pde.model import FieldModel
from fodiff_core.pde.solver import FieldSolver
from fodiff_core.pde.sources import (
    CircularPath,
    ExponentialStrength,
    PointSource,
    StaticPath,
    bilinear_weights,
)
from fodiff_core.pde.spray import SPRAY_SHAPES, Spray, SprayShape, footprint, footprints

__all__ = [
    "SPRAY_SHAPES",
    "Boundary",
    "BoundaryTerms",
    "CircularPath",
    "ExponentialStrength",
    "FieldMetrics",
    "FieldModel",
    "FieldSolver",
    "Grid",
    "PointSource",
    "Spray",
    "SprayShape",
    "StaticPath",
    "Wall",
    "assemble_boundary",
    "bilinear_weights",
    "field_metrics",
    "flux_matrix",
    "footprint",
    "footprints",
    "laplacian",
]
