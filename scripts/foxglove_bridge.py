#!/usr/bin/env python3
"""Serve a running graph's topics to the Foxglove app over WebSocket (see --help).

    python3 scripts/foxglove_bridge.py --port 8765
"""

from __future__ import annotations

import sys

import _bootstrap  # noqa: F401  (sets up if needed and re-executes inside the environment)
from fodiff_bringup.foxglove_bridge import main as run


def main() -> int:
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
