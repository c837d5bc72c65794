"""Checking a sweep claim against our numbers: which value is best, and is the order right."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from typing import NamedTuple


class Ranking(NamedTuple):
    """The values of a one-parameter sweep ranked by a measure (lower is better)."""

    best: float
    values: tuple[float, ...]
    measures: tuple[float, ...]


def rank(measures: Mapping[float, float]) -> Ranking:
    """The value with the lowest measure, and the sweep in increasing value order."""
    values = tuple(sorted(measures))
    best = min(values, key=lambda value: (measures[value], value))
    return Ranking(best, values, tuple(measures[value] for value in values))


def decreasing(measures: Sequence[float], *, slack: float = 0.0) -> bool:
    """Whether each measure is at most the one before, allowing ``slack`` relative."""
    return all(b <= a * (1 + slack) for a, b in itertools.pairwise(measures))
