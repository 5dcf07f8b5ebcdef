"""Two tools the derivation notebooks share: identities modulo sin^2 + cos^2 = 1, and time
derivatives along the error dynamics.

is_zero(expr)     True when expr (scalar or matrix) vanishes identically in phi
xe, ye, phie      the error pose of (14) as functions of time, for typing printed equations
                  that contain x_e', y_e', phi_e'
d_dt(expr)        the time derivative of an expression in the error pose, by the chain rule
along_15(expr)    then (15) substituted for q_e' (the point C), u for nu' (19) and the plain
                  symbols v_r_dot, omega_r_dot for the reference's accelerations

d_dt and along_15 are a second implementation, written for reading, of what
ddmr.control.time_derivative does in one step; derivations/06 holds the two against each other.
"""
from __future__ import annotations

import sympy as sp

from . import control
from . import kinematics as kin
from .symbols import dynamicsymbols, omega, t, v

__all__ = ["xe", "ye", "phie", "TO_T", "TO_PLAIN", "is_zero", "d_dt", "along_15"]

#: The error pose (14) as functions of time (ddmr.control writes it as plain symbols).
xe, ye, phie = dynamicsymbols("x_e y_e phi_e")
#: {plain symbol: function of time} for the error pose, and the way back.
TO_T = {control.x_e: xe, control.y_e: ye, control.phi_e: phie}
#: {function of time: plain symbol}, TO_T's inverse.
TO_PLAIN = {xe: control.x_e, ye: control.y_e, phie: control.phi_e}


def is_zero(expr) -> bool:
    """Whether an expression vanishes identically, using sin^2(phi) + cos^2(phi) = 1.

    Each entry is brought to ddmr.kinematics.tidy's canonical form (linear in sin(phi)), which is
    zero exactly when the entry is.

    Parameters
    ----------
    expr : sympy.Expr or sympy.MatrixBase
        A scalar or a matrix, polynomial in sin(phi) and cos(phi) (phi the heading).

    Returns
    -------
    bool
        True when every entry is identically zero.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddmr.calculus import is_zero
    >>> from ddmr.symbols import phi
    >>> s, c = sp.sin(phi), sp.cos(phi)
    >>> is_zero(s**4 - c**4 - 1 + 2 * c**2), is_zero(s**4 - c**4)
    (True, False)
    """
    matrix = expr if isinstance(expr, sp.MatrixBase) else sp.Matrix([expr])
    return matrix.applyfunc(kin.tidy).is_zero_matrix is True


def d_dt(expr):
    """The time derivative of an expression in the error pose and the velocities (chain rule).

    The plain symbols x_e, y_e, phi_e of ddmr.control become the functions of time xe, ye, phie;
    their derivatives, and those of v, omega, v_r, omega_r, are left as derivatives (along_15
    puts in what they are).

    Parameters
    ----------
    expr : sympy.Expr
        An expression in the error pose and the velocities.

    Returns
    -------
    sympy.Expr
        d/dt of `expr`, in xe, ye, phie and the derivatives.

    Examples
    --------
    >>> from ddmr import control as ctl
    >>> from ddmr.calculus import d_dt
    >>> d_dt(ctl.x_e**2 / 2)
    x_e(t)*Derivative(x_e(t), t)
    """
    return sp.diff(sp.sympify(expr).xreplace(TO_T), t)


def _along_15():
    rates = control.error_dynamics("C")  # (15), derived in derivations/05
    along = {f.diff(t): rate.xreplace(TO_T) for f, rate in zip((xe, ye, phie), rates)}
    along |= {v.diff(t): control.u1, omega.diff(t): control.u2,
              control.v_r.diff(t): control.v_r_dot, control.omega_r.diff(t): control.omega_r_dot}
    return along


def along_15(expr):
    """An expression of d_dt's with the rates put in: (15) for q_e', u for nu', and v_r_dot,
    omega_r_dot for the reference's accelerations.

    Parameters
    ----------
    expr : sympy.Expr
        An expression in xe, ye, phie, the velocities and their derivatives (as d_dt returns).

    Returns
    -------
    sympy.Expr
        The expression, expanded, in the plain symbols x_e, y_e, phi_e of ddmr.control.

    Examples
    --------
    Along (15), with the virtual control (18) for nu, V1' is the paper's (17):

    >>> import sympy as sp
    >>> from ddmr import control as ctl
    >>> from ddmr.calculus import along_15, d_dt
    >>> from ddmr.symbols import k1, k2, omega, v
    >>> v_d, omega_d = ctl.virtual_control()
    >>> V1_dot = along_15(d_dt(ctl.lyapunov_V1()))
    >>> V1_dot = V1_dot.xreplace({v: v_d, omega: omega_d})
    >>> sp.expand(V1_dot + k1 * ctl.x_e**2 + k2 * sp.sin(ctl.phi_e)**2) == 0
    True
    """
    return sp.expand(sp.sympify(expr).xreplace(_along_15()).xreplace(TO_PLAIN))
