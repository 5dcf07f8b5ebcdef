"""The strict Lyapunov function W of the loop near e = 0 and the region it proves (derivations/07).

W = |eps|^2/2 + mu v_r(t) y_e phi_e, eps = (x_e, y_e, phi_e, e4, e5): along the loop linearised
at eps = 0, W' = -eps^T Q(t) eps, and Q(t) >= c I for mu <= mu*, for every reference within
bounds of (A1)-(A2) (ReferenceBounds).  certificate() gives mu*, c, the rate 2c/3 and the radius r
of the general bound on the nonlinear remainder: W' <= -(c/2)|eps|^2 wherever |eps| <= r, so that
{W <= r^2/4} is forward invariant and exponentially attracting.  For a reference of constant
speed, certified_radius() proves a larger radius in interval arithmetic (region_holds), and
measured_radius() finds where the inequality fails.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import sympy as sp
from mpmath import iv
from scipy.optimize import brentq, minimize

from . import control, numeric, scenario
from .checks import in_range, positive, real
from .parameters import TABLE_I
from .stability import gains_of
from .symbols import GAINS, t

__all__ = ["MU", "XI", "SIGMA", "ReferenceBounds", "paper_reference_bounds", "strict_lyapunov",
           "lyapunov_rates", "vertex_matrix", "RegionCertificate", "certificate",
           "interval_function", "region_holds", "certified_radius", "STARTS", "MeasuredRadius",
           "measured_radius"]

#: mu > 0, the weight of the cross term of W (strict_lyapunov).
MU = sp.Symbol("mu", positive=True)
#: Stand-ins of the region certificate (vertex_matrix): XI for phi_e where it multiplies x_e in
#: W's cubic terms, SIGMA for sin(phi_e)/phi_e.
XI, SIGMA = sp.symbols("xi sigma")


@dataclasses.dataclass(frozen=True)
class ReferenceBounds:
    """What (A1)-(A2) of derivations/07 ask of a reference, as numbers: for all t >= 0,
    v_min <= |v_r(t)| <= v_max (m/s, 0 < v_min), omega_min <= omega_r(t) <= omega_max (rad/s),
    |v_r'(t)| <= v_dot_max (m/s^2).  A ValueError names a bound that is not a finite real number,
    or two out of order."""

    v_min: float
    v_max: float
    omega_min: float
    omega_max: float
    v_dot_max: float

    def __post_init__(self):
        for name in ("v_min", "v_max"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        for name in ("omega_min", "omega_max"):
            object.__setattr__(self, name, real(name, getattr(self, name), low=None))
        object.__setattr__(self, "v_dot_max", real("v_dot_max", self.v_dot_max, strict=False))
        for low, high in (("v_min", "v_max"), ("omega_min", "omega_max")):
            if getattr(self, low) > getattr(self, high):
                raise ValueError(f"{low} must be <= {high}, got {getattr(self, low)!r} > "
                                 f"{getattr(self, high)!r}")

    @property
    def omega_bound(self):
        """max |omega_r| (rad/s)."""
        return max(abs(self.omega_min), abs(self.omega_max))


@functools.lru_cache(maxsize=None)
def paper_reference_bounds():
    """The bounds of Sec. V's reference v_r = 2, omega_r = 2 + sin t over one period, found by
    SymPy from ddmr.scenario's expressions: v_r = 2, omega_r in [1, 3], v_r' = 0.

    >>> paper_reference_bounds()
    ReferenceBounds(v_min=2.0, v_max=2.0, omega_min=1.0, omega_max=3.0, v_dot_max=0.0)
    """
    period = sp.Interval(0, sp.periodicity(scenario.OMEGA_R, t))
    extremes = [(sp.minimum(e, t, period), sp.maximum(e, t, period))
                for e in (scenario.V_R, scenario.OMEGA_R, sp.diff(scenario.V_R, t))]
    (v_low, v_high), (w_low, w_high), (a_low, a_high) = extremes
    if v_low * v_high <= 0:
        raise RuntimeError("Sec. V's v_r changes sign or vanishes: (A2) fails")
    return ReferenceBounds(float(min(abs(v_low), abs(v_high))), float(max(abs(v_low), abs(v_high))),
                           float(w_low), float(w_high), float(max(abs(a_low), abs(a_high))))


def strict_lyapunov():
    """W(t, eps) = |eps|^2/2 + mu v_r(t) y_e phi_e, mu = MU: a strict Lyapunov function of the
    linearised loop for mu small enough (derivations/07, section 5)."""
    state = sp.Matrix(control.ERROR_STATE)
    return (state.T * state)[0] / 2 + MU * control.v_r * control.y_e * control.phi_e


@functools.lru_cache(maxsize=None)
def lyapunov_rates():
    """(W', Q): W' of strict_lyapunov() along the closed loop ddmr.control.closed_loop() (its
    v_r' written ddmr.control.v_r_dot), and the symmetric Q(t) with W' = -eps^T Q eps along the
    linearised loop ddmr.control.linearised_loop().  Both expanded."""
    state = sp.Matrix(control.ERROR_STATE)
    W = strict_lyapunov()
    gradient = sp.Matrix([W]).jacobian(state)
    along_time = sp.diff(W, control.v_r) * control.v_r_dot
    rate = sp.expand((gradient * sp.Matrix(control.closed_loop()))[0] + along_time)
    linear = sp.expand((gradient * sp.Matrix(control.linearised_loop()) * state)[0] + along_time)
    Q = -sp.hessian(linear, state) / 2
    return rate, sp.ImmutableMatrix(Q.applyfunc(sp.expand))


@functools.lru_cache(maxsize=None)
def vertex_matrix():
    """M(xi, sigma) (5x5, symmetric): for a reference of constant v_r (v_r' = 0),
    W' = -eps^T M eps exactly at xi = phi_e, sigma = sin(phi_e)/phi_e.

    W' is a quadratic form in eps once sin(phi_e) is written sigma phi_e, but for the cubic terms
    -mu v_r x_e phi_e (k2 sigma phi_e + v_r y_e - e5), in which the first phi_e is written xi.
    M is affine in each of xi, sigma and omega_r separately (the region certificate rests on it).
    """
    x_e, phi_e = control.x_e, control.phi_e
    state = sp.Matrix(control.ERROR_STATE)
    rate = sp.expand(lyapunov_rates()[0].xreplace({control.v_r_dot: 0})
                     .xreplace({sp.sin(phi_e): SIGMA * phi_e}))
    terms = sp.Poly(rate, *state).terms()
    degree = {k: sp.Add(*(c * sp.Mul(*(s**e for s, e in zip(state, m)))
                          for m, c in terms if sum(m) == k)) for k in (2, 3)}
    if sp.expand(rate - degree[2] - degree[3]) != 0:
        raise RuntimeError("W' holds terms of a degree other than 2 and 3 in the errors")
    cubic = sp.cancel(degree[3] / (x_e * phi_e))
    if not cubic.is_polynomial(*state) or sp.Poly(cubic, *state).total_degree() != 1:
        raise RuntimeError(f"W's cubic terms are not x_e phi_e times a linear form: {degree[3]}")
    quadratic = degree[2] + XI * x_e * cubic
    return sp.ImmutableMatrix((-sp.hessian(quadratic, state) / 2).applyfunc(sp.expand))


@dataclasses.dataclass(frozen=True)
class RegionCertificate:
    """What derivations/07 proves for every reference within `bounds`, with Table I's gains or
    others, at mu = mu*: eps^T Q(t) eps >= c |eps|^2 (Q of lyapunov_rates), so that the
    linearised loop obeys |eps(t)| <= sqrt(3) |eps(t0)| exp(-rate (t - t0)), rate = 2c/3; and
    |W' + eps^T Q eps| <= alpha |eps|^3 + beta |eps|^4 along the closed loop, so that on
    |eps| <= radius W' <= -(c/2) |eps|^2, and the set {W <= radius^2/4} is forward invariant
    with |eps(t)| <= sqrt(3) |eps(t0)| exp(-(c/3) (t - t0)) in it.

    Attributes: bounds; mu = mu* = min(k4/2, 1/(2 v_max), mu_0) with a mu_0 + b mu_0^2 = k2/2
    (s/m); c = min(k1/2, mu v_min^2/2, k2/2, k3, k4/2) (1/s); rate = 2c/3 (1/s); alpha, beta,
    the remainder's coefficients; radius, the positive root r of alpha r + beta r^2 = c/2.
    """

    bounds: ReferenceBounds
    mu: float
    c: float
    rate: float
    alpha: float
    beta: float
    radius: float


def certificate(bounds=None, params=TABLE_I):
    """The region certificate of derivations/07 for the references within `bounds`.

    Parameters
    ----------
    bounds : ReferenceBounds, optional
        Bounds of (A1)-(A2); Sec. V's reference's (paper_reference_bounds()) by default.
    params : RobotParameters, optional
        The gains k1..k4 (Table I's by default).

    Returns
    -------
    RegionCertificate

    Raises
    ------
    ValueError
        If `bounds` is not a ReferenceBounds or `params` not a RobotParameters.

    Examples
    --------
    >>> from ddmr.region import certificate
    >>> paper = certificate()
    >>> f"{paper.mu:.4f} {paper.c:.4f} {paper.rate:.4f} {paper.radius:.4f}"
    '0.0480 0.0960 0.0640 0.0900'
    """
    bounds = paper_reference_bounds() if bounds is None else bounds
    if not isinstance(bounds, ReferenceBounds):
        raise ValueError(f"bounds must be a ReferenceBounds, got {bounds!r}")
    k1, k2, k3, k4 = gains_of(params)
    v_max, v_min, w_max = bounds.v_max, bounds.v_min, bounds.omega_bound
    a = v_max**2 + (k2 + bounds.v_dot_max / v_min) ** 2
    b = v_max**2 * w_max**2 / (2 * k1)
    # a mu_0 + b mu_0^2 = k2/2, rationalised: the same root, and b = 0 allowed
    mu_0 = k2 / (a + math.sqrt(a**2 + 2 * b * k2))
    mu = min(k4 / 2, 1 / (2 * v_max), mu_0)
    c = min(k1 / 2, mu * v_min**2 / 2, k2 / 2, k3, k4 / 2)
    alpha = 2 * mu * v_max * math.sqrt(k2**2 + v_max**2 + 1) / (3 * math.sqrt(3))
    beta = math.sqrt((abs(1 - k2 * mu) * v_max) ** 2 + (k2 + mu * v_max**2) ** 2 + 1) / 6
    radius = c / (alpha + math.sqrt(alpha**2 + 2 * beta * c))  # alpha r + beta r^2 = c/2
    return RegionCertificate(bounds, mu, c, 2 * c / 3, alpha, beta, radius)


def _constant_speed(bounds):
    if not isinstance(bounds, ReferenceBounds):
        raise ValueError(f"bounds must be a ReferenceBounds, got {bounds!r}")
    if bounds.v_min != bounds.v_max or bounds.v_dot_max != 0:
        raise ValueError(f"bounds must be those of a reference of constant speed (v_min = v_max, "
                         f"v_dot_max = 0), got {bounds!r}")
    return bounds.v_max


def _rate_constant(bounds, params, kappa):
    """kappa, checked, or c/2 of the bounds' certificate."""
    if kappa is None:
        return certificate(bounds, params).c / 2
    return positive("kappa", kappa)


def _positive_definite(matrix):
    """True if the symmetric interval matrix (lists of mpmath.iv numbers) is positive definite
    for every matrix within it: each pivot of its LDL^T factorisation, enclosed in interval
    arithmetic, is > 0 (False if one is not, which proves nothing)."""
    n = len(matrix)
    low, pivots = [[None] * n for _ in range(n)], [None] * n
    for j in range(n):
        pivots[j] = matrix[j][j] - sum((low[j][k] ** 2 * pivots[k] for k in range(j)), iv.mpf(0))
        if not pivots[j].a > 0:
            return False
        for i in range(j + 1, n):
            low[i][j] = (matrix[i][j] - sum((low[i][k] * low[j][k] * pivots[k] for k in range(j)),
                                            iv.mpf(0))) / pivots[j]
    return True


#: What interval_function evaluates, each in interval arithmetic: arithmetic, and these.
_INTERVAL_FUNCTIONS = {"sqrt": iv.sqrt, "sin": iv.sin, "cos": iv.cos, "exp": iv.exp, "pi": iv.pi,
                       "mpf": iv.mpf, "matrix": iv.matrix}


def interval_function(args, expr):
    """expr (a SymPy expression or matrix) as a function of mpmath.iv intervals: each value it
    returns encloses the values of expr over the intervals it is given (lambdify onto iv's
    arithmetic; rationals and floats become intervals that hold them).  A matrix gives a list
    of its rows.

    Raises
    ------
    ValueError
        If expr holds a function other than sin, cos, exp, sqrt and abs, or a symbol not in args.

    Examples
    --------
    >>> import sympy as sp
    >>> from mpmath import iv
    >>> from ddmr.region import interval_function
    >>> s = sp.Symbol("s")
    >>> enclosure = interval_function([s], sp.sin(s) - 2 * s / sp.pi)(iv.mpf([0, 1]))
    >>> bool(enclosure.a < 0 < enclosure.b)   # a wide enclosure proves nothing here
    True
    >>> interval_function([s], sp.tan(s))
    Traceback (most recent call last):
    ...
    ValueError: expr must hold only arithmetic and sin, cos, exp, sqrt, abs, got tan
    """
    args = [sp.sympify(a) for a in args]
    matrix = isinstance(expr, sp.MatrixBase)
    expr = sp.ImmutableMatrix(expr) if matrix else sp.sympify(expr)
    allowed = (sp.sin, sp.cos, sp.exp, sp.Abs)
    others = {f.func.__name__ for f in expr.atoms(sp.Function)
              if not isinstance(f, allowed) and f not in args}
    if others:
        raise ValueError(f"expr must hold only arithmetic and sin, cos, exp, sqrt, abs, got "
                         f"{', '.join(sorted(others))}")
    leftover = expr.free_symbols - set(args) - {t}   # t: the argument of v_r(t) and such
    if leftover:
        raise ValueError(f"expr must depend on {', '.join(map(str, args))} only, got "
                         f"{', '.join(sorted(map(str, leftover)))}")
    target = expr.tolist() if matrix else expr   # a matrix as lists of rows
    return sp.lambdify(args, target, modules=[_INTERVAL_FUNCTIONS, "mpmath"])


def _vertices(bounds, radius):
    """(v_r, omega_r, xi, sigma) at the corners of the box that holds them on |eps| <= radius:
    v_r = +-v_max, omega_r at its bounds, xi = phi_e in [-radius, radius], and
    sigma = sin(phi_e)/phi_e in [sigma_low, 1] with sigma_low <= sin(radius)/radius (radius <= pi:
    sin(s)/s decreases on [0, pi]), sigma_low the lower end of its interval enclosure."""
    sigma_low = float((iv.sin(iv.mpf(radius)) / radius).a)   # 53 bits: exactly a float
    return [(sign * bounds.v_max, w, sign_xi * radius, s)
            for sign in (1.0, -1.0) for w in (bounds.omega_min, bounds.omega_max)
            for sign_xi in (1.0, -1.0) for s in (sigma_low, 1.0)]


def region_holds(radius, bounds=None, params=TABLE_I, kappa=None):
    """Whether the interval certificate proves W' <= -kappa |eps|^2 on |eps| <= radius.

    For a reference of constant speed (v_r' = 0), W' = -eps^T M eps exactly (vertex_matrix:
    M at xi = phi_e, sigma = sin(phi_e)/phi_e).  On |eps| <= radius the stand-ins lie in a box
    (_vertices) and M is affine in each of xi, sigma, omega_r separately, so the smallest
    eigenvalue of M, a concave function of each, is smallest at a corner of the box; each corner's
    M - kappa I is shown positive definite in interval arithmetic (mpmath.iv).  mu = mu* of the
    bounds' certificate, taken as the float it is.

    Parameters
    ----------
    radius : float
        In (0, pi].
    bounds : ReferenceBounds, optional
        Of a reference of constant speed (v_min = v_max, v_dot_max = 0); Sec. V's by default.
    params : RobotParameters, optional
        The gains (Table I's by default).
    kappa : float, optional
        The rate constant, > 0; c/2 of the certificate by default.

    Returns
    -------
    bool
        True only if every corner is proved positive definite.

    Raises
    ------
    ValueError
        Naming a bad argument.
    """
    bounds = paper_reference_bounds() if bounds is None else bounds
    _constant_speed(bounds)
    radius = in_range("radius", radius, (1e-12, math.pi))
    gains = gains_of(params)
    kappa = _rate_constant(bounds, params, kappa)
    mu = certificate(bounds, params).mu
    exact = {g: sp.Rational(value) for g, value in zip(GAINS, gains)}   # floats are rationals
    M = vertex_matrix().xreplace(exact) - sp.Rational(kappa) * sp.eye(5)
    corner = interval_function((control.v_r, control.omega_r, XI, SIGMA, MU), M)
    for v, w, xi, sigma in _vertices(bounds, radius):
        if not _positive_definite(corner(*(iv.mpf(value) for value in (v, w, xi, sigma, mu)))):
            return False
    return True


def certified_radius(bounds=None, params=TABLE_I, kappa=None, step=0.01):
    """The largest multiple of `step` in (0, pi] on which region_holds() proves
    W' <= -kappa |eps|^2, for a reference of constant speed: so that {W <= radius^2/4} is forward
    invariant, with |eps(t)| <= sqrt(3) |eps(t0)| exp(-(2 kappa/3) (t - t0)) in it.

    The multiple is found in floating point (the corners' smallest eigenvalues, which only
    shrink as the box grows), then proved by region_holds(); if that fails, the next smaller.

    Parameters
    ----------
    bounds : ReferenceBounds, optional
        Of a reference of constant speed; Sec. V's by default.
    params : RobotParameters, optional
        The gains (Table I's by default).
    kappa : float, optional
        The rate constant, > 0; c/2 of the bounds' certificate by default.
    step : float, optional
        The grid of radii, in [1e-6, 0.5].

    Returns
    -------
    float
        The radius (a multiple of step).

    Raises
    ------
    ValueError
        Naming a bad argument, or if not even `step` is proved.

    Examples
    --------
    >>> from ddmr.region import certificate, certified_radius
    >>> certified_radius(), f"{certificate().radius:.3f}"   # Sec. V; the general bound
    (2.03, '0.090')
    """
    bounds = paper_reference_bounds() if bounds is None else bounds
    _constant_speed(bounds)
    step = in_range("step", step, (1e-6, 0.5))
    kappa = _rate_constant(bounds, params, kappa)
    mu = certificate(bounds, params).mu
    M = numeric.function_of((XI, SIGMA, control.v_r, control.omega_r, MU), vertex_matrix(), params)

    def smallest(radius):
        return min(np.linalg.eigvalsh(np.reshape(M(xi, sigma, v, w, mu), (5, 5))).min()
                   for v, w, xi, sigma in _vertices(bounds, radius))

    low, high = 0, int(math.pi / step)   # smallest(low * step) > kappa >= ... (high: unknown)
    if smallest(high * step) > kappa:
        low = high
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (middle, high) if smallest(middle * step) > kappa else (low, middle)
    for k in range(low, 0, -1):
        if region_holds(k * step, bounds, params, kappa):
            return round(k * step, 12)
    raise ValueError(f"no radius of {step:g} or more is proved for kappa = {kappa:g}")


#: measured_radius: the nearest directions refined, at each end of omega_r's range.
STARTS = 2


@dataclasses.dataclass(frozen=True)
class MeasuredRadius:
    """Where W' <= -kappa |eps|^2 was seen to fail nearest the origin (measured_radius).

    Attributes
    ----------
    radius : float
        |witness|.
    witness : tuple of float
        eps = (x_e, y_e, phi_e, e4, e5) with W' = -kappa |eps|^2 (to the root finder's
        tolerance), the inequality failing just beyond it along its ray.
    omega_r : float
        The value of omega_r there (an end of its range: W' is affine in omega_r).
    """

    radius: float
    witness: tuple
    omega_r: float


def measured_radius(bounds=None, params=TABLE_I, kappa=None, samples=2000, seed=0):
    """The radius of the largest ball on which W' <= -kappa |eps|^2 was seen to hold, for a
    reference of constant speed v_r = +v_max: a measurement, not a proof (certified_radius).

    W' (lyapunov_rates, v_r' = 0) is affine in omega_r, so only the ends of its range are tried.
    Along each of `samples` random directions (numpy's default generator from `seed`) the first
    radius in (0, 2 pi] where W' + kappa |eps|^2 >= 0 is found (a grid of 128 radii, then
    Brent's method); the STARTS nearest directions at each end are refined by Nelder-Mead over the
    direction.  The nearest point found is the witness.

    Parameters
    ----------
    bounds : ReferenceBounds, optional
        Of a reference of constant speed; Sec. V's by default.
    params : RobotParameters, optional
        The gains (Table I's by default).
    kappa : float, optional
        The rate constant, > 0; c/2 of the bounds' certificate by default.
    samples : int, optional
        The number of random directions, in [10, 10^6].
    seed : int, optional
        The seed of the directions.

    Returns
    -------
    MeasuredRadius

    Raises
    ------
    ValueError
        Naming a bad argument, or if the inequality holds along every direction tried.

    Examples
    --------
    >>> from ddmr.region import measured_radius
    >>> found = measured_radius()
    >>> f"{found.radius:.3g}", f"{abs(found.witness[2]):.2f}", found.omega_r   # phi_e near pi
    ('3.06', '3.01', 3.0)
    """
    bounds = paper_reference_bounds() if bounds is None else bounds
    v_r = _constant_speed(bounds)
    kappa = _rate_constant(bounds, params, kappa)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 10 <= samples <= 10**6:
        raise ValueError(f"samples must be an integer in [10, 1000000], got {samples!r}")
    mu = certificate(bounds, params).mu
    rate = lyapunov_rates()[0].xreplace({control.v_r_dot: 0, control.v_r: v_r, MU: mu})
    rate = rate + kappa * sum(e**2 for e in control.ERROR_STATE)   # >= 0 where it fails
    arguments = (*control.ERROR_STATE, control.omega_r)
    excess = numeric.function_of(arguments, rate, params)                  # arrays
    excess_at = numeric.function_of(arguments, rate, params, backend="math")  # one point
    radii = np.linspace(0.0, 2 * math.pi, 129)[1:]
    directions = np.random.default_rng(seed).standard_normal((samples, 5))
    directions /= np.linalg.norm(directions, axis=1)[:, None]

    def first_failure(u, w):
        u = np.asarray(u, dtype=float) / np.linalg.norm(u)
        failing = excess(*(radii[:, None] * u).T, w) >= 0
        if not failing.any():
            return math.inf
        k = int(np.argmax(failing))
        if k == 0:
            return 0.0
        return brentq(lambda r: excess_at(*(r * u), w), radii[k - 1], radii[k], xtol=1e-12)

    best = None
    for w in (bounds.omega_min, bounds.omega_max):
        ends = excess(*(radii[:, None, None] * directions[None]).transpose(2, 0, 1), w) >= 0
        first = np.where(ends.any(axis=0), radii[np.argmax(ends, axis=0)], math.inf)
        for start in directions[np.argsort(first, kind="stable")[:STARTS]]:
            found = minimize(first_failure, start, args=(w,), method="Nelder-Mead",
                             options=dict(xatol=1e-5, fatol=1e-8, maxiter=2000))
            radius = first_failure(found.x, w)
            if best is None or radius < best[0]:
                best = (radius, found.x / np.linalg.norm(found.x), w)
    if best is None or not math.isfinite(best[0]):
        raise ValueError(f"W' <= -{kappa:g} |eps|^2 held along every direction tried, up to 2 pi")
    radius, u, w = best
    return MeasuredRadius(float(radius), tuple(float(e) for e in radius * u), float(w))
