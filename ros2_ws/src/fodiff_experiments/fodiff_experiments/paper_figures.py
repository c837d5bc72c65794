"""The reproduction's other figures: CVT and trajectories (Fig. 1), robots converging to their
centroids (Fig. 3), controlled against uncontrolled with the paper's table (Figs. 6, 10)."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib as mpl

mpl.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from fodiff_experiments.paper import PaperRow
from fodiff_experiments.runner import PointDocument

FloatArray = npt.NDArray[np.float64]


def _square(axes: Axes) -> None:
    axes.set_xlim(0.0, 1.0)
    axes.set_ylim(0.0, 1.0)
    axes.set_aspect("equal")
    axes.set_xlabel("x")
    axes.set_ylabel("y")


def _cells(axes: Axes, polygons: Sequence[FloatArray], color: str = "red") -> None:
    for polygon in polygons:
        if len(polygon):
            closed = np.vstack([polygon, polygon[:1]])
            axes.plot(closed[:, 0], closed[:, 1], color=color, linewidth=0.8)


def cvt_figure(
    start: FloatArray,
    generators: FloatArray,
    polygons: Sequence[FloatArray],
    positions: FloatArray,
    final_cells: Sequence[FloatArray],
) -> Figure:
    """Fig. 1: (a) the CVT of random points for a density, (b) the robots' trajectories."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(8.0, 4.0))
    _cells(left, polygons)
    left.plot(start[:, 0], start[:, 1], ".", color="grey", label="random start")
    left.plot(generators[:, 0], generators[:, 1], "o", color="blue", markersize=4,
              label="CVT generators")
    left.set_title("(a) CVT of 20 random points")
    left.legend(fontsize="small", loc="upper right")
    _square(left)
    _cells(right, final_cells)
    for robot in range(positions.shape[1]):
        path = positions[:, robot]
        right.plot(path[:, 0], path[:, 1], linewidth=1.2)
        right.plot(*path[0], "o", color="blue", markersize=4)
        right.plot(*path[-1], "s", color="blue", markersize=4)
    right.set_title("(b) 4 robots, static source, 0-6 s")
    _square(right)
    figure.tight_layout()
    return figure


def convergence_figure(t: FloatArray, positions: FloatArray, centroids: FloatArray) -> Figure:
    """Fig. 3: robots and their centroids over time, and the distance between them."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(8.0, 4.0))
    for robot in range(positions.shape[1]):
        line = left.plot(positions[:, robot, 0], positions[:, robot, 1], linewidth=1.2,
                         label=f"robot {robot}")[0]
        left.plot(centroids[:, robot, 0], centroids[:, robot, 1], "o", markersize=2.5,
                  color=line.get_color(), alpha=0.6)
        distance = np.linalg.norm(positions[:, robot] - centroids[:, robot], axis=1)
        right.plot(t, distance, color=line.get_color(), label=f"robot {robot}")
    left.set_title("robots (lines), centroids (dots)")
    _square(left)
    left.legend(fontsize="small")
    right.set_xlabel("time (s)")
    right.set_ylabel("|robot - centroid|")
    right.grid(visible=True, alpha=0.3)
    right.set_title("distance to the centroid")
    figure.tight_layout()
    return figure


def comparison_figure(
    controlled: PointDocument, uncontrolled: PointDocument, paper: Sequence[PaperRow], title: str
) -> Figure:
    """Figs. 6, 10: amount and state L2 norm with FO-PI control and without, and the paper's."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(8.0, 3.6))
    for axes, metric, name in ((left, "amount", "amount"), (right, "l2_norm_nodal", "norm")):
        for document, style, label in ((controlled, "-", "FO-PI"), (uncontrolled, "--", "none")):
            t = [sample["t"] for sample in document["samples"]]
            values = [sample[metric] for sample in document["samples"]]  # type: ignore[literal-required]
            axes.plot(t, values, style, label=f"fodiff, {label}")
        paper_t = [row.t for row in paper]
        axes.plot(paper_t, [getattr(row, name) for row in paper], "o", label="paper, FO-PI")
        axes.plot(paper_t, [getattr(row, f"{name}_uncontrolled") for row in paper], "x",
                  label="paper, none")
        axes.set_xlabel("time (s)")
        axes.set_ylabel("amount of pollutant" if name == "amount" else "state L2 norm")
        axes.grid(visible=True, alpha=0.3)
        axes.legend(fontsize="small")
    figure.suptitle(title)
    figure.tight_layout()
    return figure
