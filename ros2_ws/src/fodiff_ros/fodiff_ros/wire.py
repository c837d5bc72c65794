"""The lockstep messages as CDR bytes, made and read by rosbags' serde instead of rclpy's.

rclpy turns each message it sends or takes into objects of the rosidl Python classes, field
by field through Python properties, and each subscriber decodes its own copy: a large share
of a step between processes (benchmarks/README.md). The lockstep topics therefore publish
bytes that rosbags serialises from its light dataclasses, and their subscriptions take raw
bytes that rosbags deserialises. The bytes on the wire are the same CDR of the same
fodiff_msgs types, so ``ros2 topic echo``, bags and nodes that use rclpy's classes
interoperate unchanged.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

from ament_index_python.packages import get_package_share_directory
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from fodiff_ros.errors import MessageError

# A message object of a fodiff_msgs type: rosbags' dataclass as decoded from the wire, or
# rclpy's rosidl class; both have the same fields, which is all the conversions read.
Message = Any


@cache
def fodiff_typestore() -> Typestore:
    """The Kilted typestore plus the fodiff_msgs definitions installed with the workspace."""
    store = get_typestore(Stores.ROS2_KILTED)
    definitions: dict[str, Any] = {}
    for path in sorted(Path(get_package_share_directory("fodiff_msgs"), "msg").glob("*.msg")):
        definitions.update(
            get_types_from_msg(path.read_text(encoding="utf-8"), f"fodiff_msgs/msg/{path.stem}")
        )
    store.register(definitions)
    return store


def rosbags_class(name: str) -> Any:
    """rosbags' dataclass of the type ``name`` (e.g. ``"fodiff_msgs/msg/FieldState"``)."""
    return fodiff_typestore().types[name]


def type_name(message_type: type) -> str:
    """The ROS name ``package/msg/Name`` of a rosidl message class."""
    return f"{message_type.__module__.split('.')[0]}/msg/{message_type.__name__}"


def encode(message: Message) -> bytes:
    """The CDR bytes of one of rosbags' message objects."""
    return bytes(fodiff_typestore().serialize_cdr(message, message.__msgtype__))


def decode(data: bytes, name: str) -> Message:
    """The message of type ``name`` that the CDR bytes ``data`` hold.

    Raises:
        MessageError: ``data`` is not a message of that type (too short, a sequence longer
            than the bytes, a string that is not UTF-8, ...).
    """
    try:
        return fodiff_typestore().deserialize_cdr(data, name)
    except Exception as err:  # any byte string may arrive: every fault is a reject
        raise MessageError(f"{len(data)} bytes are not a {name}: {err!r}") from err
