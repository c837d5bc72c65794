"""The initial concentration phi(x, y, 0) of eq. (10): an expression of x and y, or a .npy file.

The expression is parsed with :mod:`ast` and evaluated node by node on the grid's nodes,
allowing only numbers, ``x``, ``y``, ``pi``, ``e``, ``+ - * / **`` and the numpy functions
of :data:`FUNCTIONS`: nothing else is ever evaluated. Numbers are float64 from the start, so
``9**9**9`` overflows to inf (refused as non-finite) instead of running for ever.
"""

from __future__ import annotations

import ast
import operator
from collections.abc import Callable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from fodiff_core.errors import ParameterError, check_finite_array
from fodiff_core.pde.grid import Grid

FloatArray = npt.NDArray[np.float64]

FUNCTIONS: Mapping[str, Callable[[Any], Any]] = MappingProxyType(
    {
        "abs": np.abs,
        "arctan": np.arctan,
        "cos": np.cos,
        "cosh": np.cosh,
        "exp": np.exp,
        "log": np.log,
        "sin": np.sin,
        "sinh": np.sinh,
        "sqrt": np.sqrt,
        "tan": np.tan,
        "tanh": np.tanh,
    }
)
"""The functions an initial-field expression may call, one argument each."""

_CONSTANTS: Mapping[str, float] = MappingProxyType({"pi": np.pi, "e": np.e})
_BINARY: Mapping[type[ast.operator], Callable[[Any, Any], Any]] = MappingProxyType(
    {
        ast.Add: operator.add,
        ast.Sub: operator.sub,
        ast.Mult: operator.mul,
        ast.Div: operator.truediv,
        ast.Pow: operator.pow,
    }
)
_UNARY: Mapping[type[ast.unaryop], Callable[[Any], Any]] = MappingProxyType(
    {ast.UAdd: operator.pos, ast.USub: operator.neg}
)
_ALLOWED = "numbers, x, y, pi, e, + - * / **, parentheses and the functions " + ", ".join(
    sorted(FUNCTIONS)
)


def is_file(text: str) -> bool:
    """True if ``text`` names a ``.npy`` file rather than an expression."""
    return text.strip().endswith(".npy")


def initial_field(text: str, grid: Grid, *, key: str, nonnegative: bool) -> FloatArray:
    """phi at t = 0 on the nodes of ``grid``, shape ``grid.shape`` (indexed ``[j, i]``).

    Args:
        text: An expression of ``x`` and ``y`` (e.g. ``exp(-((x-0.5)**2+(y-0.5)**2)/0.01)``),
            or the path of a ``.npy`` file holding a float array of shape ``grid.shape``.
        grid: The PDE grid.
        key: The parameter named in errors (``field.initial``).
        nonnegative: Refuse negative values (a model that clips phi at 0).

    Raises:
        ParameterError: naming ``key``: an expression that does not parse or uses anything
            outside the allowed set, a file that cannot be read, or holds no float array of
            the grid's shape, non-finite values, or negative ones when ``nonnegative``.
    """
    if is_file(text):
        values = _load(Path(text.strip()), grid, key)
    else:
        xx, yy = np.meshgrid(grid.x(), grid.y())
        with np.errstate(all="ignore"):
            result = _evaluate(_parse(text, key), {"x": xx, "y": yy}, key)
        values = np.broadcast_to(np.asarray(result, dtype=np.float64), grid.shape).copy()
    check_finite_array(key, values, "finite reals")
    if nonnegative and (values < 0.0).any():
        index = tuple(int(i) for i in np.argwhere(values < 0.0)[0])
        raise ParameterError(
            f"{key} has the negative value {float(values[index])!r} at node [j, i] = {index}; "
            "allowed: phi >= 0 (field.clip_negative is true: set it to false for a signed field)"
        )
    return values


def _load(path: Path, grid: Grid, key: str) -> FloatArray:
    try:
        values = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as err:
        raise ParameterError(f"{key} = {str(path)!r} cannot be read as a .npy file: {err}") from err
    if not isinstance(values, np.ndarray) or not np.issubdtype(values.dtype, np.number):
        raise ParameterError(f"{key} = {str(path)!r} holds no numeric array")
    if np.iscomplexobj(values):
        raise ParameterError(f"{key} = {str(path)!r} holds complex values; allowed: reals")
    if values.shape != grid.shape:
        raise ParameterError(
            f"{key} = {str(path)!r} has shape {values.shape}; allowed shape {grid.shape} "
            f"(field.ny + 1, field.nx + 1), indexed [j, i] at (x, y) = (i / nx, j / ny)"
        )
    return values.astype(np.float64)


def _parse(text: str, key: str) -> ast.expr:
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as err:
        raise ParameterError(
            f"{key} = {text!r} is neither a .npy path nor an expression of x and y: {err}"
        ) from err
    return tree.body


def _evaluate(node: ast.expr, names: Mapping[str, FloatArray], key: str) -> Any:
    """Evaluate an allowed node; refuse any other, naming it."""
    value = node.value if isinstance(node, ast.Constant) else None
    if isinstance(value, int | float) and not isinstance(value, bool):
        return np.float64(value)
    if isinstance(node, ast.Name) and node.id in names:
        return names[node.id]
    if isinstance(node, ast.Name) and node.id in _CONSTANTS:
        return np.float64(_CONSTANTS[node.id])
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left = _evaluate(node.left, names, key)
        return _BINARY[type(node.op)](left, _evaluate(node.right, names, key))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_evaluate(node.operand, names, key))
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in FUNCTIONS
        and len(node.args) == 1
        and not node.keywords
    ):
        return FUNCTIONS[node.func.id](_evaluate(node.args[0], names, key))
    raise ParameterError(
        f"{key}: {ast.unparse(node)!r} is not allowed in an initial-field expression; "
        f"allowed: {_ALLOWED}"
    )
