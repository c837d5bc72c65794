"""Figures in the style of the paper's sweep figures (Figs. 2, 4, 5, 7, 8, 9): matplotlib, Agg.

One axis, the amount of pollutant against time, a curve per point labelled by its swept
values; PNGs at a small dpi so they stay light in the repository.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib as mpl

mpl.use("Agg")

import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine

from fodiff_experiments.runner import PointDocument

DPI = 90
LEGEND_INSIDE = 10
"""Most curves whose legend goes inside the axes (the paper's sweeps have up to ten); the
legend of more would cover the curves and the inset, so it goes beside the axes."""
_STYLES = ("-", "--", "-.", ":")


def amount_figure(
    curves: Sequence[tuple[str, PointDocument]],
    *,
    title: str = "",
    metric: str = "amount",
    zoom: tuple[float, float] | None = (2.0, 4.0),
) -> Figure:
    """``metric`` (a sample column) against time, one labelled curve per document.

    ``zoom``: a time window shown again, enlarged, in an inset (where the curves of a
    controlled sweep part); None for none.
    """
    beside = len(curves) > LEGEND_INSIDE
    figure, axes = plt.subplots(figsize=(9.0 if beside else 6.0, 4.0))
    inset = None if zoom is None else axes.inset_axes((0.35, 0.45, 0.3, 0.45))
    for index, (label, document) in enumerate(curves):
        t = [sample["t"] for sample in document["samples"]]
        values = [float(sample[metric]) for sample in document["samples"]]  # type: ignore[literal-required]
        style = _STYLES[(index // 10) % len(_STYLES)]
        axes.plot(t, values, style, label=label)
        if inset is not None and zoom is not None:
            window = [(a, b) for a, b in zip(t, values, strict=True) if zoom[0] <= a <= zoom[1]]
            inset.plot(*zip(*window, strict=True), style, linewidth=1.0)
    if inset is not None:
        inset.tick_params(labelsize="x-small")
        inset.grid(visible=True, alpha=0.3)
    axes.set_xlabel("time (s)")
    axes.set_ylabel("amount of pollutant" if metric == "amount" else metric)
    if title:
        axes.set_title(title)
    axes.grid(visible=True, alpha=0.3)
    if beside:
        axes.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0),
                    borderaxespad=0.0)
    else:
        axes.legend(fontsize="small")
    figure.tight_layout()
    return figure


def save(figure: Figure, path: str | Path) -> Path:
    """Write ``figure`` as PNG at :data:`DPI` and close it."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(figure.get_layout_engine(), PlaceHolderLayoutEngine):
        # What tight_layout() leaves: savefig would lay the figure out again in a dry draw,
        # a fifth of the save, for the same pixels.
        figure.set_layout_engine(None)
    figure.savefig(target, dpi=DPI)
    plt.close(figure)
    return target
