"""Any rclpy message as YAML text in the shape ``ros2 topic echo`` prints.

Fields come in declaration order (the message class's ``get_fields_and_field_types()``),
nested messages (``builtin_interfaces/Time`` included, as ``sec``/``nanosec``) become nested
mappings, sequences become YAML block lists; sequences and strings longer than
``truncate_length`` are cut there and end with a ``'...'`` item (strings with ``...``). With
``no_arr`` every sequence is replaced by a one-line summary of its type and length. Used both
for live topics (``echo``) and for messages read from a bag.
"""

from __future__ import annotations

import array
import sys
from typing import Any

import numpy as np
import yaml
from rosidl_parser import definition

DEFAULT_TRUNCATE_LENGTH = 128  # ros2 topic echo's default
SEPARATOR = "---"

_SEQUENCES = (list, tuple, array.array, np.ndarray)


def _type_name(kind: Any) -> str:
    """The element type's name as ros2 echo's summaries spell it."""
    if isinstance(kind, definition.BasicType):
        return str(kind.typename)
    if isinstance(kind, definition.AbstractWString):
        return "wstring"
    if isinstance(kind, definition.AbstractString):
        return "string"
    if isinstance(kind, definition.NamespacedType):
        return "/".join(kind.namespaced_name())
    if isinstance(kind, definition.NamedType):
        return str(kind.name)
    return "unknown"


def sequence_summary(value: Any, kind: Any) -> str:
    """``--no-arr`` text of a sequence field of rosidl type ``kind``."""
    element = _type_name(getattr(kind, "value_type", None))
    if isinstance(kind, definition.Array):
        return f"<array type: {element}[{kind.size}]>"
    if isinstance(kind, definition.BoundedSequence):
        return f"<sequence type: {element}[{kind.maximum_size}], length: {len(value)}>"
    if isinstance(kind, definition.UnboundedSequence):
        return f"<sequence type: {element}, length: {len(value)}>"
    return "unknown"


def _cut_text(text: str, truncate_length: int | None) -> str:
    if truncate_length is not None and len(text) > truncate_length:
        return text[:truncate_length] + "..."
    return text


def _plain(value: Any, kind: Any, truncate_length: int | None, no_arr: bool) -> Any:
    """``value`` as plain Python data (dict, list, str, int, float, bool)."""
    if isinstance(value, (bytes, str)):
        text = value if isinstance(value, str) else "".join(chr(byte) for byte in value)
        return _cut_text(text, truncate_length)
    if isinstance(value, _SEQUENCES):
        if no_arr and kind is not None:
            return sequence_summary(value, kind)
        cut = truncate_length is not None and len(value) > truncate_length
        items = [
            _plain(item, None, truncate_length, no_arr)
            for item in (value[:truncate_length] if cut else value)
        ]
        return [*items, "..."] if cut else items
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (bool, int, float)):
        return value
    return message_fields(value, truncate_length=truncate_length, no_arr=no_arr)


def message_fields(
    message: Any, *, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH, no_arr: bool = False
) -> dict[str, Any]:
    """The message's fields, in declaration order, as nested plain data."""
    names = message.get_fields_and_field_types().keys()
    return {
        name: _plain(getattr(message, name), kind, truncate_length, no_arr)
        for name, kind in zip(names, message.SLOT_TYPES, strict=True)
    }


def message_to_yaml(
    message: Any, *, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH, no_arr: bool = False
) -> str:
    """The message as block-style YAML (ends with a newline), as ros2 topic echo shows it.

    Args:
        message: Any rclpy message instance.
        truncate_length: Longest sequence or string shown whole; None shows everything.
        no_arr: Replace every sequence by a summary of its type and length.
    """
    text: str = yaml.safe_dump(
        message_fields(message, truncate_length=truncate_length, no_arr=no_arr),
        sort_keys=False,
        default_flow_style=False,
        allow_unicode=True,
        width=sys.maxsize,
    )
    return text


def echo_text(
    message: Any, *, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH, no_arr: bool = False
) -> str:
    """One message as ros2 topic echo prints it: its YAML, then a line ``---``."""
    body = message_to_yaml(message, truncate_length=truncate_length, no_arr=no_arr)
    return f"{body}{SEPARATOR}\n"
