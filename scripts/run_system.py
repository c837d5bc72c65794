#!/usr/bin/env python3
"""Run a whole fodiff scenario and print the paper-style table (see --help).

    python3 scripts/run_system.py --scenario static --bag out/bag --summary-json out/run.json
"""

from __future__ import annotations

import gc
import sys

# The imports build some 100,000 objects that live to the end: no collections while they
# do, and frozen once they are done, the collector walks them neither in the run nor at exit.
gc.disable()
import _bootstrap  # noqa: E402, F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.system import main as run_system  # noqa: E402

gc.freeze()
gc.enable()


def main() -> int:
    return run_system(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
