"""foxglove/fodiff.json: a Foxglove layout whose panels show topics and fields the graph has."""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Iterator
from typing import Any

from fodiff_ros.graph import graph_topics
from fodiff_ros.wire import rosbags_class
from fodiff_testing.processes import ROOT

LAYOUT = ROOT / "foxglove" / "fodiff.json"
ROBOTS = 4  # the presets'


def panel_ids(tree: Any) -> Iterator[str]:
    """The panel ids of a layout's mosaic tree (leaves are ids, nodes split in two)."""
    if isinstance(tree, str):
        yield tree
    else:
        yield from panel_ids(tree["first"])
        yield from panel_ids(tree["second"])


def test_every_panel_of_the_layout_is_configured_and_every_one_configured_is_shown() -> None:
    layout = json.loads(LAYOUT.read_text(encoding="utf-8"))
    shown = list(panel_ids(layout["layout"]))
    assert sorted(shown) == sorted(layout["configById"])
    assert {panel.split("!")[0] for panel in shown} == {"Image", "3D", "Plot"}


def test_the_layout_shows_graph_topics_and_plots_fields_of_their_messages() -> None:
    layout = json.loads(LAYOUT.read_text(encoding="utf-8"))["configById"]
    topics = graph_topics(ROBOTS)
    assert topics[layout["Image!fodiff-field"]["imageMode"]["imageTopic"]].type_name == (
        "sensor_msgs/msg/Image"
    )
    (markers,) = layout["3D!fodiff-coverage"]["topics"]
    assert topics[markers].type_name == "visualization_msgs/msg/MarkerArray"
    plotted = [
        path["value"]
        for panel, config in layout.items()
        if panel.startswith("Plot!")
        for path in config["paths"]
    ]
    assert "/field/state.amount" in plotted
    assert {f"/actuator_{i}/spray.rate" for i in range(ROBOTS)} <= set(plotted)
    for path in plotted:
        topic, _, name = path.partition(".")
        message = rosbags_class(topics[topic].type_name)
        fields = {field.name: field for field in dataclasses.fields(message)}
        assert name in fields, path
        assert fields[name].type in ("float", float), path  # a number the plot can draw
