"""The repository's examples/ as a user runs them: importable, and their scenarios."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import pytest
from fodiff_core.scenario import Scenario

from fodiff_testing.runs import short

# The repository root: on sys.path (or PYTHONPATH), it makes examples/ importable.
ROOT = Path(__file__).resolve().parents[2]
SATURATED = "examples.saturated_spray:SaturatedSpray"


def import_examples(monkeypatch: pytest.MonkeyPatch) -> None:
    """Put the repository root first on this process's path and on its children's."""
    monkeypatch.syspath_prepend(str(ROOT))
    monkeypatch.setenv("PYTHONPATH", str(ROOT), prepend=os.pathsep)


def saturated(limit: float) -> Scenario:
    """The short static scenario, spraying with the example law saturated at ``limit``."""
    base = short("static")
    spray = dataclasses.replace(base.spray, law=SATURATED, law_params=f"limit={limit!r}")
    return dataclasses.replace(base, spray=spray)
