"""ddmr: the model, controller and simulation of Mao and Dai's differential-drive robot.

Every formula and number the notebooks use lives here once.
"""
from .parameters import TABLE_I, RobotParameters

__all__ = ["TABLE_I", "RobotParameters"]
