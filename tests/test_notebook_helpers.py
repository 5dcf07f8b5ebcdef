"""ddmr.display, ddmr.calculus and ddmr.schematic: the helpers of the derivation notebooks."""
import math
import random

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, calculus, control, display, schematic
from ddmr import kinematics as kin
from ddmr.symbols import d, m_a, omega, phi, t, v, x


def test_is_zero_uses_the_pythagorean_identity_only():
    assert calculus.is_zero(sp.sin(phi) ** 2 + sp.cos(phi) ** 2 - 1)
    assert calculus.is_zero(sp.Matrix([0, sp.sin(phi) ** 2 - 1 + sp.cos(phi) ** 2]))
    assert not calculus.is_zero(sp.sin(phi) - sp.cos(phi))
    assert not calculus.is_zero(sp.Matrix([0, sp.sin(phi)]))


def _random_entry(rng):
    """A polynomial in sin(phi), cos(phi) and tidy's other generators, over a phi-free
    denominator; half of them rewritten by sin^2 + cos^2 = 1 and subtracted (zero)."""
    s, c = sp.sin(phi), sp.cos(phi)
    others = [v, omega, x, d, sp.sin(control.phi_e), sp.cos(control.phi_e), sp.Derivative(x, t)]
    terms = [rng.randint(-3, 3) * s ** rng.randint(0, 4) * c ** rng.randint(0, 3)
             * rng.choice(others) ** rng.randint(0, 2) for _ in range(rng.randint(1, 5))]
    entry = sp.Add(*terms) / rng.choice([1, m_a, m_a + d**2, 2 * d])
    if rng.random() < 0.5:
        return entry
    rewritten = entry.subs(s**2, 1 - c**2) if rng.random() < 0.5 else sp.expand(entry * (s**2 + c**2))
    return entry - rewritten


@pytest.mark.slow   # a hundred canonical forms: about 1 s
def test_is_zero_is_the_canonical_form_being_zero():
    # the exact value at a point of the circle settles the entries that are not zero; tidy's
    # canonical form decides the rest: the two must agree on every entry
    rng = random.Random(2026)
    outcomes = []
    for _ in range(100):
        entry = _random_entry(rng)
        expected = kin.tidy(entry) == 0
        assert calculus.is_zero(entry) == expected, entry
        outcomes.append(expected)
    assert 20 < sum(outcomes) < 80, sum(outcomes)  # both kinds, many times


def test_an_entry_that_is_not_zero_is_told_without_the_canonical_form(monkeypatch):
    def unused(expr):
        raise AssertionError(f"tidy was asked about {expr}")

    s, c = sp.sin(phi), sp.cos(phi)
    wrong_v1_dot = calculus.along_15(calculus.d_dt(control.lyapunov_V1())) + control.x_e * v
    monkeypatch.setattr(kin, "tidy", unused)
    for entry in (s - c, s**4 - c**4, wrong_v1_dot, sp.Matrix([0, s**2 + c**2])):
        assert calculus.is_zero(entry) is False, entry
    with pytest.raises(AssertionError, match="tidy was asked"):   # a zero one needs the proof
        calculus.is_zero(s**2 + c**2 - 1)


def test_a_generator_is_valued_as_tidy_sees_it():
    # tidy expands inside a sine's argument and so takes these two for one generator: the value
    # must not tell them apart
    phi_e = control.phi_e
    entry = sp.sin(phi_e * (1 + d)) - sp.sin(phi_e + d * phi_e)
    assert kin.tidy(entry) == 0 and calculus.is_zero(entry)


@pytest.mark.parametrize("entry", [
    sp.sqrt(v) ** 2 - v, sp.exp(v) * sp.exp(-v) - 1, sp.Float(0.5) * v - v / 2,
    1 / (5 * sp.sin(phi) - 3) - 1 / (5 * sp.sin(phi) - 3), sp.tan(phi) * sp.cos(phi) - sp.sin(phi)])
def test_what_the_exact_value_cannot_settle_is_left_to_tidy(entry, monkeypatch):
    # a square root, exp, a Float, a divisor that is 0 at the point, tan: tidy decides, as before
    asked, tidy = [], kin.tidy
    monkeypatch.setattr(kin, "tidy", lambda expr: asked.append(expr) or tidy(expr))
    assert calculus.is_zero(entry) == (tidy(entry) == 0)
    assert asked, f"{entry} was decided without tidy"


def test_derivative_along_15_agrees_with_the_library():
    for expr in (control.lyapunov_V1(), control.lyapunov_V2(), *control.velocity_errors()):
        assert sp.expand(calculus.along_15(calculus.d_dt(expr)) - control.time_derivative(expr)) == 0


def test_differing_terms_lists_what_only_one_side_has():
    x, y = sp.symbols("x y")
    assert display.differing_terms(x + 2 * y, x + y) == ([2 * y], [y])
    assert display.differing_terms((x + y) ** 2, x**2 + 2 * x * y + y**2) == ([], [])


def test_schematic_geometry_is_the_model_geometry():
    g = schematic.geometry(TABLE_I, (1.0, 2.0, math.pi / 3))
    assert np.allclose(g["A"], (1.0, 2.0))
    assert np.allclose(g["A"] - g["C"], TABLE_I.d * g["e"])
    assert np.allclose(g["P_L"] - g["P_R"], 2 * TABLE_I.L * g["n"])
    behind = 2 * TABLE_I.m_w * TABLE_I.d / TABLE_I.m  # G between C and A (erratum E45)
    assert np.allclose(g["G"], g["A"] - behind * g["e"])


def test_schematic_refuses_bad_input():
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        schematic.geometry("Table I")
    with pytest.raises(ValueError, match="pose"):
        schematic.geometry(TABLE_I, (0.0, float("nan"), 0.0))
    with pytest.raises(ValueError, match="pose"):
        schematic.geometry(TABLE_I, (0.0, 0.0))
