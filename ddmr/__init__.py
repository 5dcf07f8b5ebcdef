"""ddmr: the model, controller and simulation of Mao and Dai's differential-drive robot.

Every formula and number the notebooks use lives here once:

parameters  Table I (TABLE_I) and the RobotParameters dataclass
symbols     the SymPy symbols shared by every derivation
kinematics  positions, constraints Lambda (4), velocity maps S (6), about A or C
dynamics    kinetic energy, Lagrange's equations (8)-(9), reduced model (10), torque law (11)
control     error pose (14)-(15), backstepping law (16)-(29)
scenario    Sec. V's reference and initial conditions (the main scenario), stated once
simulate    the closed loop of Sec. V with solve_ivp, key numbers, the readings of Sec. V
figures     Figs 3-9 and the comparison figures (imports matplotlib; import it explicitly)
plotting    one figure style, deterministic SVG/PNG saving
animation   the robot drawn to scale, moving: a byte-stable GIF (imports matplotlib)
"""
from . import control, dynamics, kinematics, scenario, simulate
from .parameters import TABLE_I, RobotParameters

__all__ = ["TABLE_I", "RobotParameters", "control", "dynamics", "kinematics", "scenario", "simulate"]
