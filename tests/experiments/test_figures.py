"""The sweep figure's file: what matplotlib itself writes for the figure, made faster."""

from __future__ import annotations

from pathlib import Path
from typing import cast

from fodiff_experiments.figures import DPI, amount_figure, save
from fodiff_experiments.runner import PointDocument


def curves() -> list[tuple[str, PointDocument]]:
    """Three curves of 31 samples, as a 6 s sweep of three points gives."""
    times = [0.2 * step for step in range(31)]
    return [
        (f"spray.gamma={gamma}",
         cast(PointDocument, {"samples": [{"t": t, "amount": 1.0 / (1.0 + gamma * t)}
                                          for t in times]}))
        for gamma in (0.3, 0.6, 0.9)
    ]


def test_save_writes_the_bytes_of_savefig_without_its_second_layout(tmp_path: Path) -> None:
    ours = save(amount_figure(curves()), tmp_path / "ours.png")
    theirs = tmp_path / "theirs.png"
    amount_figure(curves()).savefig(theirs, dpi=DPI)  # lays out again in a dry draw
    assert ours.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert ours.read_bytes() == theirs.read_bytes()
