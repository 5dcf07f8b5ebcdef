"""Input checks shared by the numeric modules (ground floor: imports nothing of ddmr).

Each raises ValueError (TypeError for an argument of the wrong type: of_type) with a message
that names the argument and what it got, so that bad input never becomes a silent NaN or a
plausible wrong number.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["choice", "of_type", "real", "positive", "in_range", "finite_vector", "column", "grid_size"]


def choice(name, value, allowed):
    """value, if it is one of `allowed`.

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : object
        The value to check.
    allowed : tuple
        The values accepted.

    Returns
    -------
    object
        value, unchanged.

    Raises
    ------
    ValueError
        Naming `name`, the allowed values and the value, if value is not one of them.

    Examples
    --------
    >>> choice("law", "corrected", ("corrected", "printed"))
    'corrected'
    >>> choice("law", "fixed", ("corrected", "printed"))
    Traceback (most recent call last):
    ...
    ValueError: law must be one of ('corrected', 'printed'), got 'fixed'
    """
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def of_type(name, value, kind, example=""):
    """value, if it is an instance of `kind`: the check of a record argument (a RobotParameters,
    a Start, a LoopConfig, a solver's options).

    Parameters
    ----------
    name : str
        The argument, for the message.
    value : object
        The value to check.
    kind : type
        The type it must have.
    example : str, optional
        How to make one, for the message.

    Returns
    -------
    object
        value, unchanged.

    Raises
    ------
    TypeError
        Naming `name`, the type and the value, if value is of another type (as NumPy and SciPy
        raise for an argument of the wrong type).

    Examples
    --------
    >>> of_type("step", 0.1, float)
    0.1
    >>> of_type("step", "0.1", float, "such as 1e-3")
    Traceback (most recent call last):
    ...
    TypeError: step must be a float (such as 1e-3), got '0.1'
    """
    if not isinstance(value, kind):
        raise TypeError(f"{name} must be a {kind.__name__}{f' ({example})' if example else ''}, "
                        f"got {value!r}")
    return value


def real(name, value, low=0.0, strict=True, allow_inf=False, arrays=True):
    """value, if it is a finite real number > low: the one check of a real number in ddmr.

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : numbers.Real or numpy.ndarray
        A real number (not a bool), or an array of them (checked element by element).
    low : float or None, optional
        The bound: value > low (value >= low if strict is False); None: no bound.
    strict : bool, optional
        Whether value must exceed low (True, the default) or may equal it.
    allow_inf : bool, optional
        Accept +-inf (then only NaN is refused as not a number).
    arrays : bool, optional
        Accept an array of one or more dimensions (the form of a value over the runs of a batch);
        False where one number goes (a 0-d array counts as a number).

    Returns
    -------
    float or numpy.ndarray
        value as a float (an array is returned as it is).

    Raises
    ------
    ValueError
        Naming `name` (and the first bad element's index), each requirement the value fails and
        the value.

    Examples
    --------
    >>> real("m_a", 10)
    10.0
    >>> real("m_w", -1)
    Traceback (most recent call last):
    ...
    ValueError: m_w must be > 0, got -1
    >>> real("R", np.array([0.025, np.nan]))
    Traceback (most recent call last):
    ...
    ValueError: R[1] must be finite and > 0, got nan
    >>> real("k1", np.array([5.0, 6.0]), arrays=False)
    Traceback (most recent call last):
    ...
    ValueError: k1 must be one real number, not an array of shape (2,), got array([5., 6.])
    """
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]   # a 0-d array is a number
    array = isinstance(value, np.ndarray)
    if array and not arrays:
        raise ValueError(f"{name} must be one real number, not an array of shape {value.shape}, "
                         f"got {value!r}")
    if not array and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        values = np.asarray(value, dtype=float)
    except OverflowError:   # an int or a Fraction beyond the floats
        values = np.asarray(math.inf)
    with np.errstate(invalid="ignore"):
        tests = [("not NaN" if allow_inf else "finite", np.isnan(values) if allow_inf
                  else ~np.isfinite(values))]
        if low is not None:
            tests.append((f"{'>' if strict else '>='} {low:g}",
                          ~(values > low) if strict else ~(values >= low)))
    bad = np.ravel(np.logical_or.reduce([failed for _, failed in tests]))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        failed = " and ".join(what for what, fails in tests if np.ravel(fails)[i])
        where, got = (f"[{i}]", float(np.ravel(values)[i])) if values.ndim else ("", value)
        raise ValueError(f"{name}{where} must be {failed}, got {got!r}")
    return value if array else float(values)


def positive(name, value):
    """value as a float, if it is one finite real number > 0 (real() with its defaults, no
    array).

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : numbers.Real
        The value to check.

    Returns
    -------
    float
        value as a float.

    Raises
    ------
    ValueError
        As real() does.

    Examples
    --------
    >>> positive("step", 1e-3)
    0.001
    >>> positive("step", 0)
    Traceback (most recent call last):
    ...
    ValueError: step must be > 0, got 0
    """
    return real(name, value, arrays=False)


def in_range(name, value, bounds):
    """value as a float, if it is positive and within bounds = (low, high).

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : numbers.Real
        The value to check.
    bounds : tuple of float
        (low, high): the closed interval accepted.

    Returns
    -------
    float
        value as a float.

    Raises
    ------
    ValueError
        If value is not a finite number > 0 (as positive()), or lies outside bounds.

    Examples
    --------
    >>> in_range("rtol", 1e-10, (1e-13, 1e-3))
    1e-10
    >>> in_range("rtol", 0.1, (1e-13, 1e-3))
    Traceback (most recent call last):
    ...
    ValueError: rtol must lie in [1e-13, 0.001] (what the method supports), got 0.1
    """
    value = positive(name, value)
    low, high = bounds
    if not low <= value <= high:
        raise ValueError(f"{name} must lie in [{low:.3g}, {high:.3g}] (what the method supports), "
                         f"got {value!r}")
    return value


def finite_vector(name, value, size):
    """value as a tuple of `size` floats, if it is a sequence of that many finite real numbers.

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : sequence of numbers.Real
        The values to check (no bools).
    size : int
        How many there must be.

    Returns
    -------
    tuple of float
        The values as floats.

    Raises
    ------
    ValueError
        Naming `name`, the size and the value, if value is not such a sequence.

    Examples
    --------
    >>> finite_vector("pose0", [0, 0.5, 1], 3)
    (0.0, 0.5, 1.0)
    >>> finite_vector("velocity0", (1.0, 0.0, 0.5), 2)
    Traceback (most recent call last):
    ...
    ValueError: velocity0 must be a sequence of 2 finite numbers, got (1.0, 0.0, 0.5)
    """
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {size} finite numbers, got {value!r}") from None
    if len(items) != size or not all(isinstance(i, numbers.Real) and not isinstance(i, bool)
                                     and math.isfinite(i) for i in items):
        raise ValueError(f"{name} must be a sequence of {size} finite numbers, got {value!r}")
    return tuple(float(i) for i in items)


def grid_size(name, t_final, step, limit):
    """Refuse a grid of more than `limit` points (t_final / step + 1) before it is allocated.

    Parameters
    ----------
    name : str
        The argument that sets the step, named in the message.
    t_final : float
        The grid's end (s), from 0.
    step : float
        Its step (s).
    limit : int
        The most points allowed.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        If t_final / step + 1 exceeds limit.

    Examples
    --------
    >>> grid_size("step", 10.0, 1e-3, 10**6)      # 10001 points: accepted
    >>> grid_size("step", 10.0, 1e-9, 10**6)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: t_final = 10 s at a step of 1e-09 s makes 1e+10 points, ...; shorten t_final or coarsen step
    """
    points = t_final / step + 1
    if points > limit:
        raise ValueError(f"t_final = {t_final:g} s at a step of {step:g} s makes {points:.3g} points, "
                         f"more than the limit of {limit}; shorten t_final or coarsen {name}")


def column(name, value):
    """value as a float, or as a 1-D float array over runs (a length-1 array counts as a float).

    The form of an input that may differ between the runs of a batch (ddmr.batch); the values
    themselves are checked by the caller (real()).

    Parameters
    ----------
    name : str
        What the value is, for the message.
    value : numbers.Real or array_like
        A number (not a bool), or a 1-D sequence of them, not empty.

    Returns
    -------
    float or numpy.ndarray
        value as a float, or as a 1-D float array of two or more entries.

    Raises
    ------
    ValueError
        Naming `name`, if value is a bool, not numbers, not 1-D, or empty.

    Examples
    --------
    >>> column("m_a", 10), column("m_a", [10.0]), column("m_a", [10, 20])
    (10.0, 10.0, array([10., 20.]))
    >>> column("m_a", [[10.0, 20.0]])
    Traceback (most recent call last):
    ...
    ValueError: m_a must be a number or a 1-D array over runs, got shape (1, 2)
    """
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    items = np.asarray(value, dtype=object).ravel()
    if not all(isinstance(i, numbers.Real) and not isinstance(i, bool) for i in items):
        raise ValueError(f"{name} must be a number or a 1-D array of numbers, got {value!r}")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a number or a 1-D array of numbers, got {value!r}") from None
    if array.ndim == 0:
        return float(array)
    if array.ndim != 1:
        raise ValueError(f"{name} must be a number or a 1-D array over runs, got shape {array.shape}")
    if array.size == 0:
        raise ValueError(f"{name} is empty: a batch needs at least one run")
    return float(array[0]) if array.size == 1 else array
