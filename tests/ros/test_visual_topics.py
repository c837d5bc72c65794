"""field/image and coverage/markers: what they show, and that nobody's absence costs a build.

They are checked against the lockstep messages of the same step in the bag of the run
(FieldState, CoverageState, ActuatorState), the way RViz or Foxglove would show them.
"""

from __future__ import annotations

from collections import defaultdict
from typing import Any

import numpy as np
import pytest
from fodiff_bringup.bag import messages
from fodiff_bringup.launch import run_in_process
from fodiff_coordinator.markers import TRAIL_EVERY
from fodiff_ros.graph import (
    CLOCK_TOPIC,
    COVERAGE_MARKERS_TOPIC,
    COVERAGE_STATE_TOPIC,
    FIELD_IMAGE_TOPIC,
    FIELD_STATE_TOPIC,
    actuator_state_topic,
    graph_topics,
)
from fodiff_ros.qos import LATEST
from fodiff_testing.runs import short
from rclpy.context import Context
from rclpy.node import Node
from sensor_msgs.msg import Image
from visualization_msgs.msg import Marker, MarkerArray

# the module's recorded run is made once, on one xdist worker
pytestmark = [pytest.mark.ros, pytest.mark.xdist_group("visual_topics")]

ROBOTS = range(4)
IMAGE_EVERY = 50  # the field's default image_every
SENSORS = 29  # per row and per column (nx = ny = 30)


def _stamp(message: Any) -> int:
    """Simulated time of ``message`` in ns (a MarkerArray's: its first marker's)."""
    header = message.markers[0].header if isinstance(message, MarkerArray) else message.header
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[int, Any]]:
    """The graph's messages in a short static run's bag: topic -> stamp (ns) -> message."""
    bag = tmp_path_factory.mktemp("visual") / "bag"
    outcome = run_in_process(short("static"), bag=bag, wall_timeout=120.0)
    assert outcome.complete, outcome.failures
    wanted = set(graph_topics(len(ROBOTS))) - {CLOCK_TOPIC}
    by_topic: dict[str, dict[int, Any]] = defaultdict(dict)
    for topic, _, message in messages(bag):
        if topic in wanted:
            by_topic[topic][_stamp(message)] = message
    return by_topic


def test_field_image_is_the_field_states_sensors_as_a_32fc1_image(
    recorded: dict[str, dict[int, Any]],
) -> None:
    fields = recorded[FIELD_STATE_TOPIC]
    images = recorded[FIELD_IMAGE_TOPIC]
    steps = sorted(fields[stamp].step for stamp in images)
    assert len(steps) >= 2  # the newest frame matters (LATEST QoS): some may be superseded
    assert all(step % IMAGE_EVERY == 0 for step in steps)
    for stamp, image in images.items():
        field = fields[stamp]
        assert image.header.frame_id == "map"
        assert image.encoding == "32FC1"
        assert (image.height, image.width) == (SENSORS, SENSORS)
        assert (image.step, image.is_bigendian) == (4 * SENSORS, 0)
        pixels = np.frombuffer(bytes(image.data), dtype="<f4")
        # phi in density units, as FieldState carries it, row 0 = the lowest sensor row
        concentration = np.asarray(field.concentration, dtype=np.float64)
        assert np.array_equal(pixels, concentration.astype(np.float32))
        assert (pixels.max() > 0) == (field.step > 0)  # the source is on from t > 0


def test_coverage_markers_show_each_robots_cell_position_centroid_and_trajectory(
    recorded: dict[str, dict[int, Any]],
) -> None:
    coverage = recorded[COVERAGE_STATE_TOPIC]
    states = {i: recorded[actuator_state_topic(i)] for i in ROBOTS}
    arrays = recorded[COVERAGE_MARKERS_TOPIC]
    assert len(arrays) >= 2
    for stamp, array in arrays.items():
        cells = {cell.robot_id: cell for cell in coverage[stamp].cells}
        assert sorted(cells) == list(ROBOTS)
        shown: dict[tuple[str, int], Marker] = {(m.ns, m.id): m for m in array.markers}
        assert len(shown) == len(array.markers) == 4 * len(ROBOTS)
        dt_ns = 4_000_000  # the static scenario's dt = 4 ms
        # the trail: where the robot stood every TRAIL_EVERY steps, then where it stands now
        trail_stamps = list(range(0, stamp + 1, TRAIL_EVERY * dt_ns))
        if trail_stamps[-1] != stamp:
            trail_stamps.append(stamp)
        for robot_id, cell in cells.items():
            outline = shown["cells", robot_id]
            assert outline.type == Marker.LINE_STRIP
            corners = np.asarray(cell.polygon).reshape(-1, 2)
            assert len(corners) >= 3
            points = [(p.x, p.y) for p in outline.points]
            assert points == [*map(tuple, corners.tolist()), tuple(corners[0])]  # closed
            centroid = shown["centroids", robot_id]
            assert centroid.type == Marker.SPHERE
            position = centroid.pose.position
            assert (position.x, position.y) == (cell.centroid.x, cell.centroid.y)
            robot = shown["robots", robot_id]
            assert robot.type == Marker.SPHERE
            at = states[robot_id][stamp].position  # where the robot stood at that step
            assert (robot.pose.position.x, robot.pose.position.y) == (at.x, at.y)
            trajectory = shown["trajectories", robot_id]
            assert trajectory.type == Marker.LINE_STRIP
            visited = [states[robot_id][at].position for at in trail_stamps]
            assert [(p.x, p.y) for p in trajectory.points] == [(q.x, q.y) for q in visited]
            for marker in (outline, centroid, robot, trajectory):
                assert (marker.header.frame_id, _stamp(MarkerArray(markers=[marker]))) == (
                    "map",
                    stamp,
                )


class _Viewer(Node):
    """Subscribes to field/image and coverage/markers, as RViz would, and counts them."""

    def __init__(self, context: Context) -> None:
        super().__init__("viewer", context=context)
        self.received = {FIELD_IMAGE_TOPIC: 0, COVERAGE_MARKERS_TOPIC: 0}
        self.create_subscription(Image, FIELD_IMAGE_TOPIC, self._count(FIELD_IMAGE_TOPIC), LATEST)
        self.create_subscription(
            MarkerArray, COVERAGE_MARKERS_TOPIC, self._count(COVERAGE_MARKERS_TOPIC), LATEST
        )

    def _count(self, topic: str) -> Any:
        def count(_: Any) -> None:
            self.received[topic] += 1

        return count


@pytest.mark.parametrize("watched", [False, True], ids=["nobody watches", "a viewer"])
@pytest.mark.parametrize("intra_process", [True, False], ids=["local bus", "dds"])
def test_image_and_markers_are_built_only_for_a_subscriber(
    watched: bool, intra_process: bool
) -> None:
    graph: dict[str, Any] = {}
    viewers: list[_Viewer] = []

    def viewer(context: Context) -> list[Node]:
        viewers.append(_Viewer(context))
        return viewers

    outcome = run_in_process(
        short("static"),
        wall_timeout=120.0,
        intra_process=intra_process,
        extra_nodes=viewer if watched else None,
        on_built=lambda nodes: graph.update((node.get_name(), node) for node in nodes),
    )
    assert outcome.complete, outcome.failures
    images = graph["field"].sent[FIELD_IMAGE_TOPIC]  # messages built and published
    markers = graph["coordinator"].sent[COVERAGE_MARKERS_TOPIC]
    if not watched:
        assert (images, markers) == (0, 0)
        return
    # one image every IMAGE_EVERY steps, markers every coverage period, of steps 0..350
    scenario = short("static")
    assert images == scenario.n_steps // IMAGE_EVERY + 1
    assert markers == scenario.n_steps // scenario.cvt_steps + 1
    assert viewers[0].received[FIELD_IMAGE_TOPIC] >= 1
    assert viewers[0].received[COVERAGE_MARKERS_TOPIC] >= 1
