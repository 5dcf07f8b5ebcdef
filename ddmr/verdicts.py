"""Verdicts a roboticist acts on, each computed from a run and its reference, with the number
behind it and the page that justifies it.

hypotheses(reference, t_final)   (A1) and (A2) of derivations/07: met, broken or undecided
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import sympy as sp

from .expressions import bounds, not_finite
from .symbols import t

__all__ = ["STABILITY_PAGE", "Hypotheses", "hypotheses"]

#: The page whose theorem the stability verdicts apply.
STABILITY_PAGE = "derivations/07_stability_proof.ipynb"


@dataclasses.dataclass(frozen=True)
class Hypotheses:
    """(A1) and (A2) of derivations/07 for one reference, each "met", "broken" or "undecided".

    Attributes
    ----------
    a1, a2 : str
        The verdicts.
    why_a1, why_a2 : str
        What decided each, in a sentence.
    over : str
        Where the reference was examined: "one period [0, T]" or "[0, t_final]".
    v_r_max, v_min, omega_r_max, v_r_dot_max : float or None
        The bounds (A1) and (A2) name (m/s, m/s, rad/s, m/s^2), certified by interval
        arithmetic over `over` (ddmr.expressions.bounds): None where they do not exist (v_min
        when (A2) is not met).
    """

    a1: str
    a2: str
    why_a1: str
    why_a2: str
    over: str
    v_r_max: float | None
    v_min: float | None
    omega_r_max: float | None
    v_r_dot_max: float | None

    @property
    def both_met(self):
        return self.a1 == self.a2 == "met"


def _size(low_high):
    low, high = low_high
    return max(abs(low), abs(high))


def _zero_of(expression, end):
    """A time in [0, end] where expression is 0 or changes sign on a fine grid, or None."""
    grid = np.linspace(0.0, float(end), 20_001)
    values = np.broadcast_to(sp.lambdify(t, expression, modules="numpy")(grid), grid.shape)
    hits = np.flatnonzero((values[:-1] == 0) | (np.sign(values[:-1]) != np.sign(values[1:])))
    return None if hits.size == 0 else float(grid[hits[0]])


def _unbounded(expression):
    """Whether |expression| grows without bound as t -> oo, as SymPy's limit finds."""
    try:
        return sp.limit(sp.Abs(expression), t, sp.oo) == sp.oo
    except (NotImplementedError, ValueError, TypeError):
        return False


def hypotheses(reference, t_final):
    """Whether a reference meets (A1) and (A2) of the theorem of derivations/07.

    (A1): v_r, omega_r continuously differentiable and bounded on [0, oo), v_r' bounded (the
    gains positive: every RobotParameters has them).  (A2): |v_r(t)| >= v_min > 0 for all t.

    A periodic reference (a constant one included) is decided over one period, by bounds that
    interval arithmetic certifies; one that is not periodic can break them on [0, t_final] (v_r
    crosses 0) or as t grows (SymPy finds |v_r| -> oo), and is otherwise undecided: nothing on
    [0, t_final] says what it does later.

    Parameters
    ----------
    reference : ddmr.expressions.Reference
        The reference.
    t_final : float
        The run's end (s).

    Returns
    -------
    Hypotheses

    Examples
    --------
    >>> from ddmr.expressions import Reference, parse_expression
    >>> paper = hypotheses(Reference.paper(), 10.0)
    >>> paper.a1, paper.a2, paper.v_min, paper.omega_r_max
    ('met', 'met', 2.0, 3.0)
    >>> turn = Reference.from_expressions(parse_expression("0"), parse_expression("2"))
    >>> hypotheses(turn, 10.0).a2
    'broken'
    >>> ramp = Reference.from_expressions(parse_expression("1 + t"), parse_expression("0"))
    >>> hypotheses(ramp, 10.0).a1
    'broken'
    """
    v_r, omega_r = reference.v_r, reference.omega_r
    v_r_dot = sp.diff(v_r, t)
    period = reference.period
    periodic = period is not None
    end = (2 * sp.pi if period == 0 else period) if periodic else sp.Float(t_final)
    over = f"one period [0, {float(end):.6g} s]" if periodic else f"[0, t_final = {t_final:g} s]"
    ranges = {name: bounds(e, 0, end) for name, e in
              (("v_r", v_r), ("omega_r", omega_r), ("v_r_dot", v_r_dot),
               ("omega_r_dot", sp.diff(omega_r, t)))}
    finite = all(math.isfinite(value) for low_high in ranges.values() for value in low_high)
    sizes = {name: _size(low_high) if finite else None for name, low_high in ranges.items()}

    if periodic and finite:
        a1 = ("met", f"v_r, omega_r and their rates are finite over {over}, and periodic, so "
                     f"bounded for all t")
    elif periodic:
        problem = not_finite(v_r, end) or not_finite(omega_r, end)
        a1 = ("broken", f"{problem}, within {over}") if problem else \
            ("undecided", f"interval arithmetic could not bound v_r, omega_r and their rates "
                          f"over {over}")
    else:
        grows = [name for name, e in (("v_r", v_r), ("omega_r", omega_r), ("v_r'", v_r_dot))
                 if _unbounded(e)]
        a1 = ("broken", f"{', '.join(grows)} grows without bound as t grows") if grows else \
            ("undecided", f"the reference is not periodic: it is C^1 and bounded on {over}, "
                          f"which says nothing of later times")

    low, high = ranges["v_r"]
    v_min = low if low > 0 else -high if high < 0 else None
    if v_min is not None:
        a2 = ("met" if periodic else "undecided",
              f"|v_r| >= {v_min:.6g} m/s over {over}" +
              ("" if periodic else ", which says nothing of later times"))
    else:
        zero = _zero_of(v_r, end)
        a2 = ("broken", f"v_r = 0 at t = {zero:.6g} s" if v_r.has(t) else "v_r = 0 throughout") \
            if zero is not None else \
            ("undecided", f"v_r comes within {min(abs(low), abs(high)):.2g} m/s of 0 over {over}")
    return Hypotheses(a1[0], a2[0], a1[1], a2[1], over, sizes["v_r"], v_min, sizes["omega_r"],
                      sizes["v_r_dot"])
