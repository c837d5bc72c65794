"""The ``motion.law`` and ``spray.law`` keys: a law's name, its parameters, a user's class.

A law is a built-in name (``fopi``, ``pi``, ``p``; ``fodiff_core.control.laws`` holds what
they compute) or ``module.path:ClassName``, a class of a module Python imports (one on
``PYTHONPATH``) with the interface of docs/core_api.md ("Control laws"). ``check_law``
imports such a class and checks it when the scenario is made, so that a bad one stops the
run at start with an error naming the key and the reason. This module imports no numerics:
reading a scenario stays cheap.
"""

from __future__ import annotations

import difflib
import importlib
import inspect
import math
from dataclasses import dataclass
from typing import Any

from fodiff_core.errors import ParameterError


@dataclass(frozen=True)
class LawKind:
    """A kind of law: its scenario section, the method stepped, its inputs, its output.

    Attributes:
        section: ``motion`` or ``spray``: the keys are ``<section>.law``, ``.law_params``.
        method: The method called each step.
        inputs: That method's arguments, in order.
        columns: The output's shape after the rows: ``(2,)`` for forces, ``()`` for rates.
        built_ins: The built-in laws' names.
    """

    section: str
    method: str
    inputs: tuple[str, ...]
    columns: tuple[int, ...]
    built_ins: tuple[str, ...]

    @property
    def key(self) -> str:
        """The key naming the law."""
        return f"{self.section}.law"

    @property
    def params_key(self) -> str:
        """The key holding the law's own parameters."""
        return f"{self.section}.law_params"


#: The built-in laws' names (``fodiff_core.control.laws`` holds what they compute).
FOPI, PI, P = "fopi", "pi", "p"
BUILT_IN_LAWS = (FOPI, PI, P)

MOTION_KIND = LawKind("motion", "force", ("positions", "centroids", "masses"), (2,), BUILT_IN_LAWS)
SPRAY_KIND = LawKind("spray", "rate", ("means",), (), BUILT_IN_LAWS)


def check_law_params(law: Any, value: Any) -> tuple[tuple[str, float], ...]:
    """Return a control law's own parameters as ``(identifier, finite float)`` pairs, each
    name once, or raise ParameterError (also when the law's name ``law`` is no string)."""
    if not isinstance(law, str):
        raise ParameterError(f"law = {law!r} is not a law's name")
    name = "law_params"
    pairs = tuple(value) if isinstance(value, (tuple, list)) else None
    if pairs is None or not all(isinstance(pair, tuple) and len(pair) == 2 for pair in pairs):
        raise ParameterError(f"{name} = {value!r} is not (name, value) pairs")
    names = [pair[0] for pair in pairs]
    for key, number in pairs:
        if not (isinstance(key, str) and key.isidentifier()):
            raise ParameterError(f"{name}: {key!r} is not a parameter name (a Python identifier)")
        if isinstance(number, bool) or not isinstance(number, (int, float)):
            raise ParameterError(f"{name}: {key} = {number!r} is not a real number")
        if not math.isfinite(number):
            raise ParameterError(f"{name}: {key} = {number!r} is not finite")
        if names.count(key) > 1:
            raise ParameterError(f"{name}: {key!r} is given {names.count(key)} times")
    return tuple((key, float(number)) for key, number in pairs)


def parse_law_params(key: str, text: str) -> tuple[tuple[str, float], ...]:
    """The pairs of ``text``, ``'name=value, name=value'`` (numbers; empty: none).

    Raises:
        ParameterError: naming ``key``: an item not ``name=value``, a name that is not a
            Python identifier, a value that is not a finite number, a name given twice.
    """
    pairs: list[tuple[str, Any]] = []
    for item in filter(None, (part.strip() for part in text.split(","))):
        name, equals, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            number = None
        if not equals or number is None:
            raise ParameterError(
                f"{key} = {text!r}: {item!r} is not 'name=number'; write e.g. 'limit=0.5, gain=2.0'"
            )
        pairs.append((name.strip(), number))
    try:
        return check_law_params("law", pairs)
    except ParameterError as err:
        raise ParameterError(f"{key} = {text!r}: {err}") from err


def law_class(kind: LawKind, name: str) -> type:
    """Import the class ``name`` (``module.path:ClassName``) and check its step method.

    Raises:
        ParameterError: naming ``<section>.law`` and why: ``name`` is neither a built-in law
            nor ``module.path:ClassName``, the module does not load, it has no such class,
            or the class has no method ``kind.method`` taking ``kind.inputs``.
    """
    module_name, colon, class_name = name.partition(":")
    if not (colon and module_name and class_name.isidentifier()):
        close = difflib.get_close_matches(name, kind.built_ins, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ParameterError(
            f"{kind.key} = {name!r} is neither a built-in law "
            f"({', '.join(map(repr, kind.built_ins))}) nor 'module.path:ClassName'{hint}"
        )
    try:
        module = importlib.import_module(module_name)
    except Exception as err:  # whatever the module raises while it loads
        raise ParameterError(
            f"{kind.key} = {name!r}: module {module_name!r} does not load "
            f"({type(err).__name__}: {err}); it must be importable, e.g. from PYTHONPATH"
        ) from err
    law = getattr(module, class_name, None)
    if not isinstance(law, type):
        found = "has no" if law is None else "has no class, but an object of type"
        what = class_name if law is None else type(law).__name__
        raise ParameterError(f"{kind.key} = {name!r}: module {module_name!r} {found} {what!r}")
    signature = f"{kind.method}({', '.join(kind.inputs)})"
    method = getattr(law, kind.method, None)
    if not callable(method):
        raise ParameterError(
            f"{kind.key} = {name!r}: class {class_name} lacks the {kind.section} law's "
            f"method {signature}"
        )
    try:
        inspect.signature(method).bind(None, *kind.inputs)  # self, then the inputs
    except TypeError as err:
        raise ParameterError(
            f"{kind.key} = {name!r}: {class_name}.{kind.method} cannot be called as "
            f"{signature}: {err}"
        ) from err
    return law


def check_law(kind: LawKind, name: str, params: tuple[tuple[str, float], ...]) -> type | None:
    """Refuse a law that cannot be built: see ``law_class``, and its constructor must take
    ``(gains, dt, robots, **params)``; a built-in law takes no ``params``. Return the user's
    class (None for a built-in law).

    Raises:
        ParameterError: naming ``<section>.law`` or ``<section>.law_params``, and why.
    """
    given = ", ".join(f"{key}={value!r}" for key, value in params)
    if name in kind.built_ins:
        if params:
            raise ParameterError(
                f"{kind.params_key} = {given!r}: the built-in {kind.key} {name!r} takes no "
                "parameters; leave it empty"
            )
        return None
    law = law_class(kind, name)
    try:
        inspect.signature(law).bind("gains", 1.0, 1, **dict(params))
    except TypeError as err:
        raise ParameterError(
            f"{kind.key} = {name!r} with {kind.params_key} = {given!r}: the constructor "
            f"{law.__name__}{inspect.signature(law)} cannot be called as "
            f"{law.__name__}(gains, dt, robots, **{kind.params_key}): {err}"
        ) from err
    return law
