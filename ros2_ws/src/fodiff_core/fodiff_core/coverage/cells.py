"""Array kernels of the discrete CVT: nearest-robot labels, masses, centroids, disc means.

The kernels take validated float64 arrays and do no checks; ``SensorLayout``, ``lloyd`` and
the coordinator validate once and call them. Every sum is a ``np.bincount`` (a sequential
loop over the points in their given order), so equal inputs give bit-identical outputs.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple, cast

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
    n, m = distance2.shape
    labels = cast(IntArray, distance2.argmin(axis=1))
    # distance2[p, labels[p]] as one flat ``take``: a third of the cost of fancy indexing
    return labels, distance2.reshape(-1).take(labels + _row_starts(n, m))


@lru_cache(maxsize=8)
def _row_starts(n: int, m: int) -> IntArray:
    """Flat index of each row's first entry in an ``(n, m)`` matrix (read-only, made once)."""
    starts = np.arange(0, n * m, m)
    starts.flags.writeable = False
    return starts


def weights(density: FloatArray, area: FloatArray) -> FloatArray:
    """CVT weights ``max(phi, 0) * area`` per point (section 3.2: rho = max(phi, 0))."""
    return np.maximum(density, 0.0) * area


def masses(weights: FloatArray, labels: IntArray, m: int) -> FloatArray:
    """Cell masses (eq. 12): the sum of the point ``weights`` (density * area) per cell."""
    return _sum_by(labels, weights, m)


def centroids(
    weights: FloatArray,
    x: FloatArray,
    y: FloatArray,
    labels: IntArray,
    robots: FloatArray,
    *,
    mass: FloatArray,
) -> FloatArray:
    """Cell centroids (eq. 13) of the point ``weights``, given the cells' ``mass`` (eq. 12).

    A cell of zero mass (no point, or zero density on all of them) keeps its robot's
    position as its centroid, so Lloyd's method and the motion law leave that robot still.
    """
    m = robots.shape[0]
    first = _sum_by(labels, weights * x, m)  # eq. (13), numerators
    second = _sum_by(labels, weights * y, m)
    centroid = robots.copy()
    massive = (mass > 0.0)[:, np.newaxis]
    np.divide(np.column_stack((first, second)), mass[:, np.newaxis], out=centroid, where=massive)
    return centroid


def mass_and_centroid(
    weights: FloatArray, x: FloatArray, y: FloatArray, labels: IntArray, robots: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Cell masses (eq. 12) and centroids (eq. 13): ``masses``, then ``centroids``."""
    mass = masses(weights, labels, robots.shape[0])
    return mass, centroids(weights, x, y, labels, robots, mass=mass)


class Discs(NamedTuple):
    """The points of each cell strictly inside its robot's sensing disc (section 4.5).

    Attributes:
        keys: ``(n,)`` each point's cell ``i`` if it lies in ``C_i``, else ``m`` (no disc).
        divisors: Points in each cell's disc, 1 for a cell with none (whose sum is 0, so
            its mean is 0); Python ints, as the means are divided in Python (a float
            divided by an int is divided by the int's exact float).
    """

    keys: IntArray
    divisors: list[int]


def discs(labels: IntArray, inside: npt.NDArray[np.bool_], m: int) -> Discs:
    """The points of each cell ``V_i`` inside its disc ``C_i``, from the points ``inside``.

    ``inside`` marks the points strictly within the sensing radius r_i of their own robot
    (``|l - l_i| < r_i``). The sets depend on the robots only, not on phi: a partition
    makes them once.
    """
    keys = cast(IntArray, np.where(inside, labels, m))
    counts = np.bincount(keys, minlength=m + 1).tolist()
    return Discs(keys=keys, divisors=[count or 1 for count in counts[:m]])


def disc_means(values: FloatArray, sets: Discs, scale: float = 1.0) -> list[float]:
    """Mean of ``values`` over each cell's points of ``sets`` (phi-bar of section 4.5).

    One ``bincount`` adds each disc's points in points order (the points in no disc go to
    an extra bin, unread); the ``m`` divisions, and the products by ``scale`` after them,
    are Python floats, bit for bit numpy's. The mean of an empty set is 0.
    """
    totals = _sum_by(sets.keys, values, len(sets.divisors) + 1).tolist()
    return [total / divisor * scale for total, divisor in zip(totals, sets.divisors, strict=False)]


def cost(weights: FloatArray, distance2: FloatArray) -> float:
    """Coverage cost H (eq. 15): sum of weight * squared distance to the own robot."""
    return float(np.sum(weights * distance2))
