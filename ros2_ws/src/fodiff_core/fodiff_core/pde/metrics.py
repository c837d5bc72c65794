"""Field metrics: what the paper's Tables 1-2 report, and the wasted neutraliser."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FieldMetrics:
    """Scalar summaries of one field.

    Attributes:
        amount: ``sum(w * phi)``, the integral of phi over the square (Tables 1-2 "Amount").
        l2_norm_nodal: Euclidean norm of the nodal amounts ``w * phi`` (Tables 1-2 "Norm").
        l2_norm: The true L2 norm ``sqrt(sum(w * phi**2))``.
        peak: ``max(phi)``.
        wasted: Cumulative neutraliser sprayed where there was nothing left to neutralise
            (amount clipped at zero); stays 0 when clipping is off.
    """

    amount: float
    l2_norm_nodal: float
    l2_norm: float
    peak: float
    wasted: float


def field_metrics(phi: FloatArray, weights: FloatArray, wasted: float) -> FieldMetrics:
    """Metrics of the node array ``phi`` with node weights ``weights``."""
    nodal = weights * phi
    flat = nodal.ravel()
    return FieldMetrics(
        amount=float(nodal.sum()),
        l2_norm_nodal=math.sqrt(float(np.dot(flat, flat))),  # np.linalg.norm's arithmetic
        l2_norm=math.sqrt(float(np.vdot(nodal, phi))),
        peak=float(phi.max()),
        wasted=float(wasted),
    )
