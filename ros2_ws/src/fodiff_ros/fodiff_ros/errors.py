"""Errors of the ROS glue."""

from __future__ import annotations

from fodiff_core.errors import FodiffError


class MessageError(FodiffError):
    """An incoming message is malformed or hostile; the node rejects and counts it."""


class TuningError(FodiffError, ValueError):
    """A FODIFF_* environment variable of the process tuning holds a value it does not know."""
