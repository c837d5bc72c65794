#!/usr/bin/env python3
"""Start the fodiff coordinator node (one process), e.g. in its own terminal.

    scripts/run_coordinator.py --params ros2_ws/src/fodiff_bringup/config/static.yaml

Same command line as ``ros2 run fodiff_coordinator coordinator`` and
``python -m fodiff_coordinator.coordinator_node`` (``fodiff_ros.cli``).
"""

from __future__ import annotations

import _bootstrap  # noqa: F401  (re-executes inside the fodiff environment)
from fodiff_coordinator.coordinator_node import main

if __name__ == "__main__":
    main()
