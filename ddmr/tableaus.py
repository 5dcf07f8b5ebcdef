"""Explicit Runge-Kutta tableaus, each stated once with its source, and the one step over them
(step(): the batch and simulate_sampled's plant both integrate with it).

DOP853: the 12-stage, 8th-order formula of Dormand and Prince, with the coefficients of Hairer and
Wanner's code DOP853 (E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential
Equations I: Nonstiff Problems", 2nd ed., Springer 1993, Sec. II.10; the code's Fortran source,
dop853.f, gives them to 30 digits, as typed below).  Only the 8th-order solution is used here, at
a fixed step: no embedded error estimate, no dense output.  tests/test_tableaus.py checks all 200
order conditions up to order 8 (Butcher's rooted trees) against 1/gamma(t), independently.

RK4: the classical 4-stage, 4th-order formula (the same reference, Sec. II.1).
"""
from __future__ import annotations

import functools
from fractions import Fraction

import numpy as np

__all__ = ["dop853", "rk4", "TABLEAUS", "step", "stability_polynomial", "stability_radius"]

#: DOP853's nodes c_1..c_12.
_DOP853_C = (
    "0.0", "0.526001519587677318785587544488e-01", "0.789002279381515978178381316732e-01",
    "0.118350341907227396726757197510", "0.281649658092772603273242802490",
    "0.333333333333333333333333333333", "0.25", "0.307692307692307692307692307692",
    "0.651282051282051282051282051282", "0.6", "0.857142857142857142857142857142", "1.0",
)
#: DOP853's coefficients a_ij, row i = 2..12 holding a_i1..a_i,i-1 (zeros included).
_DOP853_A = (
    (
        "5.26001519587677318785587544488e-2",
    ),
    (
        "1.97250569845378994544595329183e-2", "5.91751709536136983633785987549e-2",
    ),
    (
        "2.95875854768068491816892993775e-2", "0", "8.87627564304205475450678981324e-2",
    ),
    (
        "2.41365134159266685502369798665e-1", "0", "-8.84549479328286085344864962717e-1",
        "9.24834003261792003115737966543e-1",
    ),
    (
        "3.7037037037037037037037037037e-2", "0", "0", "1.70828608729473871279604482173e-1",
        "1.25467687566822425016691814123e-1",
    ),
    (
        "3.7109375e-2", "0", "0", "1.70252211019544039314978060272e-1",
        "6.02165389804559606850219397283e-2", "-1.7578125e-2",
    ),
    (
        "3.70920001185047927108779319836e-2", "0", "0", "1.70383925712239993810214054705e-1",
        "1.07262030446373284651809199168e-1", "-1.53194377486244017527936158236e-2",
        "8.27378916381402288758473766002e-3",
    ),
    (
        "6.24110958716075717114429577812e-1", "0", "0", "-3.36089262944694129406857109825",
        "-8.68219346841726006818189891453e-1", "2.75920996994467083049415600797e1",
        "2.01540675504778934086186788979e1", "-4.34898841810699588477366255144e1",
    ),
    (
        "4.77662536438264365890433908527e-1", "0", "0", "-2.48811461997166764192642586468",
        "-5.90290826836842996371446475743e-1", "2.12300514481811942347288949897e1",
        "1.52792336328824235832596922938e1", "-3.32882109689848629194453265587e1",
        "-2.03312017085086261358222928593e-2",
    ),
    (
        "-9.3714243008598732571704021658e-1", "0", "0", "5.18637242884406370830023853209",
        "1.09143734899672957818500254654", "-8.14978701074692612513997267357",
        "-1.85200656599969598641566180701e1", "2.27394870993505042818970056734e1",
        "2.49360555267965238987089396762", "-3.0467644718982195003823669022",
    ),
    (
        "2.27331014751653820792359768449", "0", "0", "-1.05344954667372501984066689879e1",
        "-2.00087205822486249909675718444", "-1.79589318631187989172765950534e1",
        "2.79488845294199600508499808837e1", "-2.85899827713502369474065508674",
        "-8.87285693353062954433549289258", "1.23605671757943030647266201528e1",
        "6.43392746015763530355970484046e-1",
    ),
)
#: DOP853's weights b_1..b_12 of the 8th-order solution.
_DOP853_B = (
    "5.42937341165687622380535766363e-2", "0", "0", "0", "0", "4.45031289275240888144113950566",
    "1.89151789931450038304281599044", "-5.8012039600105847814672114227",
    "3.1116436695781989440891606237e-1", "-1.52160949662516078556178806805e-1",
    "2.01365400804030348374776537501e-1", "4.47106157277725905176885569043e-2",
)


def _number(text):
    """A typed coefficient ("0.25", "1/6", "-8.8e-1") as the nearest float."""
    return float(Fraction(text))


def _tableau(c, rows, b):
    """(A, b, c) as float arrays from the typed coefficients (A strictly lower triangular)."""
    n = len(c)
    A = np.zeros((n, n))
    for i, row in enumerate(rows, start=1):
        A[i, :i] = [_number(value) for value in row]
    return A, np.array([_number(value) for value in b]), np.array([_number(value) for value in c])


def dop853():
    """DOP853's 8th-order formula: (A, b, c, order)."""
    A, b, c = _tableau(_DOP853_C, _DOP853_A, _DOP853_B)
    return A, b, c, 8


def rk4():
    """The classical Runge-Kutta formula: (A, b, c, order)."""
    A, b, c = _tableau(("0", "1/2", "1/2", "1"), (("1/2",), ("0", "1/2"), ("0", "0", "1")),
                       ("1/6", "1/3", "1/3", "1/6"))
    return A, b, c, 4


#: The tableaus by name, as a fixed-step integrator's choices (ddmr.batch.FixedStep.tableau):
#: "DOP853", the 12-stage, 8th-order Dormand-Prince formula, and "RK4", the classical 4-stage one.
TABLEAUS = {"DOP853": dop853, "RK4": rk4}


def step(rates, t, state, h, tableau, work=None):
    """One explicit Runge-Kutta step of h from time t over `tableau`.

    Parameters
    ----------
    rates : callable
        rates(t, state, out) writes the rates of each array of `state` into the array of `out`
        with the same position (and shape).  At the first stage `state` is the very tuple given
        here (a caller that records the signals at (t, state) can tell it by identity).
    t : float
        The time at the start of the step.
    state : tuple of numpy.ndarray
        The state, as one or more arrays (each of its own shape).
    h : float
        The step.
    tableau : tuple
        (A, b, c, order), as dop853() and rk4() give it.
    work : tuple of numpy.ndarray, optional
        The stages, one array of shape (stages,) + shape per array of `state`, to be reused
        from step to step; allocated here if not given.

    Returns
    -------
    tuple of numpy.ndarray
        The state at t + h.

    Examples
    --------
    >>> def decay(t, state, out):
    ...     out[0][:] = -state[0]
    >>> (y,) = step(decay, 0.0, (np.array([1.0]),), 0.1, rk4())
    >>> round(float(y[0]), 7)  # exp(-0.1) = 0.904837418..., to the formula's h^5
    0.9048375
    """
    A, b, c, _ = tableau
    n_stages = len(b)
    if work is None:
        work = tuple(np.empty((n_stages,) + np.shape(y)) for y in state)
    flat = [k.reshape(n_stages, -1) for k in work]   # views
    hA, hb = h * A, h * b
    for j in range(n_stages):
        stage = state if j == 0 else tuple(y + (hA[j, :j] @ f[:j]).reshape(np.shape(y))
                                           for y, f in zip(state, flat))
        rates(t + c[j] * h, stage, tuple(k[j] for k in work))
    return tuple(y + (hb @ f).reshape(np.shape(y)) for y, f in zip(state, flat))


def stability_polynomial(tableau):
    """The coefficients g_0..g_s of the method's stability function R(z) = sum g_j z^j, lowest
    first: one step of h on y' = lambda y multiplies y by R(h lambda).  For an explicit method
    R(z) = 1 + sum_j z^j b^T A^(j-1) 1 (Hairer, Norsett and Wanner, Sec. IV.2), a polynomial.

    Examples
    --------
    >>> [round(g, 12) for g in stability_polynomial(rk4())]   # 1 + z + z^2/2 + z^3/6 + z^4/24
    [1.0, 1.0, 0.5, 0.166666666667, 0.041666666667]
    """
    A, b, _, _ = tableau
    coefficients, power = [1.0], np.ones(len(b))
    for _ in range(len(b)):
        coefficients.append(float(b @ power))
        power = A @ power
    return coefficients


#: The angles of the left half-plane on which stability_radius tabulates the boundary.
_ANGLES = np.linspace(np.pi / 2, 3 * np.pi / 2, 721)


def stability_radius(tableau, angle):
    """The distance from 0 to the edge of the method's stability region |R(z)| <= 1 along the ray
    z = r exp(i angle), for angles in [pi/2, 3 pi/2] (the left half-plane): the largest r such
    that every r' <= r is stable (the first crossing, found on a grid of 0.01 and bisected;
    tabulated every 1/4 degree and interpolated).

    Examples
    --------
    >>> round(float(stability_radius(rk4(), np.pi)), 4)   # RK4 on the negative real axis
    2.7853
    """
    table = _radius_table(tuple(stability_polynomial(tableau)))
    return np.interp(np.asarray(angle, dtype=float), _ANGLES, table)


@functools.lru_cache(maxsize=None)
def _radius_table(coefficients):
    """stability_radius on _ANGLES for the polynomial of `coefficients`."""
    poly = np.polynomial.Polynomial(coefficients)
    radii = np.arange(1, 2001) * 1e-2   # every method here has its region within |z| < 20
    table = np.empty(len(_ANGLES))
    for a, angle in enumerate(_ANGLES):
        ray = np.exp(1j * angle)
        outside = np.abs(poly(radii * ray)) > 1 + 1e-12
        if not outside.any():
            table[a] = radii[-1]
            continue
        first = int(np.argmax(outside))
        low, high = (radii[first - 1] if first else 0.0), radii[first]
        for _ in range(40):
            middle = (low + high) / 2
            low, high = (middle, high) if abs(poly(middle * ray)) <= 1 + 1e-12 else (low, middle)
        table[a] = low
    return table
