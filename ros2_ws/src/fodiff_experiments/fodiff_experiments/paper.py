"""The paper's published numbers and claims (section 5) that the reproduction checks."""

from __future__ import annotations

from typing import NamedTuple


class PaperRow(NamedTuple):
    """A row of Tables 1-2: amount and state L2 norm with FO-PI control and without."""

    t: float
    amount: float
    norm: float
    amount_uncontrolled: float
    norm_uncontrolled: float


TABLES: dict[str, tuple[PaperRow, ...]] = {
    "static": (  # Table 1 (section 5.2)
        PaperRow(1.0, 8.40, 0.84, 8.40, 0.84),
        PaperRow(2.0, 3.25, 0.32, 4.80, 0.42),
        PaperRow(3.0, 0.40, 0.05, 2.30, 0.19),
        PaperRow(4.0, 0.01, 0.01, 1.00, 0.08),
        PaperRow(5.0, 0.00, 0.00, 0.45, 0.04),
        PaperRow(6.0, 0.00, 0.00, 0.20, 0.02),
    ),
    "moving": (  # Table 2 (section 5.3)
        PaperRow(1.0, 8.40, 0.84, 8.40, 0.84),
        PaperRow(2.0, 3.20, 0.26, 5.00, 0.40),
        PaperRow(3.0, 0.40, 0.08, 2.20, 0.16),
        PaperRow(4.0, 0.01, 0.01, 1.10, 0.08),
        PaperRow(5.0, 0.00, 0.00, 0.45, 0.02),
        PaperRow(6.0, 0.00, 0.00, 0.20, 0.01),
    ),
}

BEST_BETA = {"static": 0.9, "moving": 0.9}  # Figs. 2 and 7
BEST_GAMMA = {"static": 0.7, "moving": 0.5}  # Figs. 5 and 9
CHOSEN_HIR = {"static": 15.0, "moving": 10.0}  # Figs. 4 and 8: "larger is better"
STABLE_FROM = 0.4  # Remarks 5, 6: beta or gamma below 0.4 diverges
