"""The report's figures (matplotlib, Agg, PNG) in the style of the paper's Figs. 3, 6 and 10.

Metric figures plot every input's amount or state L2 norm over time on one axis; the
coverage figure of a bag shows the final field on the sensor grid, the final Voronoi cells,
their centroids and the robots' trajectories.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib as mpl

mpl.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from fodiff_ros.events import EventKind, robot_changes
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from fodiff_bringup.report_inputs import Series

METRICS = {
    "amount": "amount of pollutant",
    "l2_norm_nodal": "state L2 norm (nodal amounts)",
}
DPI = 120
_STYLES = ("-", "--", "-.", ":")


def metric_figure(series: Sequence[Series], metric: str) -> Figure:
    """``metric`` (a key of METRICS) against time for every input."""
    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    for index, item in enumerate(series):
        axes.plot(
            item.t, getattr(item, metric), _STYLES[index % len(_STYLES)], label=item.label
        )
        _mark_events(axes, item)
    axes.set_xlabel("time (s)")
    axes.set_ylabel(METRICS[metric])
    axes.grid(visible=True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    return figure


def _mark_events(axes: Axes, item: Series) -> None:
    """A bag's robot losses and rejoins as vertical lines, its refusals as crosses below."""
    dt = item.result.scenario.field.dt if item.result is not None else 0.0
    for event in robot_changes(list(item.events)):
        lost = event.kind is EventKind.LOST
        t = event.step * dt
        axes.axvline(t, color="tab:red" if lost else "tab:green", linestyle=":", alpha=0.7)
        verb = "lost" if lost else "rejoined"
        axes.annotate(
            f"robot {event.robot_id} {verb}", (t, 1.0), xycoords=("data", "axes fraction"),
            rotation=90, va="top", ha="right", fontsize=7,
        )
    refused = [event.step * dt for event in item.events if event.kind is EventKind.REFUSED]
    if refused:
        axes.plot(
            refused, np.zeros(len(refused)), "x", color="tab:purple",
            transform=axes.get_xaxis_transform(), label=f"{item.label}: messages refused",
        )


def coverage_figure(item: Series) -> Figure:
    """Final field, final Voronoi cells and centroids, and robot trajectories of a bag."""
    if item.final is None or item.result is None:
        raise ValueError(f"{item.label}: the coverage figure needs a bag")
    final, result = item.final, item.result
    figure, axes = plt.subplots(figsize=(6.0, 6.0))
    mesh = axes.pcolormesh(final.x, final.y, final.concentration, shading="nearest", cmap="viridis")
    figure.colorbar(mesh, ax=axes, label="concentration phi")
    for polygon in final.polygons:
        if len(polygon):
            closed = np.vstack([polygon, polygon[:1]])
            axes.plot(closed[:, 0], closed[:, 1], color="white", linewidth=1.0)
    for robot in range(result.positions.shape[1]):
        path = result.positions[:, robot]
        path = path[~np.isnan(path).any(axis=1)]
        if not len(path):
            continue
        line = axes.plot(path[:, 0], path[:, 1], linewidth=1.5, label=f"robot {robot}")[0]
        axes.plot(*path[0], "o", color=line.get_color(), markersize=5)
        axes.plot(*path[-1], "s", color=line.get_color(), markersize=6)
    if len(final.centroids):
        axes.plot(
            final.centroids[:, 0], final.centroids[:, 1], "x", color="red", markersize=8,
            markeredgewidth=2, label="centroids",
        )
    axes.set_xlim(0.0, 1.0)
    axes.set_ylim(0.0, 1.0)
    axes.set_aspect("equal")
    axes.set_xlabel("x")
    axes.set_ylabel("y")
    axes.set_title(f"{item.label}: t = {final.t:.2f} s (o start, square end)")
    axes.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3, fontsize="small")
    figure.tight_layout()
    return figure


def save(figure: Figure, path: Path, *, overwrite: bool = False) -> Path:
    """Write ``figure`` as a PNG at ``path`` (a new file unless ``overwrite``) and close it."""
    try:
        with path.open("wb" if overwrite else "xb") as stream:
            figure.savefig(stream, format="png", dpi=DPI)
    finally:
        plt.close(figure)
    return path
