"""ddmr.control: the law against an independent implementation, the identity (28), the variants.

The expected values here are written out by hand from the paper's (14), (20) and the corrected
(27), or follow from the robot's motion by a finite difference; none is computed by ddmr.control.
"""
import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, control, numeric
from ddmr.codegen import LoopConfig
from ddmr.control import phi_e, u1, u2, x_e, y_e
from ddmr.symbols import d, k1, k2, k3, k4, omega, phi, t

GAINS_B = dataclasses.replace(TABLE_I, k1=1.5, k2=4.0, k3=7.0, k4=2.5)


def random_states(n=300, seed=20240605):
    """Columns (x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r_dot, omega_r_dot)."""
    rng = np.random.default_rng(seed)
    low = np.array([-2, -2, -math.pi, -3, -3, -2, -2, -math.pi, -3, -3, -2, -2])
    high = -low
    return rng.uniform(low, high, size=(n, 12)).T


def by_hand(s, params, variant="corrected", error_variant="corrected"):
    """(14), (20) and the corrected (27) written out with numpy; variant="printed" puts v_r for v_r'."""
    x, y, ph, v, w, xr, yr, pr, vr, wr, vrd, wrd = s
    g1, g2, g3, g4 = params.k1, params.k2, params.k3, params.k4
    dx, dy = xr - x, yr - y
    xe = np.cos(ph) * dx + np.sin(ph) * dy
    ye = (-1 if error_variant == "corrected" else 1) * np.sin(ph) * dx + np.cos(ph) * dy
    pe = pr - ph
    e4 = g1 * xe + vr * np.cos(pe) - v
    e5 = g2 * np.sin(pe) + wr + ye * vr - w
    accel = vrd if variant == "corrected" else vr
    U1 = (xe + g1 * (w * ye - v + vr * np.cos(pe)) + accel * np.cos(pe)
          - vr * (wr - w) * np.sin(pe) + g3 * e4)
    U2 = (np.sin(pe) + g2 * (wr - w) * np.cos(pe) + wrd
          + (-xe * w + vr * np.sin(pe)) * vr + ye * vrd + g4 * e5)
    return np.array([U1, U2, xe, ye, pe, e4, e5])


def scalar_outputs(law, states):
    return np.array([law(*column) for column in states.T]).T


@pytest.mark.parametrize("params", [TABLE_I, GAINS_B], ids=["table_I", "other_gains"])
def test_control_law_equals_the_law_written_by_hand(params):
    states = random_states()
    expected = by_hand(states, params)
    np.testing.assert_allclose(scalar_outputs(numeric.control_law(params), states), expected, rtol=1e-12, atol=1e-10)
    batch = np.array(numeric.control_law(params, backend="numpy")(*states))
    np.testing.assert_allclose(batch, expected, rtol=1e-12, atol=1e-10)


def v2_and_rates(s, law, params):
    """V2 (24) by hand, and the state's rates along the robot (point C, nu' = u) and the reference."""
    x, y, ph, v, w, xr, yr, pr, vr, wr, vrd, wrd = s
    _, _, xe, ye, pe, e4, e5 = by_hand(s, params)
    V2 = (xe**2 + ye**2) / 2 + 1 - np.cos(pe) + (e4**2 + e5**2) / 2
    U1, U2 = law(*s)[:2]
    rates = np.array([v * np.cos(ph), v * np.sin(ph), w, U1, U2,
                      vr * np.cos(pr), vr * np.sin(pr), wr, vrd, wrd, 0 * vrd, 0 * wrd])
    return V2, rates, (xe, pe, e4, e5)


@pytest.mark.parametrize("params", [TABLE_I, GAINS_B], ids=["table_I", "other_gains"])
def test_closed_loop_gives_28_along_the_motion(params):
    # dV2/dt by a central difference along the motion equals -k1 x_e^2 - k2 sin^2 phi_e - k3 e4^2 - k4 e5^2.
    law = numeric.control_law(params, backend="numpy")
    states = random_states(n=200, seed=7)
    _, rates, (xe, pe, e4, e5) = v2_and_rates(states, law, params)
    h = 1e-5
    V2_plus = v2_and_rates(states + h * rates, law, params)[0]
    V2_minus = v2_and_rates(states - h * rates, law, params)[0]
    derivative = (V2_plus - V2_minus) / (2 * h)
    expected = -params.k1 * xe**2 - params.k2 * np.sin(pe) ** 2 - params.k3 * e4**2 - params.k4 * e5**2
    np.testing.assert_allclose(derivative, expected, rtol=1e-6, atol=1e-5)


def test_printed_law_differs_by_v_r_for_v_r_dot_in_u1_only():
    states = random_states()
    corrected = scalar_outputs(numeric.control_law(TABLE_I), states)
    printed = scalar_outputs(numeric.control_law(TABLE_I, LoopConfig(law="printed")), states)
    vr, vrd, pe = states[8], states[10], corrected[4]
    np.testing.assert_allclose(printed[0] - corrected[0], (vr - vrd) * np.cos(pe), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(printed[1:], corrected[1:], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(printed, by_hand(states, TABLE_I, variant="printed"), rtol=1e-12, atol=1e-10)


def test_printed_error_pose_flips_the_sign_of_the_sin_term_in_y_e():
    states = random_states()
    law = numeric.control_law(TABLE_I, LoopConfig(error_pose="printed"))
    expected = by_hand(states, TABLE_I, error_variant="printed")
    np.testing.assert_allclose(scalar_outputs(law, states), expected, rtol=1e-12, atol=1e-10)
    x, y, ph, xr, yr = states[[0, 1, 2, 5, 6]]
    np.testing.assert_allclose(expected[3] - by_hand(states, TABLE_I)[3], 2 * np.sin(ph) * (xr - x), atol=1e-12)


def test_rotation_is_orthogonal_and_the_printed_matrix_is_not():
    R = control.rotation(phi)
    assert (R.T * R).applyfunc(sp.trigsimp) == sp.eye(3)
    assert sp.trigsimp(R.det()) == 1
    for angle in np.linspace(-3, 3, 7):
        Rn = np.array(control.rotation(angle), dtype=float)
        np.testing.assert_allclose(Rn.T @ Rn, np.eye(3), atol=1e-15)
        np.testing.assert_allclose(Rn @ [1, 0, 0], [math.cos(angle), math.sin(angle), 0], atol=1e-15)
    printed = control.error_pose("printed").jacobian([control.x_r, control.y_r, control.phi_r])
    assert sp.trigsimp(printed.det() - sp.cos(2 * phi)) == 0


def test_error_dynamics_of_C_and_the_extra_term_of_A():
    C = control.error_dynamics("C")
    expected_C = sp.Matrix([omega * y_e - control.v + control.v_r * sp.cos(phi_e),
                            -x_e * omega + control.v_r * sp.sin(phi_e),
                            control.omega_r - omega])
    assert (C - expected_C).expand() == sp.zeros(3, 1)
    assert (control.error_dynamics("A") - C).expand() == sp.Matrix([0, -d * omega, 0])


def test_symbolic_law_gives_28_and_has_no_derivatives():
    law = control.acceleration_law()
    e4, e5 = control.velocity_errors()
    V2_dot = control.time_derivative(control.lyapunov_V2()).xreplace({u1: law[0], u2: law[1]})
    assert sp.expand(V2_dot + k1 * x_e**2 + k2 * sp.sin(phi_e) ** 2 + k3 * e4**2 + k4 * e5**2) == 0
    assert not any(u.has(sp.Derivative) for u in law)
    printed = control.acceleration_law("printed")
    assert sp.expand(printed[0] - law[0] - (control.v_r - control.v_r_dot) * sp.cos(phi_e)) == 0
    assert sp.expand(printed[1] - law[1]) == 0


def test_control_law_is_built_once():
    assert numeric.control_law(TABLE_I) is numeric.control_law(TABLE_I)


@pytest.mark.parametrize("call, name", [
    (lambda: control.error_pose("typed"), "variant"),
    (lambda: control.error_dynamics("B"), "kinematics"),
    (lambda: control.acceleration_law("as printed"), "variant"),
    (lambda: LoopConfig(law="paper"), "law"),
    (lambda: LoopConfig(error_pose="rotated"), "error_pose"),
    (lambda: numeric.control_law(TABLE_I, backend="jax"), "backend"),
    (lambda: control.time_derivative(control.v.diff(t)), "expr"),
])
def test_bad_input_raises_value_error_naming_the_argument(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call()


@pytest.mark.parametrize("call, name", [
    (lambda: numeric.control_law("TABLE_I"), "params"),
    (lambda: numeric.control_law(TABLE_I, ("printed", "corrected")), "loop"),
])
def test_an_argument_of_the_wrong_type_is_a_type_error_naming_it(call, name):
    with pytest.raises(TypeError, match=rf"^{name} must be a "):
        call()
