"""The ROS-level tests need rclpy and the built fodiff_msgs."""

from __future__ import annotations

import pytest

pytest.importorskip("rclpy")
pytest.importorskip("fodiff_msgs")
