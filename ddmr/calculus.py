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

import zlib
from fractions import Fraction

import sympy as sp
from sympy.core.function import AppliedUndef

from . import control
from . import kinematics as kin
from .symbols import dynamicsymbols, omega, phi, t, v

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
    zero exactly when the entry is.  An entry that is not zero is mostly told at once, before
    that: its exact value at one point of the circle is not 0 (see _refuted).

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
    if any(_refuted(entry) for entry in matrix):
        return False
    return matrix.applyfunc(kin.tidy).is_zero_matrix is True


#: sin(phi) and cos(phi) at a point of the circle with rational coordinates (3, 4, 5).
_ON_THE_CIRCLE = {sp.sin(phi): Fraction(3, 5), sp.cos(phi): Fraction(4, 5)}
#: What tidy keeps as independent generators, each given a rational value of its own here.
_GENERATORS = (sp.Symbol, AppliedUndef, sp.Derivative, sp.sin, sp.cos)


class _Unsure(Exception):
    """The exact value cannot be had: a number or function tidy may rewrite, or a zero divisor."""


def _refuted(entry) -> bool:
    """Whether `entry` is certainly not identically zero: its exact value is not 0 with sin(phi),
    cos(phi) = 3/5, 4/5 and every other generator of tidy's (a symbol, a function of t, a
    derivative, a sine or cosine of anything else) a rational number fixed by its expanded form.

    An entry that vanishes modulo sin^2 + cos^2 = 1 is 0 at every such point, so a value that is
    not 0 settles it (a wrong answer: in 1 ms, where tidy takes tens).  False says nothing: a
    zero value (also by chance), a zero divisor, a Float, a square root, exp, log or tan (which
    tidy's expand may rewrite) leave it to tidy."""
    values = {}

    def value(e):
        if e.is_Rational:
            return Fraction(int(e.p), int(e.q))
        if e.is_Add:
            return sum((value(a) for a in e.args), Fraction(0))
        if e.is_Mul:
            product = Fraction(1)
            for a in e.args:
                product *= value(a)
            return product
        if e.is_Pow and e.exp.is_Integer:
            base = value(e.base)
            if base == 0 and e.exp < 0:
                raise _Unsure
            return base ** int(e.exp)
        if e in _ON_THE_CIRCLE:
            return _ON_THE_CIRCLE[e]
        if isinstance(e, _GENERATORS):
            key = sp.srepr(sp.expand(e))  # expanded, as tidy expands: one value per generator
            if key not in values:
                digest = zlib.crc32(key.encode())  # the same on every machine and hash seed
                values[key] = Fraction(1 + digest % 997, 1 + (digest >> 10) % 991)
            return values[key]
        raise _Unsure

    try:
        return value(sp.sympify(entry)) != 0
    except _Unsure:
        return False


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
