"""Settings that fodiff's processes read from environment variables (FODIFF_SCHEDULING, ...)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from fodiff_core.errors import ParameterError


def environment_choice(environ: Mapping[str, str], variable: str, choices: Sequence[str]) -> str:
    """The value of ``variable`` in ``environ``, one of ``choices``; the first when unset.

    Raises:
        ParameterError: the variable holds another value (the message names the allowed ones).
    """
    choice = environ.get(variable, choices[0])
    if choice not in choices:
        raise ParameterError(f"{variable} = {choice!r}: allowed values are {', '.join(choices)}")
    return choice
