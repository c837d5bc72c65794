"""Array kernels of the discrete CVT: nearest-robot labels, masses, centroids, disc means.

The kernels take validated float64 arrays and do no checks; ``SensorLayout`` and ``lloyd``
validate once and call them. Every sum is a ``np.bincount`` (a sequential loop over the
points in their given order), so equal inputs give bit-identical outputs.
"""

from __future__ import annotations

from typing import cast

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def _sum_by(labels: IntArray, weights: FloatArray, m: int) -> FloatArray:
    """Sum of ``weights`` per label ``0..m-1``, adding in the points' order."""
    return cast(FloatArray, np.bincount(labels, weights, m))


def nearest(distance2: FloatArray) -> tuple[IntArray, FloatArray]:
    """Label each point with its nearest robot and return the squared distance to it.

    ``distance2`` is the ``(n, m)`` matrix of squared distances of point ``p`` to robot
    ``i``. Ties go to the lowest robot index (``argmin`` takes the first minimum), so a point
    on the bisector of robots ``i < j`` belongs to ``V_i``, the closure of eq. (11)'s open
    cell.
    """
    labels = cast(IntArray, np.argmin(distance2, axis=1))
    return labels, distance2[np.arange(distance2.shape[0]), labels]


def mass_and_centroid(
    weights: FloatArray, x: FloatArray, y: FloatArray, labels: IntArray, robots: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Cell masses (eq. 12) and centroids (eq. 13) of the point ``weights`` (density * area).

    A cell of zero mass (no point, or zero density on all of them) keeps its robot's
    position as its centroid, so Lloyd's method and the motion law leave that robot still.
    """
    m = robots.shape[0]
    mass = _sum_by(labels, weights, m)  # eq. (12)
    first = _sum_by(labels, weights * x, m)  # eq. (13), numerators
    second = _sum_by(labels, weights * y, m)
    centroid = robots.copy()
    massive = (mass > 0.0)[:, np.newaxis]
    np.divide(np.column_stack((first, second)), mass[:, np.newaxis], out=centroid, where=massive)
    return mass, centroid


def disc_means(
    values: FloatArray, labels: IntArray, distance2: FloatArray, radius2: FloatArray
) -> FloatArray:
    """Mean of ``values`` over the points of each cell strictly inside its robot's disc.

    Section 4.5: phi-bar_i averages over V_i ∩ C_i with C_i = {|l - l_i| < r_i}; ``radius2``
    holds r_i^2 per robot and ``distance2`` each point's squared distance to its own robot.
    The mean is 0 for a cell whose set holds no point.
    """
    m = radius2.shape[0]
    inside = distance2 < radius2[labels]
    owners = labels[inside]
    count = np.bincount(owners, minlength=m)
    total = _sum_by(owners, values[inside], m)
    return np.divide(total, count, out=np.zeros(m), where=count > 0)


def cost(weights: FloatArray, distance2: FloatArray) -> float:
    """Coverage cost H (eq. 15): sum of weight * squared distance to the own robot."""
    return float(np.sum(weights * distance2))
