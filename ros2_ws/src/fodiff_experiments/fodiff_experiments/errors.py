"""Errors of fodiff_experiments."""

from __future__ import annotations

from fodiff_core.errors import ParameterError


class SpecError(ParameterError):
    """A ``--set KEY=SPEC`` that names no parameter, holds no value or a value not allowed.

    Raised while the sweep is planned, before any run starts; the message is one line.
    """
