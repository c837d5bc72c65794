"""Read and write scenarios as ROS 2 parameter files (``/**: ros__parameters: ...``).

The file holds one top-level key (``/**`` or a node name) whose ``ros__parameters`` map is
nested; it is flattened to dotted names exactly as ROS 2 does, then validated by
:meth:`Scenario.from_parameters`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from fodiff_core.errors import ParameterError
from fodiff_core.scenario.model import Scenario, parameter_specs
from fodiff_core.scenario.params import ParamValue
from fodiff_core.scenario.presets import PRESETS, preset

_INDENT = "  "


def load_scenario(source: str | Path) -> Scenario:
    """Return the preset named ``source``, or the scenario in the YAML file at ``source``.

    Raises:
        ParameterError: the file is not YAML or not a parameter file, or a key is unknown,
            of the wrong type or out of range (the message names the dotted key).
        FileNotFoundError: ``source`` is neither a preset nor an existing file.
    """
    if isinstance(source, str) and source in PRESETS:
        return preset(source)
    import yaml  # noqa: PLC0415 (slow import; presets need none)

    path = Path(source)
    if path.is_dir():
        raise ParameterError(f"{path} is a folder, not a parameter file")
    try:
        with path.open(encoding="utf-8") as stream:
            document = yaml.safe_load(stream)
    except (yaml.YAMLError, UnicodeDecodeError) as err:
        raise ParameterError(f"{path} is not a YAML parameter file: {err}") from err
    return Scenario.from_parameters(flat_parameters(document, str(path)))


def flat_parameters(document: Any, origin: str = "<yaml>") -> dict[str, Any]:
    """Return the dotted parameters of a parsed parameter file (one top-level node key)."""
    if not isinstance(document, dict) or len(document) != 1:
        raise ParameterError(
            f"{origin}: expected one top-level key ('/**' or a node name) holding 'ros__parameters'"
        )
    ((node, body),) = document.items()
    if not isinstance(body, dict) or set(body) != {"ros__parameters"}:
        raise ParameterError(f"{origin}: key {node!r} must hold exactly 'ros__parameters'")
    flat: dict[str, Any] = {}
    _flatten(body["ros__parameters"], "", flat, origin)
    return flat


def _flatten(node: Any, prefix: str, out: dict[str, Any], origin: str) -> None:
    if not isinstance(node, dict):
        raise ParameterError(f"{origin}: ros__parameters must be a mapping, got {node!r}")
    for key, value in node.items():
        if not isinstance(key, str):
            raise ParameterError(f"{origin}: parameter key {key!r} under {prefix!r} is not text")
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            _flatten(value, f"{name}.", out, origin)
        else:
            out[name] = value


def scenario_yaml(scenario: Scenario, node: str = "/**") -> str:
    """Return the scenario as a complete, commented ROS 2 parameter file."""
    specs = {spec.name: spec for spec in parameter_specs()}
    lines = [
        f"# fodiff scenario {scenario.run.name!r}: generated from fodiff_core.scenario.PRESETS",
        "# by fodiff_core.scenario.export_presets; edit the presets, not this file.",
        f"{node}:",
        f"{_INDENT}ros__parameters:",
    ]
    opened: list[str] = []
    for name, value in scenario.to_parameters().items():
        *path, leaf = name.split(".")
        common = 0
        while common < min(len(path), len(opened)) and path[common] == opened[common]:
            common += 1
        for depth in range(common, len(path)):
            lines.append(f"{_INDENT * (depth + 2)}{path[depth]}:")
        opened = path
        indent = _INDENT * (len(path) + 2)
        spec = specs[name]
        lines.append(f"{indent}{leaf}: {_format(value)}  # {spec.description}")
    return "\n".join(lines) + "\n"


def _format(value: ParamValue) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return _format_float(value)
    if isinstance(value, str):
        return json.dumps(value)
    return "[" + ", ".join(_format_float(item) for item in value) + "]"


def _format_float(value: float) -> str:
    """Shortest round-trip text that YAML (and ROS 2) reads back as the same float."""
    if not math.isfinite(value):
        raise ParameterError(f"cannot write the non-finite value {value!r}")
    text = repr(value)
    mantissa, _, exponent = text.partition("e")
    if "." not in mantissa:
        mantissa += ".0"
    return f"{mantissa}e{exponent}" if exponent else mantissa


def export_presets(directory: str | Path, *, overwrite: bool = False) -> list[Path]:
    """Write every preset to ``directory/<name>.yaml``; return the paths written.

    Raises:
        FileExistsError: a file exists and ``overwrite`` is False.
    """
    target = Path(directory)
    paths = [target / f"{name}.yaml" for name in PRESETS]
    existing = [str(path) for path in paths if path.exists()]
    if existing and not overwrite:
        raise FileExistsError(f"refusing to overwrite {', '.join(existing)}")
    for path, scenario in zip(paths, PRESETS.values(), strict=True):
        path.write_text(scenario_yaml(scenario), encoding="utf-8")
    return paths
