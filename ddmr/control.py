"""The backstepping tracking controller of Sec. IV, eqs (14)-(29), derived symbolically.

The tracked point moves as a unicycle: the axle midpoint C, for which (15) holds (erratum E24).
Here: the error pose (14) and its dynamics (15), the virtual control (18) (the one typed design
choice), the velocity errors (20), the Lyapunov functions (16), (24), the acceleration law
(26)/(27) derived from V2 (and as printed), its form with measured error rates, the closed loop
in the error coordinates and its linearisation (derivations/07).  Expressions use the plain
symbols x_e, y_e, phi_e, e4, e5, v_r_dot, omega_r_dot and u1, u2 for nu'.  The numeric law is
ddmr.numeric.control_law; the law for point A is ddmr.point_a_control.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from . import kinematics as kin
from .checks import choice
from .symbols import d, dynamicsymbols, k1, k2, k3, k4, omega, phi, t, u1, u2, v, x, y

__all__ = ["x_r", "y_r", "phi_r", "v_r", "omega_r", "x_e", "y_e", "phi_e", "v_r_dot",
           "omega_r_dot", "e4", "e5", "ERROR_STATE", "KINEMATICS", "VARIANTS", "rotation",
           "error_pose", "error_dynamics", "time_derivative",
           "virtual_control", "velocity_errors", "lyapunov_V1", "lyapunov_V2_errors", "lyapunov_V2",
           "acceleration_law", "closed_loop", "linearised_loop", "XE_DOT", "YE_DOT", "PHIE_DOT",
           "finite_difference_law", "wrap_angle"]

#: The reference trajectory: pose (x_r, y_r, phi_r) and velocities (v_r, omega_r), with
#: x_r' = v_r cos phi_r, y_r' = v_r sin phi_r, phi_r' = omega_r (Sec. IV.A).
x_r, y_r, phi_r, v_r, omega_r = dynamicsymbols("x_r y_r phi_r v_r omega_r")

#: The error pose (14) as plain symbols, the variables of (15)-(29).
x_e, y_e, phi_e = sp.symbols("x_e y_e phi_e")
#: The reference's accelerations v_r', omega_r' (known, as the reference is given).
v_r_dot, omega_r_dot = sp.symbols("vdot_r omegadot_r")
#: The velocity errors of (20) as plain symbols: with the error pose, the state
#: eps = (x_e, y_e, phi_e, e4, e5) of the closed loop (closed_loop()).  velocity_errors() gives
#: their expressions in the robot's state.
e4, e5 = sp.symbols("e_4 e_5")
#: The closed loop's error state eps = (x_e, y_e, phi_e, e4, e5), in this order.
ERROR_STATE = (x_e, y_e, phi_e, e4, e5)

#: The error pose as functions of time, used only while differentiating.
_ERROR_OF_T = dict(zip((x_e, y_e, phi_e), dynamicsymbols("x_e y_e phi_e")))

#: [x', y', phi'] of the tracked point: the unicycle point C, and the paper's point A (6).
KINEMATICS = {
    "C": (v * sp.cos(phi), v * sp.sin(phi), omega),
    "A": (v * sp.cos(phi) - d * omega * sp.sin(phi), v * sp.sin(phi) + d * omega * sp.cos(phi), omega),
}
#: The variants of (14) and (27): as derived, and as printed.
VARIANTS = ("corrected", "printed")


def rotation(angle):
    """R(angle) (3x3), the planar rotation by `angle` about the vertical, pose angle unchanged.

    Its transpose (= inverse) maps inertial differences into the robot frame in (14).
    """
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.ImmutableMatrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _error_matrix(variant):
    choice("variant", variant, VARIANTS)
    matrix = sp.Matrix(rotation(phi).T)
    if variant == "printed":
        matrix[1, 0] = -matrix[1, 0]  # (14) prints +sin(phi_c) in row 2, column 1 (erratum E22)
    return sp.ImmutableMatrix(matrix)


@functools.lru_cache(maxsize=None)
def error_pose(variant="corrected"):
    """The error pose q_e = [x_e, y_e, phi_e]^T of (14), in x, y, phi, x_r, y_r, phi_r.

    phi_e = phi_r - phi is not wrapped: the law uses it only through sin and cos
    (wrap_angle maps a numeric phi_e into [-pi, pi)).

    Parameters
    ----------
    variant : {"corrected", "printed"}, optional
        "corrected": R(phi)^T (q_r - q); "printed": the matrix as printed in (14), whose (2,1)
        entry is +sin(phi), not a rotation (erratum E22).

    Returns
    -------
    sympy.ImmutableMatrix
        q_e (3x1).

    Raises
    ------
    ValueError
        If `variant` is not one of VARIANTS.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddmr import control as ctl
    >>> from ddmr.symbols import phi, x
    >>> q_e = ctl.error_pose()
    >>> q_e.xreplace({phi: 0}).T  # heading 0: the robot's frame is the world's
    Matrix([[-x(t) + x_r(t), -y(t) + y_r(t), phi_r(t)]])
    >>> flip = ctl.error_pose("printed")[1] - q_e[1]
    >>> sp.expand(flip - 2 * sp.sin(phi) * (ctl.x_r - x)) == 0
    True
    """
    return sp.ImmutableMatrix(_error_matrix(variant) * sp.Matrix([x_r - x, y_r - y, phi_r - phi]))


@functools.lru_cache(maxsize=None)
def error_dynamics(kinematics="C"):
    """q_e' (3x1), the paper's (15), in x_e, y_e, phi_e, v, omega, v_r, omega_r (and d for "A").

    Differentiates the corrected (14) along the kinematics of the tracked point
    (kinematics="C": the unicycle point; "A": the paper's (6)) and of the reference, then
    writes q_r - q = R(phi) q_e.  For "C" this is (15); for "A" the y_e' row gains -d omega
    (erratum E24).
    """
    choice("kinematics", kinematics, tuple(KINEMATICS))
    xd, yd, phid = KINEMATICS[kinematics]
    rates = {x.diff(t): xd, y.diff(t): yd, phi.diff(t): phid,
             x_r.diff(t): v_r * sp.cos(phi_r), y_r.diff(t): v_r * sp.sin(phi_r), phi_r.diff(t): omega_r}
    back = {x_r: x + sp.cos(phi) * x_e - sp.sin(phi) * y_e,
            y_r: y + sp.sin(phi) * x_e + sp.cos(phi) * y_e,
            phi_r: phi + phi_e}
    # sin(phi + phi_e) expanded, then sin^2 + cos^2 = 1 cancelled (ddmr.kinematics.tidy)
    rows = [kin.tidy(sp.expand_trig(row.xreplace(rates).xreplace(back)))
            for row in error_pose().diff(t)]
    leftover = {s for row in rows for s in (x, y, phi) if row.has(s)}
    if leftover:  # a guard: the error dynamics must not depend on the absolute pose
        raise RuntimeError(f"error dynamics still depend on {sorted(map(str, leftover))}")
    return sp.ImmutableMatrix(rows)


def time_derivative(expr, kinematics="C"):
    """d/dt of an expression in x_e, y_e, phi_e, v, omega, v_r, omega_r along the error dynamics.

    q_e' comes from error_dynamics(kinematics); v', omega' are written u1, u2 (the
    closed loop nu' = u of (12)); v_r', omega_r' are written v_r_dot, omega_r_dot.  Used for
    (17), (21), (25) and V2'' in the proof.  The result is expanded.
    """
    rates = error_dynamics(kinematics)
    of_t = _ERROR_OF_T
    derivative = sp.diff(sp.sympify(expr).xreplace(of_t), t)
    replace = {f.diff(t): rate.xreplace(of_t) for f, rate in zip(of_t.values(), rates)}
    replace.update({v.diff(t): u1, omega.diff(t): u2,
                    v_r.diff(t): v_r_dot, omega_r.diff(t): omega_r_dot})
    derivative = derivative.xreplace(replace).xreplace({f: s for s, f in of_t.items()})
    if derivative.has(sp.Derivative):
        raise ValueError(f"expr must be a function of the error state and velocities only, got {expr!r}")
    return sp.expand(derivative)


def virtual_control():
    """(v_d, omega_d), the virtual velocity control of step 1, the paper's (18).

    v_d = k1 x_e + v_r cos phi_e, omega_d = k2 sin phi_e + omega_r + y_e v_r.
    (The term y_e v_r carries a hidden weight of 1 rad/m^2, erratum E28.)
    """
    return (k1 * x_e + v_r * sp.cos(phi_e),
            k2 * sp.sin(phi_e) + omega_r + y_e * v_r)


def velocity_errors():
    """The velocity errors (e4, e5) = nu_d - nu of (20), nu_d the virtual control (18).

    Returns
    -------
    tuple of sympy.Expr
        (e4, e5) in x_e, y_e, phi_e, v, omega, v_r, omega_r and k1, k2 (the plain symbols
        ``e4``, ``e5`` stand for them in the closed loop).

    Examples
    --------
    >>> from ddmr import control as ctl
    >>> e4, e5 = ctl.velocity_errors()
    >>> e4
    k1*x_e - v(t) + v_r(t)*cos(phi_e)
    >>> e5
    k2*sin(phi_e) + y_e*v_r(t) - omega(t) + omega_r(t)
    """
    v_d, omega_d = virtual_control()
    return v_d - v, omega_d - omega


def lyapunov_V1():
    """V1 = x_e^2/2 + y_e^2/2 + 1 - cos phi_e, the paper's (16)."""
    return x_e**2 / 2 + y_e**2 / 2 + 1 - sp.cos(phi_e)


def lyapunov_V2_errors():
    """V2 = V1 + e4^2/2 + e5^2/2, the paper's (24), in the error state ERROR_STATE (e4, e5 the plain
    symbols): the closed loop's coordinates, in which numeric.error_state_function evaluates it."""
    return lyapunov_V1() + e4**2 / 2 + e5**2 / 2


def lyapunov_V2():
    """V2 = V1 + e4^2/2 + e5^2/2, the paper's (24), in the state (q_e, v, omega) and the reference."""
    e4_expr, e5_expr = velocity_errors()
    return lyapunov_V2_errors().xreplace({e4: e4_expr, e5: e5_expr})


@functools.lru_cache(maxsize=None)
def _corrected_law():
    e4_expr, e5_expr = velocity_errors()
    # V2' = -k1 x_e^2 - k2 sin^2 phi_e + e4 (x_e + e4') + e5 (sin phi_e + e5') along (15),
    # (20) and nu' = u; choosing each bracket as -k3 e4, -k4 e5 gives (28).
    targets = ((u1, x_e + time_derivative(e4_expr) + k3 * e4_expr),
               (u2, sp.sin(phi_e) + time_derivative(e5_expr) + k4 * e5_expr))
    law = []
    for unknown, bracket in targets:
        (solution,) = sp.solve(bracket, unknown, simplify=False)
        law.append(sp.expand(solution))
    return tuple(law)


@functools.lru_cache(maxsize=None)
def acceleration_law(variant="corrected"):
    """The backstepping law (u1, u2) = nu' of (26)/(27), with (15) substituted.

    The corrected law is solved from e4' = -x_e - k3 e4, e5' = -sin(phi_e) - k4 e5, which
    gives (28): V2' = -k1 x_e^2 - k2 sin^2(phi_e) - k3 e4^2 - k4 e5^2.  No derivative of the
    robot's own velocities appears (erratum E38).

    Parameters
    ----------
    variant : {"corrected", "printed"}, optional
        "corrected": derived from V2; "printed": (27) as printed, whose u1 has
        v_r cos(phi_e) where the derivation gives v_r' cos(phi_e) (erratum E33).  u2 is the
        same in both.

    Returns
    -------
    tuple of sympy.Expr
        (u1, u2) in x_e, y_e, phi_e, v, omega, v_r, omega_r, v_r_dot, omega_r_dot, k1..k4.

    Raises
    ------
    ValueError
        If `variant` is not one of VARIANTS.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddmr import control as ctl
    >>> from ddmr.symbols import k1, k2, k3, k4, u1, u2
    >>> law = ctl.acceleration_law()
    >>> V2_dot = ctl.time_derivative(ctl.lyapunov_V2())
    >>> V2_dot = V2_dot.xreplace({u1: law[0], u2: law[1]})
    >>> x_e, phi_e = ctl.x_e, ctl.phi_e
    >>> e4, e5 = ctl.velocity_errors()
    >>> rate_28 = -k1 * x_e**2 - k2 * sp.sin(phi_e)**2 - k3 * e4**2 - k4 * e5**2
    >>> sp.expand(V2_dot - rate_28) == 0
    True
    >>> printed = ctl.acceleration_law("printed")
    >>> difference = (ctl.v_r - ctl.v_r_dot) * sp.cos(ctl.phi_e)
    >>> sp.expand(printed[0] - law[0] - difference) == 0, printed[1] == law[1]
    (True, True)
    """
    choice("variant", variant, VARIANTS)
    law1, law2 = _corrected_law()
    if variant == "printed":
        law1 = sp.expand(law1.subs(v_r_dot, v_r))  # v_r' occurs in u1 only in v_r' cos(phi_e)
    return law1, law2


# --- the closed loop in the error coordinates (derivations/07) ------------------------------

@functools.lru_cache(maxsize=None)
def closed_loop():
    """f(t, eps) (5x1): the closed loop eps' = f in eps = ERROR_STATE = (x_e, y_e, phi_e, e4, e5).

    The error dynamics (15) of the unicycle point C and the rates of the velocity errors (20),
    with nu' = u from the law (27) (acceleration_law()) and the velocities written
    v = v_d - e4, omega = omega_d - e5 (20), (22).  The reference enters through v_r, omega_r
    only: the law cancels v_r' and omega_r', leaving e4' = -x_e - k3 e4, e5' = -sin phi_e - k4 e5.
    """
    law = dict(zip((u1, u2), acceleration_law()))
    v_d, omega_d = virtual_control()
    velocities = {v: v_d - e4, omega: omega_d - e5}
    rates = [*error_dynamics("C"), *(time_derivative(e) for e in velocity_errors())]
    return sp.ImmutableMatrix([sp.expand(r.xreplace(law).xreplace(velocities)) for r in rates])


@functools.lru_cache(maxsize=None)
def linearised_loop():
    """A(t) (5x5): the Jacobian of closed_loop() at eps = 0, in v_r, omega_r and the gains.

    A = S(t) - diag(k1, 0, k2, k3, k4) with S skew-symmetric (derivations/07).
    """
    origin = dict.fromkeys(ERROR_STATE, 0)
    return sp.ImmutableMatrix(closed_loop().jacobian(ERROR_STATE).xreplace(origin))


# --- the law with measured error rates, and the error's heading modulo 2 pi -------------------

#: Plain symbols for a measured error-pose rate, the inputs of the finite-difference law.
XE_DOT, YE_DOT, PHIE_DOT = sp.symbols("xdot_e ydot_e phidot_e")


def _measured_derivative(expr):
    """d/dt of expr(x_e, y_e, phi_e, v_r, omega_r) with q_e' given as the symbols XE_DOT, ... ."""
    return (expr.diff(x_e) * XE_DOT + expr.diff(y_e) * YE_DOT + expr.diff(phi_e) * PHIE_DOT
            + expr.diff(v_r) * v_r_dot + expr.diff(omega_r) * omega_r_dot)


@functools.lru_cache(maxsize=None)
def finite_difference_law(variant="corrected"):
    """(u1, u2) of (26) with the error-pose rates q_e' left as inputs XE_DOT, YE_DOT, PHIE_DOT.

    The law (26) is u = [x_e, sin phi_e] + nu_d' + [k3 e4, k4 e5]; in acceleration_law the
    derivative nu_d' of the virtual control (18) is taken along the error dynamics (15), which
    gives (27).  Here that term is swapped for nu_d' written with measured rates of the error
    pose, which is what Sec. V's finite difference estimates (erratum E38).  Putting q_e' = (15)
    back gives (27) exactly (checked in the tests).
    """
    choice("variant", variant, VARIANTS)
    law = acceleration_law(variant)
    return tuple(sp.expand(u - time_derivative(nd) + _measured_derivative(nd))
                 for u, nd in zip(law, virtual_control()))


def wrap_angle(angle):
    """An angle mapped into [-pi, pi): the heading error phi_e = phi_r - phi modulo 2 pi.

    The law (27), the Lyapunov functions (16), (24) and the velocity errors (20) depend on phi_e
    only through sin and cos, so the signal phi_e, every metric of it and every figure use this
    wrapped value: a robot that starts a whole turn off the reference is not 6.28 rad off it.

    Parameters
    ----------
    angle : float or array_like
        Angles in radians.

    Returns
    -------
    numpy.ndarray or numpy.float64
        The angles modulo 2 pi in [-pi, pi), of the shape of `angle` (a numpy.float64 for a
        number).

    Examples
    --------
    >>> import numpy as np
    >>> from ddmr.control import wrap_angle
    >>> [round(float(a), 3) for a in wrap_angle([np.pi, 7.0, -0.5])]
    [-3.142, 0.717, -0.5]
    """
    return np.mod(np.asarray(angle, dtype=float) + np.pi, 2 * np.pi) - np.pi
