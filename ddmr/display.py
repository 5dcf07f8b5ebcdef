"""Showing derivations in a notebook: equations as LaTeX, and where two expressions differ.

show(lhs, expr)              displays "lhs = expr" as LaTeX, dots for time derivatives
show_terms(printed, derived) displays the terms only one of the two expanded sums has
differing_terms(a, b)        those terms, as two sorted lists (what show_terms displays)

Used by the derivation notebooks, so that their first code cell is imports only.
"""
from __future__ import annotations

import sympy as sp
from sympy.physics.vector import vlatex


def latex(expr) -> str:
    """LaTeX of expr, with dots for time derivatives (sympy.physics.vector's vlatex)."""
    return vlatex(sp.sympify(expr))


def show(lhs: str, expr) -> None:
    """Display lhs = expr as LaTeX; lhs is LaTeX source, e.g. r"\\dot P_R"."""
    from IPython.display import Math, display  # only needed inside a notebook

    display(Math(lhs + " = " + latex(expr)))


def differing_terms(printed, derived):
    """(terms only in printed, terms only in derived) of the two expressions, both expanded,
    each list in SymPy's default sort order (the same on every machine)."""
    printed_terms, derived_terms = (set(sp.Add.make_args(sp.expand(e))) for e in (printed, derived))
    order = sp.default_sort_key
    return (sorted(printed_terms - derived_terms, key=order),
            sorted(derived_terms - printed_terms, key=order))


def show_terms(printed, derived) -> None:
    """Display the terms in which a printed expression and the derived one differ."""
    from IPython.display import Math, display

    only_printed, only_derived = differing_terms(printed, derived)

    def listed(terms):
        return r",\ ".join(map(latex, terms)) or r"\text{none}"

    display(Math(r"\text{only printed: }" + listed(only_printed)
                 + r"\qquad\text{only derived: }" + listed(only_derived)))
