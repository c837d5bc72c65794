"""The sweep figure: what matplotlib itself writes for it, made faster; a legend that does not
cover the curves."""

from __future__ import annotations

from pathlib import Path
from typing import cast

import pytest
from fodiff_experiments.figures import DPI, LEGEND_INSIDE, amount_figure, save
from fodiff_experiments.runner import PointDocument


def curves(count: int = 3) -> list[tuple[str, PointDocument]]:
    """``count`` curves of 31 samples, as a 6 s sweep of as many points gives."""
    times = [0.2 * step for step in range(31)]
    gammas = [0.3 + 0.6 * index / max(count - 1, 1) for index in range(count)]
    return [
        (f"spray.gamma={gamma:.3f} spray.hir=10.0",
         cast(PointDocument, {"samples": [{"t": t, "amount": 1.0 / (1.0 + gamma * t)}
                                          for t in times]}))
        for gamma in gammas
    ]


def test_save_writes_the_bytes_of_savefig_without_its_second_layout(tmp_path: Path) -> None:
    ours = save(amount_figure(curves()), tmp_path / "ours.png")
    theirs = tmp_path / "theirs.png"
    amount_figure(curves()).savefig(theirs, dpi=DPI)  # lays out again in a dry draw
    assert ours.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert ours.read_bytes() == theirs.read_bytes()


@pytest.mark.parametrize("count", [LEGEND_INSIDE, LEGEND_INSIDE + 1, 16])
def test_a_long_legend_goes_beside_the_axes_and_stays_in_the_figure(count: int) -> None:
    figure = amount_figure(curves(count))
    figure.canvas.draw()
    axes = figure.axes[0]
    legend = axes.get_legend()
    assert legend is not None
    assert len(legend.get_texts()) == count
    box = legend.get_window_extent()
    frame = axes.get_window_extent()
    if count <= LEGEND_INSIDE:
        assert frame.contains(box.x0, box.y0)
        assert frame.contains(box.x1, box.y1)
    else:  # beside: right of the axes, and not cut off by the figure's edge
        assert box.x0 > frame.x1
        assert figure.bbox.contains(box.x0, box.y0)
        assert figure.bbox.contains(box.x1, box.y1)
