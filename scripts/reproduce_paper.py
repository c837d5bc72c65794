#!/usr/bin/env python3
"""Regenerate docs/results.md and its figures from nothing, and say how long it took.

    python3 scripts/reproduce_paper.py [--budget 36] [--work out/reproduce]
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_experiments.reproduce import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
