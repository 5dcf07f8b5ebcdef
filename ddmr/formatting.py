"""Numbers as the notebooks print and publish them: rounded to significant figures, with values
at the integration floor written as 0, so that nothing printed depends on the machine.
"""
from __future__ import annotations

import math
import numbers


#: Values smaller than this (in their unit) are reported as 0: they are at most a few hundred
#: times the integration error (~1e-10 at the default tolerances) and their digits would
#: otherwise depend on the machine.
ZERO_FLOOR = 1e-6


def round_significant(value, digits, floor=ZERO_FLOOR):
    """value rounded to `digits` significant figures, |value| < floor reported as 0.0.

    None passes through; lists and tuples are rounded elementwise.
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
    return float(f"{value:.{digits - 1}e}")


def format_significant(value, digits=4):
    """Text of round_significant(value, digits), trailing zeros kept ("1.090"); None -> "n/a"."""
    if isinstance(digits, bool) or not isinstance(digits, numbers.Integral) or digits < 1:
        raise ValueError(f"digits must be a whole number >= 1, got {digits!r}")
    value = round_significant(value, digits)
    if value is None:
        return "n/a"
    if isinstance(value, list):
        return ", ".join(format_significant(item, digits) for item in value)
    return "0" if value == 0 else f"{value:#.{digits}g}".rstrip(".")
