"""ddmr.kinematics: positions, constraints (4), velocity maps (6), the A <-> C change."""
import math
import random
import re

import pytest
import sympy as sp

from ddmr import kinematics as kin
from ddmr.symbols import L, R, d, omega, phi, t, v

POINTS = ("A", "C")
GEOMETRY = {L: 0.1, d: 0.04, R: 0.025}


def _is_zero(matrix):
    return sp.Matrix(matrix).applyfunc(lambda e: sp.simplify(e)) == sp.zeros(*matrix.shape)


@pytest.mark.parametrize("point", POINTS)
def test_constraints_annihilate_the_velocity_map(point):
    assert kin.constraint_matrix(point).shape == (3, 5)
    assert kin.velocity_map(point).shape == (5, 2)
    assert _is_zero(kin.constraint_matrix(point) * kin.velocity_map(point))


@pytest.mark.parametrize("point", POINTS)
def test_geometry_of_the_points(point):
    pos = kin.point_positions(point)
    e = sp.Matrix([sp.cos(phi), sp.sin(phi)])
    assert sp.simplify(e.dot(pos["A"] - pos["C"]) - d) == 0  # A is d ahead of C
    for wheel, side in (("P_R", -1), ("P_L", 1)):
        r = pos[wheel] - pos["C"]
        assert sp.simplify(r.dot(r) - L**2) == 0
        assert sp.simplify(r.dot(e)) == 0
        cross = e[0] * r[1] - e[1] * r[0]  # > 0: left of the heading
        assert sp.simplify(cross - side * L) == 0


@pytest.mark.parametrize("point", POINTS)
def test_velocity_map_against_rigid_body_kinematics(point):
    """q' = S nu at random states against v_P = v e + omega k x (P - C) computed here."""
    rng = random.Random(3)
    for _ in range(5):
        ph, vv, om = rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-4, 4)
        e = (math.cos(ph), math.sin(ph))
        n = (-math.sin(ph), math.cos(ph))
        values = {**GEOMETRY, phi: ph, v: vv, omega: om}
        qd = [float(c) for c in (kin.velocity_map(point) * kin.nu_vector()).subs(values)]
        dd, LL, RR = GEOMETRY[d], GEOMETRY[L], GEOMETRY[R]
        ref = (dd, 0.0) if point == "A" else (0.0, 0.0)  # reference point in (e, n) coordinates
        v_ref = [vv * e[i] + om * ref[0] * n[i] for i in range(2)]
        assert qd[0] == pytest.approx(v_ref[0]) and qd[1] == pytest.approx(v_ref[1])
        assert qd[2] == pytest.approx(om)
        assert qd[3] == pytest.approx((vv + LL * om) / RR)  # right wheel rolls at v + L omega
        assert qd[4] == pytest.approx((vv - LL * om) / RR)


def test_printed_constraint_matrix_about_A():
    """(4) as printed (typed here as the thing under test) equals the derived Lambda."""
    s, c = sp.sin(phi), sp.cos(phi)
    printed = sp.Matrix([[-s, c, -d, 0, 0], [c, s, L, -R, 0], [c, s, -L, 0, -R]])
    assert kin.constraint_matrix("A") == printed


def test_wheel_rate_map():
    T = kin.wheel_rate_map()
    assert T == kin.velocity_map("C")[3:, :]
    assert sp.simplify(T * sp.Matrix([R / 2, R / (2 * L)]) - sp.Matrix([1, 0])) == sp.zeros(2, 1)


def test_coordinate_change_transforms_lambda_and_S():
    q_A, J = kin.coordinate_change("C", "A")
    assert q_A[0] == kin.q_vector()[0] + d * sp.cos(phi)
    assert _is_zero(kin.constraint_matrix("A") * J - kin.constraint_matrix("C"))
    assert _is_zero(J * kin.velocity_map("C") - kin.velocity_map("A"))
    q_C, J_back = kin.coordinate_change("A", "C")
    assert _is_zero(J_back * J - sp.eye(5))
    assert q_C[1] == kin.q_vector()[1] - d * sp.sin(phi)


def test_ddmr_s_dynamicsymbols_are_sympy_mechanics_own():
    # a notebook mixes the two: the same expressions, differentiated by the same t
    from sympy.physics.mechanics import dynamicsymbols

    from ddmr import symbols
    assert symbols.t == dynamicsymbols._t
    for names in ("x y phi", "v", "x_e, y_e"):
        ours, theirs = symbols.dynamicsymbols(names), dynamicsymbols(names)
        assert ours == theirs and sp.srepr(ours) == sp.srepr(theirs), names
    assert sp.diff(symbols.x * symbols.phi, t) == sp.diff(dynamicsymbols("x") * dynamicsymbols("phi"), t)


def test_vectors():
    assert kin.q_vector().shape == (5, 1)
    assert kin.nu_vector() == sp.Matrix([v, omega])
    assert kin.q_dot_vector()[2] == phi.diff(t) != 0


@pytest.mark.parametrize("func", [kin.point_positions, kin.constraint_matrix, kin.velocity_map,
                                  kin.base_velocity_map, kin.point_velocities])
@pytest.mark.parametrize("bad", ["B", "a", "", "centre", None, ["A"]])
def test_bad_point_names_the_value(func, bad):
    with pytest.raises(ValueError, match=re.escape(f"point must be one of ('A', 'C'), got {bad!r}")):
        func(bad)


def test_bad_coordinate_change():
    with pytest.raises(ValueError, match="'D'"):
        kin.coordinate_change("C", "D")
    with pytest.raises(ValueError, match="'X'"):
        kin.coordinate_change("X", "A")


def test_trig_reduce_is_the_remainder_on_division_by_sin2_plus_cos2_minus_1():
    # the remainder by sympy.rem, the form trig_reduce computed before it went term by term
    s, c = sp.symbols("s c")
    x_dot = sp.Function("x")(t).diff(t)
    rng = random.Random(7)
    for _ in range(20):
        poly = sum(rng.randint(-3, 3) * s**rng.randint(0, 6) * c**rng.randint(0, 4)
                   * rng.choice([1, d, L * v, x_dot, omega**2 / R]) for _ in range(6))
        remainder = sp.expand(sp.rem(sp.expand(poly), s**2 + c**2 - 1, s))
        reduced = kin.trig_reduce(poly.subs({s: sp.sin(phi), c: sp.cos(phi)}))
        assert sp.expand(reduced - remainder.subs({s: sp.sin(phi), c: sp.cos(phi)})) == 0, poly
        assert sp.degree(reduced.subs(sp.sin(phi), s), s) <= 1
