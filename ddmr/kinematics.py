"""Kinematics of the differential-drive robot (Sec. II, eqs (1)-(6)), about A or C.

Generalised coordinates q = [x, y, phi, theta_R, theta_L], (x, y) the reference point: "A" (the
paper's, the base's centre of mass, a distance d ahead of the axle midpoint C) or "C".
Quasi-velocities nu = [v, omega]: v the forward speed of C, omega = phi'.

From the positions of A, C and the wheel centres follow the velocities, the constraint matrix
Lambda (4) and the velocity map S (6) with the wheel-rate matrix J.  Each build is cached and
immutable.  The dynamics built on them are ddmr.dynamics'.
"""
from __future__ import annotations

import functools
import inspect

import sympy as sp

from .checks import choice
from .symbols import L, R, d, omega, phi, t, theta_L, theta_R, v, x, y

__all__ = ["POINTS", "trig_reduce", "tidy", "solve_linear", "cached_per_point", "q_vector",
           "q_dot_vector", "nu_vector", "heading", "lateral", "point_positions", "point_velocities",
           "constraint_velocities", "constraint_matrix", "quasi_velocity_definitions",
           "velocity_map", "base_velocity_map", "wheel_rate_map", "coordinate_change"]

if x.args != (t,):  # everything here differentiates with respect to t
    raise ImportError("ddmr.symbols.t is not the time the dynamicsymbols depend on")

#: The reference points (x, y) may be: the paper's A, or the axle midpoint C.
POINTS = ("A", "C")


_SIN, _COS = sp.symbols("sin_phi cos_phi")


def trig_reduce(expr):
    """expr with sin(phi)^2 replaced by 1 - cos(phi)^2, in numerator and denominator.

    A polynomial in sin(phi), cos(phi) has exactly one such form (linear in sin(phi)), so
    this is a canonical form for them, and far faster than trigsimp.  For a quotient it reduces
    numerator and denominator separately (canonical when the denominator is free of phi, as
    everywhere in ddmr).
    """
    e = sp.together(sp.expand(sp.sympify(expr).xreplace({sp.sin(phi): _SIN, sp.cos(phi): _COS})))
    num, den = sp.fraction(e)
    num, den = (_linear_in_sin(sp.expand(part)) if part.has(_SIN) else part for part in (num, den))
    return (num / den).xreplace({_SIN: sp.sin(phi), _COS: sp.cos(phi)})


def _linear_in_sin(polynomial):
    """An expanded polynomial with each sin^k written sin^(k mod 2) (1 - cos^2)^(k div 2), expanded:
    its remainder on division by sin^2 + cos^2 - 1 in sin, term by term (a third of the time of
    sympy.rem, which first converts the whole polynomial, every symbol a generator)."""
    terms = []
    for term in sp.Add.make_args(polynomial):
        coefficient, power = term.as_coeff_exponent(_SIN)
        if power >= 2:
            term = coefficient * _SIN ** (power % 2) * (1 - _COS**2) ** (power // 2)
        terms.append(term)
    return sp.expand(sp.Add(*terms))


def tidy(expr):
    """trig_reduce, expanded: the form every trigonometric entry in ddmr is stored in."""
    return sp.expand(trig_reduce(expr))


def _tidy_matrix(m):
    return sp.ImmutableMatrix(sp.Matrix(m).applyfunc(tidy))


def solve_linear(system, rhs):
    """system^-1 rhs as adjugate * rhs / det, tidied (no pivoting on sin(phi) or cos(phi))."""
    system = sp.Matrix(system)
    det = tidy(system.det())
    if det == 0:
        raise ValueError("singular system")
    return _tidy_matrix(system.adjugate() * sp.Matrix(rhs) / det)


def cached_per_point(*point_arguments):
    """functools.lru_cache that first checks the named arguments are "A" or "C".

    Checking before the cache is consulted makes an unknown or unhashable point raise
    ValueError (naming it) rather than TypeError.
    """
    names = point_arguments or ("point",)

    def decorate(func):
        cached = functools.lru_cache(maxsize=None)(func)
        signature = inspect.signature(func)

        @functools.wraps(func)
        def wrapper(*args, **kwargs):
            bound = signature.bind(*args, **kwargs)
            bound.apply_defaults()
            for name in names:
                choice(name, bound.arguments[name], POINTS)
            return cached(*bound.args)

        wrapper.cache_clear = cached.cache_clear
        return wrapper

    return decorate


def q_vector():
    """Generalised coordinates q = [x, y, phi, theta_R, theta_L]^T (5x1)."""
    return sp.ImmutableMatrix([x, y, phi, theta_R, theta_L])


def q_dot_vector():
    """q' (5x1): the time derivatives of q_vector()."""
    return q_vector().diff(t)


def nu_vector():
    """Quasi-velocities nu = [v, omega]^T (the paper's nu in (5), (6))."""
    return sp.ImmutableMatrix([v, omega])


def heading():
    """Unit vector e = (cos phi, sin phi) along the symmetry axis (forward)."""
    return sp.ImmutableMatrix([sp.cos(phi), sp.sin(phi)])


def lateral():
    """Unit vector n = (-sin phi, cos phi), to the left of the heading."""
    return sp.ImmutableMatrix([-sp.sin(phi), sp.cos(phi)])


@cached_per_point()
def point_positions(point):
    """The positions of A, C and the wheel centres P_R, P_L in the coordinates of `point`.

    (x, y) is the position of `point`; A = C + d e, with e the heading; the wheel centres are
    P_R = C - L n (right of the heading) and P_L = C + L n, with n = lateral().  The wheels'
    contact points lie directly below P_R and P_L, so they have the same horizontal position
    and velocity (the paper uses P_R, P_L in (1), (2) without defining them).

    Parameters
    ----------
    point : {"A", "C"}
        The reference point whose position is (x, y).

    Returns
    -------
    dict of str to sympy.ImmutableMatrix
        {"A", "C", "P_R", "P_L"}: each a 2x1 position in the plane.

    Raises
    ------
    ValueError
        If `point` is neither "A" nor "C".

    Examples
    --------
    >>> from ddmr import kinematics as kin
    >>> kin.point_positions("C")["P_R"].T
    Matrix([[L*sin(phi(t)) + x(t), -L*cos(phi(t)) + y(t)]])
    >>> kin.point_positions("A")["C"].T
    Matrix([[-d*cos(phi(t)) + x(t), -d*sin(phi(t)) + y(t)]])
    """
    ref = sp.ImmutableMatrix([x, y])
    if point == "A":
        A = ref
        C = A - d * heading()
    else:
        C = ref
        A = C + d * heading()
    return {"A": A, "C": C, "P_R": C - L * lateral(), "P_L": C + L * lateral()}


@cached_per_point()
def point_velocities(point):
    """Time derivatives of point_positions(point): (1) for P_R and (2) for P_L about A."""
    return {name: sp.ImmutableMatrix(pos.diff(t)) for name, pos in point_positions(point).items()}


@cached_per_point()
def constraint_velocities(point):
    """The three constraint expressions, each linear in q' and zero on every allowed motion.

    [ n . C'                  (no lateral slip of the axle; equivalently of either wheel),
      e . P_R' - R theta_R'   (pure rolling of the right wheel),
      e . P_L' - R theta_L'   (pure rolling of the left wheel) ].
    """
    vel = point_velocities(point)
    e, n = heading(), lateral()
    rows = [n.dot(vel["C"]),
            e.dot(vel["P_R"]) - R * theta_R.diff(t),
            e.dot(vel["P_L"]) - R * theta_L.diff(t)]
    return _tidy_matrix(rows)


@cached_per_point()
def constraint_matrix(point):
    """The constraint matrix Lambda(q) of Lambda q' = 0, the paper's (3), (4) for point "A".

    Rows: lateral no-slip, right rolling, left rolling; columns: x', y', phi', theta_R',
    theta_L'.  Obtained as the Jacobian of constraint_velocities(point) with respect to q'.

    Parameters
    ----------
    point : {"A", "C"}
        The reference point of q.

    Returns
    -------
    sympy.ImmutableMatrix
        Lambda (3x5), in phi and the parameters d, L, R.

    Raises
    ------
    ValueError
        If `point` is neither "A" nor "C".

    Examples
    --------
    >>> from ddmr import kinematics as kin
    >>> for row in kin.constraint_matrix("A").tolist():
    ...     print(row)
    [-sin(phi(t)), cos(phi(t)), -d, 0, 0]
    [cos(phi(t)), sin(phi(t)), L, -R, 0]
    [cos(phi(t)), sin(phi(t)), -L, 0, -R]
    """
    return _tidy_matrix(sp.Matrix(constraint_velocities(point)).jacobian(q_dot_vector()))


@cached_per_point()
def quasi_velocity_definitions(point):
    """D (2x5) with D q' = nu: v = e . C' (forward speed of C) and omega = phi'."""
    vel = point_velocities(point)
    defs = sp.Matrix([heading().dot(vel["C"]), phi.diff(t)])
    return _tidy_matrix(defs.jacobian(q_dot_vector()))


@cached_per_point()
def velocity_map(point):
    """The velocity map S(q) of q' = S(q) nu, wheel rates included.

    Solves the three constraints together with the definitions of v and omega,
    [Lambda; D] q' = [0; nu].  Its top three rows are the paper's (6) for point "A"
    (base_velocity_map), its last two the wheel-rate matrix J (wheel_rate_map);
    Lambda S = 0 by construction.

    Parameters
    ----------
    point : {"A", "C"}
        The reference point of q.

    Returns
    -------
    sympy.ImmutableMatrix
        S (5x2), in phi and the parameters d, L, R.

    Raises
    ------
    ValueError
        If `point` is neither "A" nor "C".

    Examples
    --------
    >>> from ddmr import kinematics as kin
    >>> S = kin.velocity_map("A")
    >>> for row in S.tolist():
    ...     print(row)
    [cos(phi(t)), -d*sin(phi(t))]
    [sin(phi(t)), d*cos(phi(t))]
    [0, 1]
    [1/R, L/R]
    [1/R, -L/R]
    >>> (kin.constraint_matrix("A") * S).applyfunc(kin.tidy).is_zero_matrix
    True
    """
    system = sp.Matrix.vstack(sp.Matrix(constraint_matrix(point)),
                              sp.Matrix(quasi_velocity_definitions(point)))
    return solve_linear(system, sp.Matrix.vstack(sp.zeros(3, 2), sp.eye(2)))


def base_velocity_map(point):
    """The base's rows of S: [x', y', phi'] = S nu, the paper's (5), (6) for point "A".

    Parameters
    ----------
    point : {"A", "C"}
        The reference point of (x, y).

    Returns
    -------
    sympy.ImmutableMatrix
        The top three rows (3x2) of velocity_map(point).

    Raises
    ------
    ValueError
        If `point` is neither "A" nor "C".

    Examples
    --------
    >>> from ddmr import kinematics as kin
    >>> kin.base_velocity_map("A")
    Matrix([
    [cos(phi(t)), -d*sin(phi(t))],
    [sin(phi(t)),  d*cos(phi(t))],
    [          0,              1]])
    """
    return velocity_map(point)[:3, :]


def wheel_rate_map():
    """The wheel-rate matrix J of [theta_R', theta_L']^T = J nu (the T printed in the paper's (10)).

    The same about A and C: the last two rows of velocity_map(point) for either point.
    ddmr.dynamics' reduced model holds it as ``ReducedModel.T`` (also ``ReducedModel.J``).

    Returns
    -------
    sympy.ImmutableMatrix
        J (2x2), constant: theta_R' = (v + L omega) / R, theta_L' = (v - L omega) / R.

    Examples
    --------
    >>> from ddmr import kinematics as kin
    >>> kin.wheel_rate_map()
    Matrix([
    [1/R,  L/R],
    [1/R, -L/R]])
    """
    return velocity_map("A")[3:, :]


@cached_per_point("source", "target")
def coordinate_change(source="C", target="A"):
    """The coordinates of `target` expressed in those of `source`, and the Jacobian J.

    Returns (q_target, J): q_target (5x1) is [x, y, phi, theta_R, theta_L] of the
    `target` description written in the `source` coordinates, and J = d q_target / d q
    (5x5), so that q_target' = J q'.  Consequently Lambda_source = Lambda_target J and
    S_target = J S_source (shown in derivations/01).
    """
    pos = point_positions(source)[target]
    q_target = sp.ImmutableMatrix([pos[0], pos[1], phi, theta_R, theta_L])
    return q_target, sp.ImmutableMatrix(q_target.jacobian(q_vector()))
