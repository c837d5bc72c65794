"""Robots and their FOPI controllers (sections 4.2-4.5 of the paper).

``Robot`` bundles the dynamics (eqs. 15, 17-18), the FOPI motion law (eq. 20, or the
mass-scaled eq. 23) and the FOPI spray law (eq. 26) of one robot, stepped by
``control(t_k, ...)`` then ``advance(u_l)``; ``RobotBatch`` steps many robots as arrays,
each row bit for bit the robot stepped alone (``Robot`` is the batch of one).
"""

from fodiff_core.control.dynamics import ORDERS, Dynamics, DynamicsOrder, integrate, saturate
from fodiff_core.control.motion import FORMS, MotionGains, MotionLaw
from fodiff_core.control.robot import (
    PAPER_PARAMS,
    BatchCommand,
    Command,
    Robot,
    RobotBatch,
    RobotParams,
)
from fodiff_core.control.spray import SprayGains, SprayLaw

__all__ = [
    "FORMS",
    "ORDERS",
    "PAPER_PARAMS",
    "BatchCommand",
    "Command",
    "Dynamics",
    "DynamicsOrder",
    "MotionGains",
    "MotionLaw",
    "Robot",
    "RobotBatch",
    "RobotParams",
    "SprayGains",
    "SprayLaw",
    "integrate",
    "saturate",
]
