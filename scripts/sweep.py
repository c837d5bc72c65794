#!/usr/bin/env python3
"""Sweep scenario parameters on Dask and write tables and a figure (see --help).

    python3 scripts/sweep.py static --set spray.gamma=0.4:1.0:0.1 --out out/gamma
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)


def main() -> int:
    # Imported here: each local Dask worker re-runs this file as __mp_main__, and the
    # command's modules (matplotlib among them) cost each worker 0.4 s of CPU at its start.
    from fodiff_experiments.sweep_cli import main as run  # noqa: PLC0415

    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
