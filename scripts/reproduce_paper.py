#!/usr/bin/env python3
"""Regenerate docs/results.md and its figures from nothing, and say how long it took.

    python3 scripts/reproduce_paper.py [--budget 36] [--work out/reproduce]
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)


def main() -> int:
    # Imported here: each local Dask worker re-runs this file as __mp_main__, and the
    # command's modules (matplotlib among them) cost each worker 0.4 s of CPU at its start.
    from fodiff_experiments.reproduce import main as run  # noqa: PLC0415

    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
