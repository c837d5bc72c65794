"""The Fast DDS profile of fodiff's node processes, unless the user has one of their own.

Fast DDS reads the XML file that ``FASTDDS_DEFAULT_PROFILES_FILE`` names (else
``DEFAULT_FASTDDS_PROFILES.xml`` in the working directory) when the process creates its first
participant. ``fastdds_profile.xml``, next to this module, says what fodiff's writers change
and why. A profile of the user's own, named either way, is left alone.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping
from pathlib import Path

PROFILES_ENV = "FASTDDS_DEFAULT_PROFILES_FILE"
WORKING_DIRECTORY_PROFILE = "DEFAULT_FASTDDS_PROFILES.xml"
PROFILE = Path(__file__).with_name("fastdds_profile.xml")


def use_fodiff_profile(environ: MutableMapping[str, str] = os.environ) -> bool:
    """Name fodiff's profile in ``environ`` unless the user named one; True if it did.

    Call it before the process creates its first ROS context.
    """
    if PROFILES_ENV in environ or Path(WORKING_DIRECTORY_PROFILE).is_file():
        return False
    environ[PROFILES_ENV] = str(PROFILE)
    return True
