"""Coulomb's friction law, regularised, solved implicitly over one step: the wheel-floor forces
of ddmr.contact_model's Coulomb model (ContactSettings.coulomb_speed = v_s), without MuJoCo.

Wheel j, pressed on the floor with normal load N_j, is pushed by F_j = -mu N_j w_j /
sqrt(|w_j|^2 + v_s^2) at its floor point, w_j that point's horizontal velocity.  The forces are
solved at the velocities the step ends with, so they stay stable however stiff mu N / v_s is.
As v_s -> 0 this is Coulomb's law with maximal dissipation: rolling below mu N, sliding at mu N
against the slip.  (MuJoCo's own friction cannot slide: where the friction a wheel needs leaves
its cone, MuJoCo's convex contact model pushes the surfaces apart, and the wheel hops.)
"""
from __future__ import annotations

import functools
import importlib
import math
import types

import numpy as np

from .layout import SimulationError

__all__ = ["coulomb_forces", "unchecked_forces"]


def coulomb_forces(slip, B, loads, speed, start=(0.0, 0.0, 0.0, 0.0), tol=1e-10):
    """The friction forces of one implicit step of the regularized Coulomb law.

    slip    (4,) horizontal velocities (x, y) of the two wheels' floor points at the end of the
            step without friction (m/s)
    B       (4, 4) their change per unit force over the step: h J M^-1 J^T (m/s per N)
    loads   (2,) mu N of each wheel (N); 0 for a wheel off the floor
    speed   the regularization speed v_s (m/s)
    start   the first guess (the last step's forces)

    Returns F (4,) with F_j = -loads_j w_j / sqrt(|w_j|^2 + v_s^2) at w = slip + B F: the
    minimum of F.B.F / 2 + sum_j loads_j sqrt(|w_j|^2 + v_s^2), a convex function (B is positive
    semidefinite; it is singular, since the two floor points share their sideways velocity), by
    Newton's method with a backtracking line search, in plain floats (4 unknowns, where NumPy's
    call overhead would cost more than the arithmetic).  Raises SimulationError if the residual
    does not fall below tol times the largest load within 50 iterations.

    The solve runs compiled by Numba where it is installed (the MuJoCo runs call it at every
    step), else as plain Python: the same source, the same floating-point operations in the same
    order, so both give the same bits.
    """
    B, w0 = _float_array(B, (4, 4), "B"), _float_array(slip, (4,), "slip")
    start, loads = _float_array(start, (4,), "start"), _float_array(loads, (2,), "loads")
    return unchecked_forces(w0, B, float(loads[0]), float(loads[1]), float(speed) ** 2, start, tol)


def unchecked_forces(w0, B, k0, k2, v2, start, tol=1e-10):
    """coulomb_forces without its checks, for ddmr.contact_model's step (10^5 calls in a run,
    where the checks cost more than the solve): w0, B, start float arrays, C-ordered, of shapes
    (4,), (4, 4), (4,); k0, k2 the loads (floats); v2 the speed squared."""
    limit = tol * max(1.0, k0, k2)
    compiled = _compiled()
    if compiled is None:   # plain Python: lists of floats are its fastest
        F, residual = _newton(w0.tolist(), B.tolist(), k0, k2, v2, limit, start.tolist())
    else:
        F, residual = compiled(w0, B, k0, k2, v2, limit, start)
    if not residual <= limit:
        raise SimulationError(f"the Coulomb friction of a step did not converge (residual "
                              f"{residual:.3g} N)")
    return list(F)


def _float_array(value, shape, name):
    """value as a C-ordered float array of the given shape, or ValueError naming it."""
    array = np.ascontiguousarray(value, dtype=float)
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    return array


def _newton(w0, B, k0, k2, v2, limit, start):
    """(F, the largest residual |law - F|) after Newton's method from start; the residual is
    above limit (or NaN) if 50 iterations did not converge.  Written for Numba's nopython mode as for
    Python: tuples of floats (Numba keeps them on the stack, where lists cost an allocation
    each), inner functions, no builtins whose NaN rules differ (max, min, sum are spelled out as
    Python's own: the first of equals kept, a NaN carried)."""
    k = (k0, k0, k2, k2)

    def row_times(i, x):
        return B[i][0] * x[0] + B[i][1] * x[1] + B[i][2] * x[2] + B[i][3] * x[3]

    def times_B(x):
        return (row_times(0, x), row_times(1, x), row_times(2, x), row_times(3, x))

    def evaluate(F):
        BF = times_B(F)
        w = (w0[0] + BF[0], w0[1] + BF[1], w0[2] + BF[2], w0[3] + BF[3])
        norm = (math.sqrt(w[0] * w[0] + w[1] * w[1] + v2), math.sqrt(w[2] * w[2] + w[3] * w[3] + v2))
        law = (-k[0] * w[0] / norm[0], -k[1] * w[1] / norm[0], -k[2] * w[2] / norm[1],
               -k[3] * w[3] / norm[1])
        energy = 0.0
        for i in range(4):
            energy += F[i] * BF[i]
        merit = 0.5 * energy + k[0] * norm[0] + k[2] * norm[1]
        return w, norm, law, merit

    def largest_residual(law, F):
        largest = abs(law[0] - F[0])
        for i in range(1, 4):
            r = abs(law[i] - F[i])
            if r > largest or r != r:   # a NaN is kept: it never converges
                largest = r
        return largest

    def system_row(row, a, b, h1, h2, r):
        # row `row` of (I + H B) and of r: the augmented system's row
        return ((1.0 if row == 0 else 0.0) + h1 * B[a][0] + h2 * B[b][0],
                (1.0 if row == 1 else 0.0) + h1 * B[a][1] + h2 * B[b][1],
                (1.0 if row == 2 else 0.0) + h1 * B[a][2] + h2 * B[b][2],
                (1.0 if row == 3 else 0.0) + h1 * B[a][3] + h2 * B[b][3], r[row])

    def wheel_rows(j, w, norm, r):
        a, b = 2 * j, 2 * j + 1
        c = k[a] / norm[j]
        n2 = norm[j] * norm[j]
        haa, hbb, hab = c * (1 - w[a] * w[a] / n2), c * (1 - w[b] * w[b] / n2), -c * w[a] * w[b] / n2
        return system_row(a, a, b, haa, hab, r), system_row(b, a, b, hab, hbb, r)

    F = (start[0], start[1], start[2], start[3])
    w, norm, law, merit = evaluate(F)
    for _ in range(50):
        r = (law[0] - F[0], law[1] - F[1], law[2] - F[2], law[3] - F[3])
        largest = largest_residual(law, F)
        if largest <= limit:
            return F, largest
        # Newton: (I + H B) dF = r, H the Hessian of the loads' term in w (2 x 2 per wheel)
        step = _solve4(wheel_rows(0, w, norm, r) + wheel_rows(1, w, norm, r))
        Bstep = times_B(step)
        slope = 0.0
        for i in range(4):
            slope += r[i] * Bstep[i]
        slope = -slope  # d merit / dt at t = 0
        descent = 0.0 if 0.0 < slope else slope
        t = 1.0
        while True:
            trial = (F[0] + t * step[0], F[1] + t * step[1], F[2] + t * step[2], F[3] + t * step[3])
            w_t, norm_t, law_t, merit_t = evaluate(trial)
            if merit_t <= merit + 1e-4 * t * descent + 1e-14 * abs(merit) or t < 1e-6:
                break
            t *= 0.5
        F, w, norm, law, merit = trial, w_t, norm_t, law_t, merit_t
    return F, largest_residual(law, F)


def _solve4(a):
    """x with a x = b, a 4 x 4 and b its fifth column (Gaussian elimination with partial
    pivoting, plain floats; the rows are tuples, replaced whole)."""

    def replaced(rows, i, value):   # rows with rows[i] = value
        return (value if i == 0 else rows[0], value if i == 1 else rows[1],
                value if i == 2 else rows[2], value if i == 3 else rows[3])

    def swapped(rows, i, j):        # rows with rows[i] and rows[j] swapped
        return replaced(replaced(rows, i, rows[j]), j, rows[i])

    def minus(row, factor, other):  # row - factor * other
        return (row[0] - factor * other[0], row[1] - factor * other[1], row[2] - factor * other[2],
                row[3] - factor * other[3], row[4] - factor * other[4])

    for col in range(4):
        pivot = col  # the first row of the largest |a[i][col]|
        for i in range(col + 1, 4):
            if abs(a[i][col]) > abs(a[pivot][col]):
                pivot = i
        a = swapped(a, col, pivot)
        for i in range(col + 1, 4):
            factor = a[i][col] / a[col][col]
            a = replaced(a, i, minus(a[i], factor, a[col]))
    x = (0.0, 0.0, 0.0, 0.0)
    for i in (3, 2, 1, 0):
        known = 0.0
        for j in range(i + 1, 4):
            known += a[i][j] * x[j]
        x = replaced(x, i, (a[i][4] - known) / a[i][i])
    return x


@functools.lru_cache(maxsize=None)
def _compiled():
    """_newton compiled by Numba (its callee _solve4 compiled first, as its global), or None
    where Numba is not installed.  Cached by Numba's own cache, as ddmr.kernel's kernels."""
    try:
        numba = importlib.import_module("numba")
    except ImportError:
        return None
    from .kernel import _jit

    namespace = {"__name__": __name__, "math": math}
    namespace["_solve4"] = _jit(numba, types.FunctionType(_solve4.__code__, namespace, "_solve4"))
    return _jit(numba, types.FunctionType(_newton.__code__, namespace, "_newton"))
