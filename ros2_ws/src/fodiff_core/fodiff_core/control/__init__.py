"""Robots and their FOPI controllers (sections 4.2-4.5 of the paper).

``Robot`` bundles the dynamics (eqs. 15, 17-18), the FOPI motion law (eq. 20, or the
mass-scaled eq. 23) and the FOPI spray law (eq. 26) of one robot, stepped by
``control(t_k, ...)`` then ``advance(u_l)``.
"""

from fodiff_core.control.dynamics import ORDERS, Dynamics, DynamicsOrder, integrate, saturate
from fodiff_core.control.motion import FORMS, MotionGains, MotionLaw
from fodiff_core.control.robot import PAPER_PARAMS, Command, Robot, RobotParams
from fodiff_core.control.spray import SprayGains, SprayLaw

__all__ = [
    "FORMS",
    "ORDERS",
    "PAPER_PARAMS",
    "Command",
    "Dynamics",
    "DynamicsOrder",
    "MotionGains",
    "MotionLaw",
    "Robot",
    "RobotParams",
    "SprayGains",
    "SprayLaw",
    "integrate",
    "saturate",
]
