"""The ROS-level tests need rclpy and the built fodiff_msgs: without them they fail.

Imported here so that a broken build is a collection error of this folder, never a skip.
"""

from __future__ import annotations

import fodiff_msgs  # noqa: F401
import rclpy  # noqa: F401
