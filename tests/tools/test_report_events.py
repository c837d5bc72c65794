"""report.py's figures mark a bag's robot losses and rejoins, and its refusals."""

from __future__ import annotations

import dataclasses

import pytest
from fodiff_bringup import report_figures
from fodiff_bringup.report_inputs import load_bag
from fodiff_ros.events import NO_ROBOT, EventKind, RunEventData
from fodiff_ros.graph import COORDINATOR_NODE, FIELD_NODE, spray_topic
from tools_support import Recorded

pytestmark = pytest.mark.ros


def test_metric_figures_mark_losses_rejoins_and_refusals(recorded: Recorded) -> None:
    events = (
        RunEventData(EventKind.LOST, FIELD_NODE, 1, 250),
        RunEventData(EventKind.LOST, COORDINATOR_NODE, 1, 251),  # the field's view is drawn
        RunEventData(EventKind.REJOINED, FIELD_NODE, 1, 400),
        RunEventData(EventKind.REFUSED, FIELD_NODE, NO_ROBOT, 300, spray_topic(0), 3),
    )
    series = dataclasses.replace(load_bag(recorded.bag), events=events)
    figure = report_figures.metric_figure([series], "amount")
    axes = figure.axes[0]
    dt = recorded.scenario.field.dt
    vertical = sorted(
        line.get_xdata()[0] for line in axes.get_lines() if len(set(line.get_xdata())) == 1
    )
    assert vertical == pytest.approx([250 * dt, 300 * dt, 400 * dt])  # lost, refused, rejoined
    assert sorted(text.get_text() for text in axes.texts) == ["robot 1 lost", "robot 1 rejoined"]
    assert any("messages refused" in text.get_text() for text in axes.get_legend().get_texts())
