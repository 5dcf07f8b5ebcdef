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

import math

import numpy as np

from .layout import SimulationError

__all__ = ["coulomb_forces"]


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
    """
    B = np.asarray(B, dtype=float).tolist()
    w0 = np.asarray(slip, dtype=float).tolist()
    k = [float(loads[0]), float(loads[0]), float(loads[1]), float(loads[1])]
    v2 = float(speed) ** 2
    limit = tol * max(1.0, k[0], k[2])

    def times_B(x):
        return [row[0] * x[0] + row[1] * x[1] + row[2] * x[2] + row[3] * x[3] for row in B]

    def evaluate(F):
        BF = times_B(F)
        w = [w0[i] + BF[i] for i in range(4)]
        norm = (math.sqrt(w[0] * w[0] + w[1] * w[1] + v2), math.sqrt(w[2] * w[2] + w[3] * w[3] + v2))
        law = [-k[i] * w[i] / norm[i // 2] for i in range(4)]
        merit = 0.5 * sum(F[i] * BF[i] for i in range(4)) + k[0] * norm[0] + k[2] * norm[1]
        return w, norm, law, merit

    F = [float(v) for v in start]
    w, norm, law, merit = evaluate(F)
    for _ in range(50):
        r = [law[i] - F[i] for i in range(4)]
        if max(abs(v) for v in r) <= limit:
            return F
        # Newton: (I + H B) dF = r, H the Hessian of the loads' term in w (2 x 2 per wheel)
        system = []
        for j in (0, 1):
            a, b = 2 * j, 2 * j + 1
            c = k[a] / norm[j]
            haa, hbb, hab = c * (1 - w[a] * w[a] / norm[j] ** 2), c * (1 - w[b] * w[b] / norm[j] ** 2), \
                -c * w[a] * w[b] / norm[j] ** 2
            for row, (h1, h2) in ((a, (haa, hab)), (b, (hab, hbb))):
                system.append([(row == col) + h1 * B[a][col] + h2 * B[b][col] for col in range(4)])
        step = _solve4(system, r)
        slope = -sum(r[i] * v for i, v in enumerate(times_B(step)))  # d merit / dt at t = 0
        t = 1.0
        while True:
            trial = [F[i] + t * step[i] for i in range(4)]
            w_t, norm_t, law_t, merit_t = evaluate(trial)
            if merit_t <= merit + 1e-4 * t * min(slope, 0.0) + 1e-14 * abs(merit) or t < 1e-6:
                break
            t *= 0.5
        F, w, norm, law, merit = trial, w_t, norm_t, law_t, merit_t
    raise SimulationError(f"the Coulomb friction of a step did not converge (residual "
                          f"{max(abs(law[i] - F[i]) for i in range(4)):.3g} N)")


def _solve4(a, b):
    """x with a x = b, a 4 x 4 (Gaussian elimination with partial pivoting, plain floats)."""
    a = [row + [b[i]] for i, row in enumerate(a)]
    for col in range(4):
        pivot = max(range(col, 4), key=lambda i: abs(a[i][col]))
        a[col], a[pivot] = a[pivot], a[col]
        for i in range(col + 1, 4):
            factor = a[i][col] / a[col][col]
            a[i] = [a[i][j] - factor * a[col][j] for j in range(5)]
    x = [0.0] * 4
    for i in (3, 2, 1, 0):
        x[i] = (a[i][4] - sum(a[i][j] * x[j] for j in range(i + 1, 4))) / a[i][i]
    return x
