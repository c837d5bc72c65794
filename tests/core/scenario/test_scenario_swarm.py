"""scenario.swarm: robots started on a regular grid."""

from __future__ import annotations

import pytest
from fodiff_core.errors import ParameterError
from fodiff_core.scenario import preset, swarm


def test_four_robots_take_the_papers_two_by_two_layout() -> None:
    static = preset("static")
    robots = swarm(static, 4).robots
    assert robots.positions() == ((1 / 3, 1 / 3), (2 / 3, 1 / 3), (1 / 3, 2 / 3), (2 / 3, 2 / 3))
    # the defaults are the same points, rounded to 0.33 and 0.66 (numbered column by column)
    paper = sorted(static.robots.positions())
    assert [x for pair in sorted(robots.positions()) for x in pair] == pytest.approx(
        [x for pair in paper for x in pair], abs=0.01
    )


def test_robots_fill_the_grid_row_by_row() -> None:
    assert swarm(preset("static"), 64).robots.positions()[9] == (2 / 9, 2 / 9)
    five = swarm(preset("static"), 5).robots.positions()  # a 3 x 3 grid, first row and two
    assert five == ((0.25, 0.25), (0.5, 0.25), (0.75, 0.25), (0.25, 0.5), (0.5, 0.5))


def test_swarm_keeps_everything_but_the_robots() -> None:
    moving = preset("moving")
    assert swarm(moving, 16).source == moving.source
    assert swarm(moving, 16).robots.count == 16


@pytest.mark.parametrize("count", [0, 65])
def test_a_count_outside_the_schema_range_is_refused(count: int) -> None:
    with pytest.raises(ParameterError, match=rf"robots.count = {count} is outside the allowed"):
        swarm(preset("static"), count)
