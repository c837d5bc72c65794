"""Errors of fodiff_core.system: step objects driven out of the lockstep order."""

from __future__ import annotations

from fodiff_core.errors import FodiffError


class LockstepError(FodiffError, RuntimeError):
    """A step object got data for the wrong step, or calls in the wrong order (DESIGN.md)."""
