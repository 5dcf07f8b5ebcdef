"""ddmr.dynamics: Lagrange equations (7)-(9), the reduced model (10), multipliers, (11).

The reference values are computed here, independently of ddmr, from the Newton-Euler
equations of the base and the two wheels with the ground forces as unknowns (numpy), so a
sign or a factor changed in the symbolic model fails these tests.
"""
import math
import random
import re

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, RobotParameters
from ddmr import dynamics as dyn
from ddmr import kinematics as kin
from ddmr import numeric
from ddmr.symbols import PARAMETERS, omega, phi, substitutions, t, tau_L, tau_R, v

POINTS = ("A", "C")
OTHER = RobotParameters(m_a=7.0, m_w=1.3, I_a=0.25, I_m=0.02, I_w=0.015, L=0.21, d=0.11,
                        R=0.08, k1=1.0, k2=1.0, k3=1.0, k4=1.0)
STATES = [  # (phi, v, omega, tau_R, tau_L)
    (0.0, 0.0, 0.0, 0.1, 0.1),
    (0.3, 1.0, 2.0, 0.1, -0.2),
    (-2.0, -0.7, 3.5, -0.05, 0.4),
    (1.1, 2.0, -1.5, 0.3, 0.3),
]


def newton_euler(p, v, omega, tau_R, tau_L):
    """[v', omega', F_lat, F_R, F_L] from Newton-Euler, written in the robot frame (e, n).

    C = axle midpoint, moving as v e (no lateral slip), so a_C = v' e + v omega n; a body
    point at (a, b) in (e, n) from C has a = a_C + omega' k x r - omega^2 r.  Ground forces
    on the robot: F_lat along n (both wheels, acting on the axle line), F_R, F_L along e
    at the wheels.  Unknowns x = [v', omega', F_lat, F_R, F_L].
    """
    A = np.zeros((5, 5))
    b = np.zeros(5)
    # forward, sum m a . e = F_R + F_L: m_a (v' - d omega^2) + 2 m_w v'
    A[0] = [p.m_a + 2 * p.m_w, 0, 0, -1, -1]
    b[0] = p.m_a * p.d * omega**2
    # lateral, sum m a . n = F_lat: m_a (v omega + d omega') + 2 m_w v omega
    A[1] = [0, p.m_a * p.d, -1, 0, 0]
    b[1] = -(p.m_a + 2 * p.m_w) * v * omega
    # moments about C: sum r x m a + (I_a + 2 I_m) omega' = L (F_R - F_L)
    A[2] = [0, p.I_a + 2 * p.I_m + p.m_a * p.d**2 + 2 * p.m_w * p.L**2, 0, -p.L, p.L]
    b[2] = -p.m_a * p.d * v * omega
    # wheel spins: I_w theta'' = tau - R F, with theta_R'' = (v' + L omega')/R
    A[3] = [p.I_w / p.R, p.I_w * p.L / p.R, 0, p.R, 0]
    b[3] = tau_R
    A[4] = [p.I_w / p.R, -p.I_w * p.L / p.R, 0, 0, p.R]
    b[4] = tau_L
    return np.linalg.solve(A, b)


def kinetic_energy_by_bodies(p, v, omega):
    """Sum of the bodies' kinetic energies, computed from their velocities in (e, n)."""
    base = 0.5 * p.m_a * (v**2 + (p.d * omega)**2) + 0.5 * p.I_a * omega**2
    wheels = sum(0.5 * p.m_w * (v + s * p.L * omega)**2 + 0.5 * p.I_w * ((v + s * p.L * omega) / p.R)**2
                 + 0.5 * p.I_m * omega**2 for s in (1, -1))
    return base + wheels


@pytest.mark.parametrize("params", [TABLE_I, OTHER], ids=["table_I", "other"])
@pytest.mark.parametrize("point", POINTS)
@pytest.mark.parametrize("state", STATES)
@pytest.mark.slow
def test_numeric_model_against_newton_euler(params, point, state):
    ph, vv, om, tR, tL = state
    model = numeric.numeric_model(params, "math", point)
    ref = newton_euler(params, vv, om, tR, tL)
    assert model.nu_dot(vv, om, tR, tL) == pytest.approx(ref[:2], rel=1e-12, abs=1e-12)
    assert model.multipliers(ph, vv, om, tR, tL) == pytest.approx(ref[2:], rel=1e-12, abs=1e-12)
    assert model.kinetic_energy(vv, om) == pytest.approx(kinetic_energy_by_bodies(params, vv, om))


@pytest.mark.parametrize("point", POINTS)
@pytest.mark.slow
def test_torque_law_closes_the_loop(point):
    model = numeric.numeric_model(OTHER, "math", point)
    rng = random.Random(7)
    for _ in range(10):
        vv, om, a1, a2 = (rng.uniform(-3, 3) for _ in range(4))
        tau = model.torques(vv, om, a1, a2)
        # the Newton-Euler plant, driven by the torque law, accelerates as commanded
        assert newton_euler(OTHER, vv, om, *tau)[:2] == pytest.approx([a1, a2], rel=1e-12, abs=1e-12)


def test_power_balance_numerically():
    """d/dt T = tau . [theta_R', theta_L'] along the model (central differences of T)."""
    p, model, h = TABLE_I, numeric.numeric_model(TABLE_I), 1e-6
    for _, vv, om, tR, tL in STATES:
        vd, od = model.nu_dot(vv, om, tR, tL)
        dT_dv = (model.kinetic_energy(vv + h, om) - model.kinetic_energy(vv - h, om)) / (2 * h)
        dT_do = (model.kinetic_energy(vv, om + h) - model.kinetic_energy(vv, om - h)) / (2 * h)
        power = tR * (vv + p.L * om) / p.R + tL * (vv - p.L * om) / p.R
        assert dT_dv * vd + dT_do * od == pytest.approx(power, rel=1e-7, abs=1e-9)


@pytest.mark.parametrize("point", POINTS)
def test_reduced_mass_matrix_is_S_T_M_S_at_random_states(point):
    eqs, red = dyn.lagrange_equations(point), dyn.reduced_model(point)
    values = substitutions(OTHER)
    M = sp.lambdify(phi, eqs.M.xreplace(values), "numpy")
    S = sp.lambdify(phi, red.S.xreplace(values), "numpy")
    M_nu = np.array(red.M_nu.xreplace(values), dtype=float)
    for ph in np.linspace(-3, 3, 7):
        Sn = np.asarray(S(ph), dtype=float)
        assert Sn.T @ np.asarray(M(ph), dtype=float) @ Sn == pytest.approx(M_nu, rel=1e-12, abs=1e-12)
    assert np.all(np.linalg.eigvalsh(M_nu) > 0)


@pytest.mark.slow
def test_reduced_model_is_the_same_about_A_and_C():
    a, c = dyn.reduced_model("A"), dyn.reduced_model("C")
    for name in ("M_nu", "V_nu", "B_nu", "M_hat", "V_hat", "M_bar", "V_bar", "nu_dot"):
        assert sp.expand(getattr(a, name) - getattr(c, name)) == sp.zeros(*getattr(a, name).shape), name
    assert sp.expand(dyn.multipliers("A") - dyn.multipliers("C")) == sp.zeros(3, 1)


@pytest.mark.parametrize("point", POINTS)
def test_lagrange_structure(point):
    eqs = dyn.lagrange_equations(point)
    qd = kin.q_dot_vector()
    assert eqs.M == eqs.M.T
    assert sp.expand(eqs.V * qd - eqs.h) == sp.zeros(5, 1)
    N = eqs.M.diff(t) - 2 * eqs.V  # skew-symmetric for the Christoffel choice of V
    assert sp.expand(N + N.T) == sp.zeros(5, 5)
    assert eqs.B == sp.Matrix([[0, 0], [0, 0], [0, 0], [1, 0], [0, 1]])


def test_reduced_mass_matrix_positive_definite_for_random_parameters():
    rng = random.Random(11)
    M_nu = dyn.reduced_model("A").M_nu
    for _ in range(20):
        values = {s: rng.uniform(1e-3, 5.0) for s in PARAMETERS}
        assert np.all(np.linalg.eigvalsh(np.array(M_nu.xreplace(values), dtype=float)) > 0)


def test_multipliers_do_not_depend_on_heading():
    assert not dyn.multipliers("A").has(phi)
    model = numeric.numeric_model(TABLE_I)
    assert model.multipliers(0.0, 1.0, 2.0, 0.1, 0.2) == pytest.approx(
        model.multipliers(2.5, 1.0, 2.0, 0.1, 0.2), rel=1e-13, abs=0)


def test_numpy_backend_matches_math_on_arrays():
    scalar, batch = numeric.numeric_model(TABLE_I, "math"), numeric.numeric_model(TABLE_I, "numpy")
    states = np.array(STATES)
    ph, vv, om, tR, tL = states.T
    vd, od = batch.nu_dot(vv, om, tR, tL)
    l1, l2, l3 = batch.multipliers(ph, vv, om, tR, tL)
    energy = batch.kinetic_energy(vv, om)
    t1, t2 = batch.torques(vv, om, tR, tL)
    # abs=1e-12 (approx's default, written out): some of these are 0, and the sums cancel
    for i, (p_, v_, o_, r_, l_) in enumerate(STATES):
        assert (vd[i], od[i]) == pytest.approx(scalar.nu_dot(v_, o_, r_, l_), rel=1e-13, abs=1e-12)
        assert (l1[i], l2[i], l3[i]) == pytest.approx(scalar.multipliers(p_, v_, o_, r_, l_),
                                                      rel=1e-13, abs=1e-12)
        assert energy[i] == pytest.approx(scalar.kinetic_energy(v_, o_), rel=1e-13, abs=1e-12)
        assert (t1[i], t2[i]) == pytest.approx(scalar.torques(v_, o_, r_, l_), rel=1e-13, abs=1e-12)


def test_math_backend_returns_floats():
    model = numeric.numeric_model(TABLE_I)
    out = model.nu_dot(1.0, 2.0, 0.1, 0.2) + model.torques(1.0, 2.0, 0.3, 0.4)
    assert all(isinstance(x, float) and math.isfinite(x) for x in out)


def test_symbolic_torque_law_uses_the_exported_inputs():
    tau = dyn.torque_law()
    assert tau.free_symbols >= {dyn.u1, dyn.u2}
    assert tau.has(v) and tau.has(omega) and not tau.has(tau_R) and not tau.has(tau_L)


@pytest.mark.parametrize("func", [dyn.kinetic_energy, dyn.lagrange_equations, dyn.reduced_model,
                                  dyn.multipliers, dyn.torque_law])
@pytest.mark.parametrize("bad", ["B", 3, ["A"]])
def test_bad_point_names_the_value(func, bad):
    with pytest.raises(ValueError, match=re.escape(f"point must be one of ('A', 'C'), got {bad!r}")):
        func(bad)


def test_bad_backend_and_point_in_numeric_model():
    with pytest.raises(ValueError, match=r"backend must be one of \('math', 'numpy'\), got 'fortran'"):
        numeric.numeric_model(TABLE_I, "fortran")
    with pytest.raises(ValueError, match="got 'Q'"):
        numeric.numeric_model(TABLE_I, "math", "Q")
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        numeric.numeric_model({"m_a": 10.0})
