"""Build the fodiff nodes of a scenario, to spin in one process or to start as processes.

A scenario reaches every node as ROS parameters: in one process as parameter overrides, in
separate processes as the same YAML parameter file, so every layout builds the same core
objects from the same values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from fodiff_actuator import actuator_node
from fodiff_actuator.actuator_node import ActuatorNode
from fodiff_coordinator import coordinator_node
from fodiff_coordinator.coordinator_node import CoordinatorNode
from fodiff_core.scenario import ParamSpec, Scenario
from fodiff_core.system import SharedBatch
from fodiff_field import field_node
from fodiff_field.field_node import FieldNode
from fodiff_ros.local_bus import LocalBus
from fodiff_ros.lockstep_node import LockstepNode
from rclpy.context import Context
from rclpy.parameter import Parameter


def overrides(values: Mapping[str, Any]) -> list[Parameter[Any]]:
    """ROS parameters of a flat name -> value mapping (tuples become lists)."""
    return [
        Parameter(name, value=list(value) if isinstance(value, tuple) else value)
        for name, value in values.items()
    ]


def build_nodes(
    scenario: Scenario,
    context: Context | None = None,
    *,
    node_options: Mapping[str, Any] | None = None,
    robots: Sequence[int] | None = None,
    bus: LocalBus | None = None,
) -> list[LockstepNode]:
    """The field, the coordinator and one actuator per robot of ``scenario``.

    Args:
        scenario: What to run.
        context: The rclpy context the nodes live in (None: the default one).
        node_options: Extra node parameters given to every node (e.g. ``lockstep.timeout``);
            only the ones a node declares are used by it.
        robots: The robot ids to create actuators for (default: all of them).
        bus: The local bus the nodes exchange snapshots on (None: over DDS only); the
            actuators then share one ``SharedBatch``.
    """
    shared = overrides(scenario.to_parameters())
    batch = None if bus is None else SharedBatch(scenario)
    extra = dict(node_options or {})
    field = FieldNode(
        bus=bus,
        context=context,
        parameter_overrides=shared + overrides(_only(extra, field_node.OPTIONS)),
    )
    coordinator = CoordinatorNode(
        bus=bus,
        context=context,
        parameter_overrides=shared + overrides(_only(extra, coordinator_node.OPTIONS)),
    )
    actuators = [
        ActuatorNode(
            shared=batch,
            bus=bus,
            context=context,
            parameter_overrides=shared
            + overrides(_only(extra, actuator_node.OPTIONS))
            + overrides({"robot_id": robot_id, "duplicate_check": 0.0}),
        )
        for robot_id in (range(scenario.robots.count) if robots is None else robots)
    ]
    return [field, coordinator, *actuators]


def _only(values: Mapping[str, Any], specs: Sequence[ParamSpec]) -> dict[str, Any]:
    """The entries of ``values`` that name one of ``specs`` (a node's own parameters)."""
    names = {spec.name for spec in specs}
    return {name: value for name, value in values.items() if name in names}
