#!/usr/bin/env python3
"""Start the fodiff actuator node of one robot (one process), e.g. in its own terminal.

    scripts/run_actuator.py --id 0 --params ros2_ws/src/fodiff_bringup/config/static.yaml

Same command line as ``ros2 run fodiff_actuator actuator`` and
``python -m fodiff_actuator.actuator_node`` (``fodiff_ros.cli``).
"""

from __future__ import annotations

import _bootstrap  # noqa: F401  (re-executes inside the fodiff environment)
from fodiff_actuator.actuator_node import main

if __name__ == "__main__":
    main()
