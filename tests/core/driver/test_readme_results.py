"""The README's "Results against the paper" table, pinned: fodiff's rows of the static scenario.

The README prints each amount rounded to two decimals, so every value here must lie within
half a unit of the last place (0.005) of the printed one. A change of the numerics that moves
a row beyond that must change the README too.
"""

import pytest
from fodiff_core.driver import paper_table, run
from fodiff_core.scenario import preset

README_TOLERANCE = 0.005  # the table's rounding, absolute

# amount at t = 1, 2, ..., 6 s, as the README's table prints it
README_ROWS = {
    "static_uncontrolled": [8.09, 4.84, 2.36, 1.06, 0.46, 0.19],
    "static": [8.09, 4.15, 1.28, 0.14, 0.01, 0.01],  # FO-PI control
}


@pytest.mark.parametrize("name", sorted(README_ROWS))
def test_the_readme_table_row_is_what_the_driver_gives(name: str) -> None:
    rows = paper_table(run(preset(name)))
    assert [row.t for row in rows] == pytest.approx([1, 2, 3, 4, 5, 6], abs=1e-12)
    assert [row.amount for row in rows] == pytest.approx(README_ROWS[name], abs=README_TOLERANCE)
