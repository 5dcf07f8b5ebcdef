"""ddmr.point_a_control: the point-A law against one written out by hand, its Lyapunov identity,
its internal dynamics, and bad input.

The expected values are written here from the design (nu_d = J^-1 (p_r' + k1 eps),
u = nu_d' + J^T eps + diag(k3, k4) e) with J^-1 and its time derivative typed out by hand; none
is computed by ddmr.point_a_control.
"""
import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, control, numeric, point_a_control as pac
from ddmr.codegen import LoopConfig
from ddmr.symbols import d, k1, k3, k4, phi, t

POINT_A = LoopConfig(law="point_A")

OTHER = dataclasses.replace(TABLE_I, d=0.07, k1=2.0, k3=6.0, k4=3.0)


def random_states(n=200, seed=7):
    """Columns (x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot)."""
    rng = np.random.default_rng(seed)
    high = np.array([2, 2, math.pi, 3, 3, 2, 2, math.pi, 3, 3, 2, 2])
    return rng.uniform(-high, high, size=(n, 12)).T


def by_hand(s, p):
    x, y, ph, v, w, xr, yr, pr, vr, wr, vrd, wrd = s
    c, si = np.cos(ph), np.sin(ph)
    ex, ey = xr - x, yr - y                                   # eps = p_r - p_A
    prx, pry = vr * np.cos(pr), vr * np.sin(pr)               # p_r'
    ax, ay = prx + p.k1 * ex, pry + p.k1 * ey                 # p_r' + k1 eps
    v_d = c * ax + si * ay                                    # J^-1 = [[c, s], [-s/d, c/d]]
    w_d = (-si * ax + c * ay) / p.d
    e4, e5 = v_d - v, w_d - w
    # d/dt (p_r' + k1 eps) = p_r'' + k1 (p_r' - J nu)
    ppx = vrd * np.cos(pr) - vr * wr * np.sin(pr) + p.k1 * (prx - (v * c - p.d * w * si))
    ppy = vrd * np.sin(pr) + vr * wr * np.cos(pr) + p.k1 * (pry - (v * si + p.d * w * c))
    # d/dt J^-1 = omega [[-s, c], [-c/d, -s/d]]
    v_d_dot = w * (-si * ax + c * ay) + c * ppx + si * ppy
    w_d_dot = w * (-c * ax - si * ay) / p.d + (-si * ppx + c * ppy) / p.d
    u1 = v_d_dot + (c * ex + si * ey) + p.k3 * e4             # J^T eps = [c ex + s ey, d(-s ex + c ey)]
    u2 = w_d_dot + p.d * (-si * ex + c * ey) + p.k4 * e5
    x_e = c * ex + si * ey
    y_e = -si * ex + c * ey
    return np.array([u1, u2, x_e, y_e, pr - ph, e4, e5])


@pytest.mark.parametrize("params", [TABLE_I, OTHER], ids=["table_I", "other"])
def test_law_equals_the_law_written_by_hand(params):
    states = random_states()
    expected = by_hand(states, params)
    scalar = numeric.control_law(params, POINT_A)
    got = np.array([scalar(*column) for column in states.T]).T
    np.testing.assert_allclose(got, expected, rtol=1e-11, atol=1e-9)
    arrays = np.array(numeric.control_law(params, POINT_A, backend="numpy")(*states))
    np.testing.assert_allclose(arrays, expected, rtol=1e-11, atol=1e-9)


@pytest.mark.slow
def test_lyapunov_derivative_is_negative_definite_in_eps_and_e():
    V_dot = pac.time_derivative(pac.lyapunov()).xreplace(dict(zip((control.u1, control.u2),
                                                                  pac.acceleration_law())))
    eps, e = pac.position_error(), pac.velocity_errors()
    target = -k1 * eps.dot(eps) - k3 * e[0] ** 2 - k4 * e[1] ** 2
    S, C = sp.symbols("S C")  # the residual, a polynomial in sin(phi), vanishes modulo sin^2 + cos^2 = 1
    residual = sp.expand((V_dot - target).xreplace({sp.sin(phi): S, sp.cos(phi): C}))
    assert sp.expand(sp.rem(residual, S**2 + C**2 - 1, S)) == 0


def test_jacobian_is_invertible_exactly_when_d_is_not_zero():
    assert sp.trigsimp(pac.jacobian().det()) == d


def test_internal_dynamics_of_the_heading():
    assert sp.expand(pac.zero_dynamics() - (control.omega_r - control.v_r * sp.sin(pac.psi) / d)) == 0


def test_time_derivative_refuses_unknown_functions():
    f = sp.Function("f")(t)
    with pytest.raises(ValueError, match="expr"):
        pac.time_derivative(f)


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(params="table"), TypeError, "params must be a RobotParameters"),
    (dict(params=dataclasses.replace(TABLE_I, d=0.0)), ValueError, r"d \(the point-A law needs d > 0"),
    (dict(params=TABLE_I, backend="torch"), ValueError, "backend"),
])
def test_bad_input(kwargs, error, message):
    with pytest.raises(error, match=message):
        numeric.control_law(loop=POINT_A, **kwargs)
