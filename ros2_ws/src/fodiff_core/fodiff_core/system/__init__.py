"""The step objects the ROS nodes and the headless driver share (docs/architecture.md).

``FieldStep`` (field node), ``CoordinatorStep`` (coordinator node) and ``ActuatorStep`` (one
per actuator node; in one process the actuator nodes share a ``SharedBatch``, a row each)
exchange only the plain snapshots of ``snapshots``, which mirror the fodiff_msgs messages
field for field.
"""

from fodiff_core.system.actuator_step import ActuatorBatch, ActuatorStep
from fodiff_core.system.builders import (
    HISTORIES,
    SOURCES,
    check_sources_in_square,
    field_model,
    point_sources,
    robot_params,
    sensor_area,
)
from fodiff_core.system.coordinator_step import CoordinatorStep, Partition
from fodiff_core.system.field_step import FieldStep
from fodiff_core.system.rejoin import RejoinedActuator, RejoinWatch, rejoin_step
from fodiff_core.system.shared_batch import ActuatorCore, BatchRow, SharedBatch
from fodiff_core.system.snapshots import (
    ActuatorSnapshot,
    CellPolygons,
    CellReport,
    CoverageSnapshot,
    FieldSnapshot,
    SprayCommandData,
)

__all__ = [
    "HISTORIES",
    "SOURCES",
    "ActuatorBatch",
    "ActuatorCore",
    "ActuatorSnapshot",
    "ActuatorStep",
    "BatchRow",
    "CellPolygons",
    "CellReport",
    "CoordinatorStep",
    "CoverageSnapshot",
    "FieldSnapshot",
    "FieldStep",
    "Partition",
    "RejoinWatch",
    "RejoinedActuator",
    "SharedBatch",
    "SprayCommandData",
    "check_sources_in_square",
    "field_model",
    "point_sources",
    "rejoin_step",
    "robot_params",
    "sensor_area",
]
