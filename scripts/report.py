#!/usr/bin/env python3
"""Turn bags and summary JSON files into the paper's table and figures (see --help).

    python3 scripts/report.py out/static_bag out/static_uncontrolled.json --out out/report
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.report import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
