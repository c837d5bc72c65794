#!/usr/bin/env python3
"""Start the fodiff field node (one process), e.g. in its own terminal.

    scripts/run_field.py --params ros2_ws/src/fodiff_bringup/config/static.yaml

Same command line as ``ros2 run fodiff_field field`` and
``python -m fodiff_field.field_node`` (``fodiff_ros.cli``).
"""

from __future__ import annotations

import _bootstrap  # noqa: F401  (re-executes inside the fodiff environment)
from fodiff_field.field_node import main

if __name__ == "__main__":
    main()
