"""ddmr.display, ddmr.calculus and ddmr.schematic: the helpers of the derivation notebooks."""
import math

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, calculus, control, display, schematic
from ddmr.symbols import phi


def test_is_zero_uses_the_pythagorean_identity_only():
    assert calculus.is_zero(sp.sin(phi) ** 2 + sp.cos(phi) ** 2 - 1)
    assert calculus.is_zero(sp.Matrix([0, sp.sin(phi) ** 2 - 1 + sp.cos(phi) ** 2]))
    assert not calculus.is_zero(sp.sin(phi) - sp.cos(phi))
    assert not calculus.is_zero(sp.Matrix([0, sp.sin(phi)]))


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
