"""The verdicts of a robot's report, each moved across its line by its input."""
import math

import numpy as np
import pytest
import sympy as sp

from ddmr.expressions import Reference, bounds, parse_expression
from ddmr.symbols import t
from ddmr.verdicts import hypotheses

#: Interval arithmetic over thousands of pieces and SymPy's limits: seconds each.
pytestmark = pytest.mark.slow


def _reference(v_r, omega_r):
    return Reference.from_expressions(parse_expression(v_r), parse_expression(omega_r))


# --- certified bounds -------------------------------------------------------------------------

@pytest.mark.parametrize("text, end", [
    ("1.5 + 0.3*cos(t)", 2 * math.pi), ("1 + 0.2*sin(t)*cos(3*t)", 2 * math.pi),
    ("exp(sin(t)) - 1/(2 + cos(2*t))", 2 * math.pi), ("tanh(t - 3) + atan(t) - cosh(t/4)", 8.0),
    ("sqrt(t + 1)*sinh(t/5) - t**3/100", 6.0), ("log(1 + t) * tan(t/4)", 5.0),
])
def test_bounds_hold_the_range_and_are_tight(text, end):
    low, high = bounds(parse_expression(text), 0, end)
    grid = np.linspace(0.0, end, 200_001)
    values = sp.lambdify(t, parse_expression(text), modules="numpy")(grid)
    assert low <= values.min() and values.max() <= high       # they hold every sampled value
    span = values.max() - values.min()
    assert values.min() - low < 0.01 * span and high - values.max() < 0.01 * span


def test_a_constant_is_bounded_in_one_evaluation(monkeypatch):
    from ddmr import expressions

    calls = []
    enclosure = expressions._enclosure

    def counted(expression):   # each evaluation of an expression's enclosure, with the piece
        enclose = enclosure(expression)
        return lambda piece: calls.append((expression, piece)) or enclose(piece)

    monkeypatch.setattr(expressions, "_enclosure", counted)
    constant = parse_expression("2 + 3/7")  # 17/7: not a binary fraction, so its interval is wide
    low, high = bounds(constant, 0, 10)
    assert low <= 17 / 7 <= high and high - low < 1e-15
    assert [e for e, piece in calls if piece is not None] == [constant]   # not one per piece
    calls.clear()
    ramp = parse_expression("2 + t/7")
    bounds(ramp, 0, 10)
    assert sum(e == ramp and piece is not None for e, piece in calls) == expressions.BOUND_PIECES


def test_bounds_are_those_of_each_piece_evaluated_from_scratch():
    # the enclosure is built once and evaluated on every piece: the same bits as evaluating
    # each node of the expression again for each piece, in plain mpmath.iv
    import mpmath

    from ddmr import expressions

    text, end = "exp(sin(t)) - 1/(2 + cos(2*t)) + 0.3*t**2*atan(t/3)", 5.0
    pieces = 64
    with mpmath.workprec(60):
        width = mpmath.iv.mpf(end) / pieces
        lo, hi = math.inf, -math.inf
        for i in range(pieces):
            x = mpmath.iv.mpf([(i * width).a, ((i + 1) * width).b])
            value = (mpmath.iv.exp(mpmath.iv.sin(x)) + (-1) * (2 + mpmath.iv.cos(2 * x)) ** -1
                     + mpmath.iv.mpf("0.3") * x ** 2 * expressions._INTERVAL_FUNCTIONS[sp.atan](x / 3))
            lo, hi = min(lo, float(value.a)), max(hi, float(value.b))
    assert bounds(parse_expression(text), 0, end, pieces=pieces) == (lo, hi)


def test_bounds_of_a_pole_are_infinite():
    assert bounds(parse_expression("tan(t)"), 0, 2) == (-math.inf, math.inf)
    assert bounds(parse_expression("sqrt(t - 1)"), 0, 2) == (-math.inf, math.inf)


# --- (A1) and (A2) ---------------------------------------------------------------------------

@pytest.mark.parametrize("v_r, omega_r, a1, a2, why", [
    ("2", "2 + sin(t)", "met", "met", "|v_r| >= 2 m/s over one period [0, 6.28319 s]"),
    ("1.5 + 0.3*cos(t)", "1 + 0.5*sin(2*t)", "met", "met", "|v_r| >= 1.2 m/s"),
    ("-1", "0.5", "met", "met", "|v_r| >= 1 m/s"),                      # backwards, a circle
    ("0.5", "0", "met", "met", "|v_r| >= 0.5 m/s"),                     # a line
    ("0", "2", "met", "broken", "v_r = 0 throughout"),                  # a constant turn
    ("0", "0", "met", "broken", "v_r = 0 throughout"),                  # a reference at rest
    ("cos(t)", "1", "met", "broken", "v_r = 0 at t = 1.5708 s"),
    ("1 + exp(-t)", "0", "undecided", "undecided", "which says nothing of later times"),
    ("1 + 0.2*t", "1", "broken", "undecided", "which says nothing of later times"),
    ("2 + sin(t)", "sin(sqrt(2)*t)", "undecided", "undecided", "|v_r| >= 1 m/s over [0, t_final"),
    ("1 - 0.1*t", "0", "broken", "broken", "v_r = 0 at t = 9.9"),
])
def test_each_hypothesis_is_decided_by_the_reference(v_r, omega_r, a1, a2, why):
    found = hypotheses(_reference(v_r, omega_r), 12.0)
    assert (found.a1, found.a2) == (a1, a2), (found.why_a1, found.why_a2)
    assert why in found.why_a2


def test_a_reference_that_slows_to_zero_moves_a2_across_its_line():
    # v_r = 1 + a cos t: |v_r| >= 1 - a > 0 for a < 1, and v_r = 0 at t = pi for a = 1
    assert hypotheses(_reference("1 + 0.99*cos(t)", "1"), 10.0).a2 == "met"
    assert hypotheses(_reference("1 + 1.0*cos(t)", "1"), 10.0).a2 == "broken"
    assert hypotheses(_reference("1 + 0.99*cos(t)", "1"), 10.0).v_min == pytest.approx(0.01,
                                                                                        abs=1e-3)


def test_the_bounds_of_a1_are_certified_over_a_period():
    found = hypotheses(_reference("1.5 + 0.3*cos(t)", "1 + 0.5*sin(2*t)"), 10.0)
    assert found.v_r_max == pytest.approx(1.8, abs=2e-3) and found.v_r_max >= 1.8
    assert found.v_min == pytest.approx(1.2, abs=2e-3) and found.v_min <= 1.2
    assert found.omega_r_max == pytest.approx(1.5, abs=2e-3) and found.omega_r_max >= 1.5
    assert found.v_r_dot_max == pytest.approx(0.3, abs=2e-3) and found.v_r_dot_max >= 0.3
