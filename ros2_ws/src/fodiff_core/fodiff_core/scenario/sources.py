"""The scenario's point sources: the one of ``source.*`` and the list ``source.extra``.

``source.extra`` is one string parameter (ROS 2 parameters hold no list of maps) holding a
YAML list of maps, each with the keys of ``source.*`` but ``extra``: ``kind`` (``static`` or
``moving``), ``amplitude``, ``rate``, ``x``, ``y``, ``cx``, ``cy``, ``radius``, ``period``;
a key left out takes ``source.*``'s default. For example::

    extra: "[{kind: static, x: 0.2, y: 0.7, amplitude: 10.0},
             {kind: moving, cx: 0.5, cy: 0.5, radius: 0.2, period: 8.0, rate: 0.0}]"
"""

from __future__ import annotations

import dataclasses
import difflib
from typing import Any

from fodiff_core.errors import ParameterError
from fodiff_core.scenario.params import ParamSpec, walk

_ITEM_KINDS = ("static", "moving")


def extra_source_items(text: str, base: Any) -> tuple[dict[str, Any], ...]:
    """The validated items of ``source.extra``: for each, the changes to ``base``'s defaults.

    Args:
        text: The parameter's value.
        base: A default ``SourceSettings`` (its specs give each item key's type and range).

    Raises:
        ParameterError: naming ``source.extra`` (not YAML, not a list of maps) or the item's
            key, e.g. ``source.extra[1].x`` (unknown key, wrong type, out of range).
    """
    if not text.strip():
        return ()
    import yaml  # noqa: PLC0415 (slow import; a scenario without extra sources needs none)

    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ParameterError(f"source.extra = {text!r} is not YAML: {err}") from err
    if not isinstance(document, list) or not all(isinstance(item, dict) for item in document):
        raise ParameterError(
            f"source.extra = {text!r} is not a YAML list of maps, e.g. "
            "'[{kind: static, x: 0.2, y: 0.7}, {kind: moving, cx: 0.5, radius: 0.2}]'"
        )
    specs = {spec.name: spec for spec, _ in walk(base) if spec.name != "extra"}
    return tuple(_item(number, item, specs) for number, item in enumerate(document))


def _item(number: int, item: dict[Any, Any], specs: dict[str, ParamSpec]) -> dict[str, Any]:
    prefix = f"source.extra[{number}]"
    values: dict[str, Any] = {}
    for key, value in item.items():
        if key not in specs:
            close = difflib.get_close_matches(str(key), specs, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ParameterError(f"{prefix}: unknown key {key!r}{hint}; allowed {', '.join(specs)}")
        spec = dataclasses.replace(specs[key], name=f"{prefix}.{key}")
        if key == "kind":
            spec = dataclasses.replace(spec, choices=_ITEM_KINDS)
        values[key] = spec.check(value, strict=False)
    return values
