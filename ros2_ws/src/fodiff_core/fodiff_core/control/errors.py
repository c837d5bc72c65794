"""Errors of fodiff_core.control beyond the shared parameter checks."""

from __future__ import annotations

from fodiff_core.errors import FodiffError


class StepOrderError(FodiffError, RuntimeError):
    """A robot was driven out of its per-step order (control at t_k, then advance)."""
