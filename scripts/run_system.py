#!/usr/bin/env python3
"""Run a whole fodiff scenario and print the paper-style table (see --help).

    python3 scripts/run_system.py --scenario static --bag out/bag --summary-json out/run.json
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.system import main as run_system


def main() -> int:
    return run_system(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
