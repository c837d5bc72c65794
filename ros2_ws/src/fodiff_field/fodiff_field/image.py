"""The field as a standard image for RViz and Foxglove.

``sensor_msgs/Image`` with encoding ``32FC1``: one float32 pixel per sensor, value = phi in
density units (amount per unit area), row 0 = the lowest sensor row (y = h), columns along x.
"""

from __future__ import annotations

import numpy as np
from fodiff_core.system import FieldSnapshot
from fodiff_ros.convert import stamp
from sensor_msgs.msg import Image


def field_image(snapshot: FieldSnapshot, dt_ns: int) -> Image:
    """The sensors of ``snapshot`` as a 32FC1 image."""
    width, height = snapshot.nx - 1, snapshot.ny - 1
    image = Image()
    stamp(image.header, snapshot.step, dt_ns)
    image.height, image.width = height, width
    image.encoding = "32FC1"
    image.is_bigendian = 0
    image.step = 4 * width
    image.data = np.asarray(snapshot.sensors, dtype="<f4").tobytes()
    return image
