"""Numbers as the notebooks print and publish them: rounded to significant figures, with values
at the integration floor written as 0 and exact ties given one more figure, so that nothing
printed depends on the machine.
"""
from __future__ import annotations

import math
import numbers

from .checks import real

__all__ = ["ZERO_FLOOR", "TIE_TOLERANCE", "round_significant", "format_significant",
           "stable_decimals"]


#: Values smaller than this (in their unit) are reported as 0: they are at most a few hundred
#: times the integration error (~1e-10 at the default tolerances) and their digits would
#: otherwise depend on the machine.
ZERO_FLOOR = 1e-6
#: A value this close (relative) to a tie of its rounding, such as 7.6825 at 4 figures, is given
#: one figure more: which way a tie rounds is decided by its last bits, which differ between CPUs.
TIE_TOLERANCE = 1e-9


def _figures(value, digits):
    """digits, or digits + 1 when value lies within TIE_TOLERANCE of a tie at digits figures."""
    text = f"{value:.{digits}e}"   # one figure more than asked: a tie ends in 5
    mantissa, exponent = text.split("e")
    tie = float(mantissa[:-1] + "5e" + exponent)
    return digits + 1 if abs(value - tie) <= TIE_TOLERANCE * abs(value) else digits


def round_significant(value, digits, floor=ZERO_FLOOR):
    """value rounded to `digits` significant figures, abs(value) < floor reported as 0.0.

    A value within TIE_TOLERANCE of a tie at `digits` figures (7.6825 at 4) keeps one figure
    more, since which way a tie rounds depends on its last bits.

    Parameters
    ----------
    value : float, list, tuple or None
        The number; None passes through, lists and tuples are rounded element by element.
    digits : int
        Significant figures, >= 1.
    floor : float, optional
        Magnitudes below it are reported as 0.0; default ZERO_FLOOR.

    Returns
    -------
    float, list or None
        The rounded value (a list for a list or tuple); a non-finite value as it is.

    Examples
    --------
    >>> round_significant(-0.2776996893693584, 3), round_significant(3e-8, 3)
    (-0.278, 0.0)
    >>> round_significant(7.6825, 4), round_significant([0.12345, None], 2)
    (7.6825, [0.12, None])
    """
    if value is None:
        return None
    if isinstance(value, (list, tuple)):
        return [round_significant(item, digits, floor) for item in value]
    value = float(value)
    if not math.isfinite(value):
        return value
    if abs(value) < floor:
        return 0.0
    return float(f"{value:.{_figures(value, digits) - 1}e}")


def format_significant(value, digits=4):
    """The text of round_significant(value, digits), trailing zeros kept.

    Parameters
    ----------
    value : float, list, tuple or None
        The number (a list or tuple: its elements, joined by ", ").
    digits : int, optional
        Significant figures, a whole number >= 1; default 4.

    Returns
    -------
    str
        The number as printed: ``"1.090"``; ``"0"`` below ZERO_FLOOR; ``"n/a"`` for None.

    Raises
    ------
    ValueError
        If digits is not a whole number >= 1.

    Examples
    --------
    >>> format_significant(1.09), format_significant(3e-8), format_significant(None)
    ('1.090', '0', 'n/a')
    >>> format_significant([1.5, 2.25], 2)          # a tie keeps one more figure
    '1.5, 2.25'
    """
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral) or digits < 1:
        raise ValueError(f"digits must be a whole number >= 1, got {digits!r}")
    value = round_significant(value, digits)
    if value is None:
        return "n/a"
    if isinstance(value, list):
        return ", ".join(format_significant(item, digits) for item in value)
    return "0" if value == 0 else f"{value:#.{_figures(value, digits)}g}".rstrip(".")


def stable_decimals(values, spread=0.0, most=6):
    """The most decimals (0 to most) at which every number within spread of the values (from
    min(values) - spread to max(values) + spread) prints as the same text; None if not even 0
    decimals do.  Printed so, an estimate among the values reads the same however it moves
    within spread (on another machine, at another resolution).

    Examples
    --------
    >>> stable_decimals([0.3871, 0.3874], 0.0003)   # 0.3868 to 0.3877: "0.39"
    2
    """
    low = min(values) - real("spread", spread, strict=False)
    high = max(values) + spread
    for decimals in range(most, -1, -1):
        if f"{low:.{decimals}f}" == f"{high:.{decimals}f}":
            return decimals
    return None
