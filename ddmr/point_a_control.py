"""A tracking law under which the paper's point A itself follows the reference (beyond the paper).

The paper's law (27) is derived for the unicycle point C (erratum E24) and leaves A off the
reference.  Here A's position is made to track the reference position by input-output
linearisation, p_A' = J(phi) nu with J the first two rows of S (6) (det J = d, so d > 0 is
needed), and one backstepping step to the acceleration u = nu'; the Lyapunov function
V = (|eps|^2 + |e|^2) / 2 then decreases as V' = -k1 |eps|^2 - k3 e4^2 - k4 e5^2.  The heading
is not controlled: it is the internal dynamics (zero_dynamics).  Only the virtual control nu_d
and the target closed loop are typed here; J comes from ddmr.kinematics.  The torques are
ddmr.dynamics.torque_law's; the numeric law is ddmr.numeric.control_law(law="point_A"); the
checks are in extensions/06_point_A_controller.ipynb.
"""
from __future__ import annotations

import functools

import sympy as sp

from . import control as ctl
from . import kinematics as kin
from .symbols import k1, k3, k4, omega, phi, t, v, x, y

__all__ = ["psi", "jacobian", "reference_position", "reference_velocity", "position_error",
           "virtual_control", "velocity_errors", "lyapunov", "rates", "time_derivative",
           "acceleration_law", "zero_dynamics", "symbolic_outputs"]

#: The heading offset psi = phi_r - phi, the variable of the internal dynamics.
psi = sp.symbols("psi")


def jacobian():
    """J(phi) (2x2) with p_A' = J nu: the first two rows of the paper's S (6) for point A."""
    return sp.ImmutableMatrix(kin.base_velocity_map("A")[:2, :])


def reference_position():
    """p_r = [x_r, y_r]^T, the reference position A is to follow."""
    return sp.ImmutableMatrix([ctl.x_r, ctl.y_r])


def reference_velocity():
    """p_r' (2x1): the reference moves as a unicycle, p_r' = v_r (cos phi_r, sin phi_r).

    Taken from ddmr.kinematics' map for the unicycle point C with (phi, v, omega) replaced by
    the reference's (phi_r, v_r, omega_r).
    """
    S_C = kin.base_velocity_map("C")[:2, :].xreplace({phi: ctl.phi_r})
    return sp.ImmutableMatrix(S_C * sp.Matrix([ctl.v_r, ctl.omega_r]))


def position_error():
    """eps = p_r - p_A (2x1), in the inertial frame."""
    return sp.ImmutableMatrix(reference_position() - sp.Matrix([x, y]))


@functools.lru_cache(maxsize=None)
def virtual_control():
    """nu_d = [v_d, omega_d]^T = J^-1 (p_r' + k1 eps) (2x1), the design choice of step 1.

    With nu = nu_d, eps' = p_r' - J nu_d = -k1 eps.
    """
    J = sp.Matrix(jacobian())
    det = sp.trigsimp(J.det())  # = d: J is invertible exactly when d != 0
    target = sp.Matrix(reference_velocity()) + k1 * sp.Matrix(position_error())
    # adj(J) / det rather than J.inv(): no trigsimp, which would divide by cos(phi)
    return sp.ImmutableMatrix((J.adjugate() * target / det).applyfunc(sp.expand))


def velocity_errors():
    """e = [e4, e5]^T = nu_d - nu (2x1)."""
    return sp.ImmutableMatrix(virtual_control() - kin.nu_vector())


def lyapunov():
    """V = |eps|^2 / 2 + |e|^2 / 2."""
    eps, e = position_error(), velocity_errors()
    return (eps.dot(eps) + e.dot(e)) / 2


def rates():
    """{derivative: rate} along the motion: A's kinematics (6), the reference's, nu' = u.

    x', y', phi' of A from ddmr.kinematics (point "A"); x_r', y_r', phi_r' of the unicycle
    reference; v', omega' written u1, u2 (the closed loop nu' = u of (12)); v_r', omega_r'
    written as ddmr.control's v_r_dot, omega_r_dot.
    """
    of_A = dict(zip((x, y, phi), kin.base_velocity_map("A") * kin.nu_vector()))
    of_reference = dict(zip((ctl.x_r, ctl.y_r), reference_velocity()))
    return {**{q.diff(t): rate for q, rate in (*of_A.items(), *of_reference.items())},
            ctl.phi_r.diff(t): ctl.omega_r, v.diff(t): ctl.u1, omega.diff(t): ctl.u2,
            ctl.v_r.diff(t): ctl.v_r_dot, ctl.omega_r.diff(t): ctl.omega_r_dot}


def time_derivative(expr):
    """d/dt of an expression in the state, the reference and their velocities, along rates()."""
    derivative = sp.sympify(expr).diff(t).xreplace(rates())
    if derivative.has(sp.Derivative):
        raise ValueError(f"expr must be a function of the state and the reference only, got {expr!r}")
    return sp.expand(derivative)


@functools.lru_cache(maxsize=None)
def acceleration_law():
    """The point-A law (u1, u2) = nu': u = nu_d' + J^T eps + diag(k3, k4) e (step 2's choice).

    It makes e' = nu_d' - u = -J^T eps - diag(k3, k4) e, which cancels the cross term
    eps^T J e of V' and leaves V' = -k1 eps^T eps - k3 e4^2 - k4 e5^2.  nu_d' is taken along
    rates(); it contains v, omega and the reference's v_r', omega_r', but no derivative of
    the robot's own velocity.

    Returns
    -------
    tuple of sympy.Expr
        (u1, u2) in x, y, phi, v, omega, the reference (x_r, y_r, phi_r, v_r, omega_r,
        v_r_dot, omega_r_dot), d and the gains k1, k3, k4.

    Raises
    ------
    RuntimeError
        If nu_d' depends on the robot's acceleration (a guard on the derivation).

    Examples
    --------
    A at rest at the origin, heading along y, and a reference at rest 1 m ahead of A, then
    1 m to its left:

    >>> import sympy as sp
    >>> from ddmr import control as ctl, point_a_control as pa
    >>> from ddmr.symbols import d, k1, k4, omega, phi, v, x, y
    >>> law = pa.acceleration_law()
    >>> up = sp.pi / 2
    >>> rest = {x: 0, y: 0, phi: up, v: 0, omega: 0, ctl.phi_r: up, ctl.v_r: 0,
    ...         ctl.omega_r: 0, ctl.v_r_dot: 0, ctl.omega_r_dot: 0}
    >>> [u.xreplace({**rest, ctl.x_r: 0, ctl.y_r: 1}) for u in law]
    [k1*k3 + 1, 0]
    >>> u1, u2 = (u.xreplace({**rest, ctl.x_r: -1, ctl.y_r: 0}) for u in law)
    >>> u1, sp.simplify(u2 - (d + k1 * k4 / d)) == 0
    (0, True)
    """
    nu_d_dot = virtual_control().applyfunc(time_derivative)
    if nu_d_dot.has(ctl.u1) or nu_d_dot.has(ctl.u2):
        raise RuntimeError("nu_d' must not depend on the robot's acceleration")
    law = (sp.Matrix(nu_d_dot) + jacobian().T * sp.Matrix(position_error())
           + sp.diag(k3, k4) * sp.Matrix(velocity_errors()))
    return tuple(kin.tidy(u) for u in law)   # sin(phi) at most linear: the canonical form


@functools.lru_cache(maxsize=None)
def zero_dynamics():
    """psi' on eps = 0, e = 0, with psi = phi_r - phi: the heading's internal dynamics.

    On that manifold nu = nu_d with eps = 0, so omega = omega_d(eps = 0) and
    psi' = omega_r - omega_d = omega_r - (v_r / d) sin(psi).  Returned in psi, v_r, omega_r
    and d.  Stable about sin(psi) = d omega_r / v_r when v_r > 0 and |d omega_r / v_r| < 1: the
    heading settles a little behind the path's (about 0.04 rad in the paper's scenario), so
    A's path, not C's, coincides with the reference.  Driving backwards (v_r < 0) the same
    equilibrium is unstable.
    """
    on_path = {x: ctl.x_r, y: ctl.y_r}
    omega_d = virtual_control()[1].xreplace(on_path)
    expr = (ctl.omega_r - omega_d).xreplace({ctl.phi_r: phi + psi})
    return sp.trigsimp(sp.expand(sp.expand_trig(expr)))


# --- what ddmr.numeric's point-A law computes --------------------------------------------------

def symbolic_outputs():
    """[u1, u2, x_e, y_e, phi_e, e4, e5] as symbolic expressions (ddmr.layout.LAW_OUTPUTS' order).

    x_e, y_e, phi_e are the error pose (14) of A (robot frame), for comparison with the paper's
    law; e4, e5 are this law's velocity errors nu_d - nu.
    """
    e4, e5 = velocity_errors()
    return [*acceleration_law(), *ctl.error_pose("corrected"), e4, e5]
