"""Robots and their FOPI controllers (sections 4.2-4.5 of the paper), or other laws.

``Robot`` bundles the dynamics (eqs. 15, 17-18), the FOPI motion law (eq. 20, or the
mass-scaled eq. 23) and the FOPI spray law (eq. 26) of one robot, stepped by
``control(t_k, ...)`` then ``advance(u_l)``; ``RobotBatch`` steps many robots as arrays,
each row bit for bit the robot stepped alone (``Robot`` is the batch of one). ``laws``
builds the laws by name (``fopi``, ``pi``, ``p``, or a user's ``module.path:ClassName``).
"""

from fodiff_core.control.dynamics import ORDERS, Dynamics, DynamicsOrder, integrate, saturate
from fodiff_core.control.laws import MOTION_LAWS, SPRAY_LAWS, ForceLaw, motion_law, spray_law
from fodiff_core.control.motion import FORMS, MotionGains, MotionLaw
from fodiff_core.control.robot import (
    PAPER_PARAMS,
    BatchCommand,
    Command,
    Robot,
    RobotBatch,
    RobotParams,
)
from fodiff_core.control.spray import FOPISpray, RateLaw, SprayGains, SprayLaw

__all__ = [
    "FORMS",
    "MOTION_LAWS",
    "ORDERS",
    "PAPER_PARAMS",
    "SPRAY_LAWS",
    "BatchCommand",
    "Command",
    "Dynamics",
    "DynamicsOrder",
    "FOPISpray",
    "ForceLaw",
    "MotionGains",
    "MotionLaw",
    "RateLaw",
    "Robot",
    "RobotBatch",
    "RobotParams",
    "SprayGains",
    "SprayLaw",
    "integrate",
    "motion_law",
    "saturate",
    "spray_law",
]
