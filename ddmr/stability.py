"""The closed loop near e = 0, in numbers: its linearisation's monodromy matrix (derivations/07).

Linearised at eps = (x_e, y_e, phi_e, e4, e5) = 0, the closed loop is eps' = A(t) eps, with
A(t) = ddmr.control.linearised_loop() at the reference's v_r(t), omega_r(t).  For a reference of
period T the monodromy matrix Phi(t0 + T, t0) maps an error at t0 to the error one period later;
its eigenvalues are the Floquet multipliers, and the loop is uniformly exponentially stable if
and only if they all lie inside the unit circle.  monodromy() integrates the variational
equation, monodromy_by_differences() differences the flow of the nonlinear loop
(ddmr.simulation.simulate); error_start() and error_path() pass between errors and a run.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from . import control, numeric, scenario
from .checks import finite_vector, in_range, positive, real
from .layout import check_reference, perturbed
from .parameters import TABLE_I, robot_parameters
from .scenario import REFERENCE_POSE0, Start, paper_reference
from .simulation import ATOL_RANGE, MAX_RHS, RTOL_RANGE, Solver, simulate
from .symbols import GAINS, t

__all__ = ["REFERENCE_PERIOD", "VARIATIONAL_RTOL", "VARIATIONAL_ATOL", "DIFFERENCE_STEP",
           "DIFFERENCE_RTOL", "DIFFERENCE_ATOL", "PERIODIC_TOLERANCE", "Floquet",
           "linearised_matrix", "liouville_determinant", "monodromy", "error_start", "error_path",
           "monodromy_by_differences", "gains_of"]


def _period(expressions):
    """The common period of expressions of ddmr.symbols.t (constants have any period)."""
    periods = {sp.periodicity(e, t) for e in expressions} - {sp.Integer(0)}
    if len(periods) != 1 or None in periods:
        raise ValueError(f"no common period of {expressions}: {periods}")
    return float(periods.pop())


#: The period of Sec. V's reference v_r = 2, omega_r = 2 + sin t: 2 pi s.
REFERENCE_PERIOD = _period((scenario.V_R, scenario.OMEGA_R))
#: Tolerances of the variational equation.  The multipliers of Sec. V's reference span many
#: decades (monodromy's example prints the two largest; the product of all five,
#: liouville_determinant(), lies far below both).  The monodromy matrix's entries are of the
#: size of the largest, so atol lies 11 decades below the second, which resolves the two
#: largest; tighter settings change no digit 07 prints.
VARIATIONAL_RTOL = 1e-12
VARIATIONAL_ATOL = 1e-22
#: The finite differences: starts at errors of +-DIFFERENCE_STEP along each axis.  The response
#: one period later (about 2e-5 times the step) lies far above the integration error of the
#: full state (rtol 1e-13 of states of size 1-10); the nonlinear terms' error is of order
#: step^2 (central differences).  Their noise, about rtol over the step (near 1e-10), resolves
#: the largest multiplier only.
DIFFERENCE_STEP = 1e-3
DIFFERENCE_RTOL = 1e-13
DIFFERENCE_ATOL = 1e-15
#: How far v_r, omega_r may differ one period apart (relative to their size) for the reference
#: to count as periodic.
PERIODIC_TOLERANCE = 1e-9


@dataclasses.dataclass(frozen=True, eq=False)
class Floquet:
    """A monodromy matrix Phi(t0 + period, t0) of the linearised loop and what follows from it.

    Attributes
    ----------
    matrix : numpy.ndarray
        Phi(t0 + period, t0), 5x5, read-only.
    period : float
        The period (s).
    t0 : float
        The start of the period (s).
    method : str
        "variational" (monodromy) or "differences" (monodromy_by_differences).
    settings : dict
        The tolerances (and the step, or the number of right-hand-side calls) it was made with.
    """

    matrix: np.ndarray
    period: float
    t0: float
    method: str      # "variational" or "differences"
    settings: dict

    @property
    def multipliers(self):
        """The Floquet multipliers (eigenvalues of the matrix), largest modulus first."""
        values = np.linalg.eigvals(self.matrix)
        return values[np.lexsort((values.imag, values.real, -np.abs(values)))]

    @property
    def spectral_radius(self):
        """The largest modulus of the multipliers."""
        return float(np.abs(self.multipliers[0]))

    @property
    def slowest_exponent(self):
        """log(spectral_radius) / period (1/s): the slowest Floquet exponent."""
        return math.log(self.spectral_radius) / self.period


def gains_of(params):
    """The gains (k1, k2, k3, k4) of a RobotParameters (a TypeError naming params otherwise)."""
    robot_parameters("params", params)
    return tuple(getattr(params, k.name) for k in GAINS)


def _check_periodic(reference, period, t0):
    """A ValueError unless v_r, omega_r repeat after `period` (where A(t) depends on them)."""
    for s in np.linspace(0.0, period, 7):
        now, later = ((values.v_r, values.omega_r) for values in
                      (check_reference(reference, t0 + s), check_reference(reference, t0 + s + period)))
        if any(abs(a - b) > PERIODIC_TOLERANCE * max(1.0, abs(a)) for a, b in zip(now, later)):
            raise ValueError(f"reference must have the period {period:g} s: its (v_r, omega_r) is "
                             f"{tuple(now)} at t = {t0 + s:g} s and {tuple(later)} one period later")


def linearised_matrix(time, params=TABLE_I, reference=paper_reference):
    """The matrix A(time) of the linearised loop eps' = A(t) eps, in numbers.

    A = S(t) - diag(k1, 0, k2, k3, k4) with S skew-symmetric (ddmr.control.linearised_loop).

    Parameters
    ----------
    time : float
        The time (s) at which the reference's v_r, omega_r are taken.
    params : RobotParameters, optional
        The gains k1..k4 (Table I's by default).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r'); Sec. V's by default.

    Returns
    -------
    numpy.ndarray
        A (5x5), in the order ERROR_STATE = (x_e, y_e, phi_e, e4, e5) of ddmr.control.

    Raises
    ------
    ValueError
        If `params` is not a RobotParameters or `reference` does not return 4 finite numbers.

    Examples
    --------
    >>> import numpy as np
    >>> from ddmr import TABLE_I
    >>> from ddmr.stability import linearised_matrix
    >>> A = linearised_matrix(0.0)  # v_r = 2, omega_r = 2 + sin(0)
    >>> damping = np.diag([TABLE_I.k1, 0, TABLE_I.k2, TABLE_I.k3, TABLE_I.k4])
    >>> bool(np.allclose(A + A.T, -2 * damping)), float(A[0, 1]), float(A[1, 2])
    (True, 2.0, 2.0)
    """
    gains = gains_of(params)
    values = check_reference(reference, time)
    return np.asarray(numeric.linearised_loop_function()(values.v_r, values.omega_r, *gains),
                      dtype=float)


def liouville_determinant(params=TABLE_I, reference=paper_reference, period=REFERENCE_PERIOD,
                          t0=0.0):
    """det Phi(t0 + period, t0), the product of the Floquet multipliers, by Liouville's formula:
    exp of the integral of tr A(t) over the period.  tr A = -(k1 + k2 + k3 + k4) is the same at
    every t for every reference (A = S - D, S skew-symmetric), so the integral is period times
    the trace at t0.

    Examples
    --------
    Sec. V's reference with Table I's gains: far below what the variational equation resolves.

    >>> from ddmr.stability import liouville_determinant
    >>> f"{liouville_determinant():.3g}"
    '3.12e-96'
    """
    gains_of(params)
    period = positive("period", period)
    return math.exp(period * float(np.trace(linearised_matrix(t0, params, reference))))


def monodromy(params=TABLE_I, reference=paper_reference, period=REFERENCE_PERIOD, t0=0.0,
              rtol=VARIATIONAL_RTOL, atol=VARIATIONAL_ATOL):
    """The monodromy matrix Phi(t0 + period, t0) of eps' = A(t) eps, from the variational equation.

    Phi' = A(t) Phi, Phi(t0) = I, integrated with solve_ivp's DOP853 (the identity through
    ddmr.layout.perturbed, as every initial state).

    Parameters
    ----------
    params : RobotParameters, optional
        The gains k1..k4 (Table I's by default).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r'), repeating after `period` in v_r, omega_r; Sec. V's
        by default.
    period : float, optional
        The period (s), > 0; Sec. V's reference's, 2 pi, by default.
    t0 : float, optional
        The start (s).
    rtol, atol : float, optional
        The integration tolerances, in ddmr.simulation.RTOL_RANGE and ATOL_RANGE.

    Returns
    -------
    Floquet
        The matrix with its multipliers (method "variational").

    Raises
    ------
    ValueError
        Naming a bad argument, or if the reference does not repeat after `period`.
    RuntimeError
        If the variational equation could not be integrated, or needed more than
        ddmr.simulation.MAX_RHS evaluations of its right-hand side.

    Examples
    --------
    Sec. V's reference: the two largest Floquet multipliers (erratum E34).

    >>> from ddmr.stability import monodromy
    >>> floquet = monodromy()
    >>> f"{floquet.spectral_radius:.2g}", f"{abs(floquet.multipliers[1]):.2g}"
    ('2.2e-05', '3e-11')

    A steady turn (v_r = 2 m/s, omega_r = 1 rad/s) makes A constant, so Phi = exp(A T):

    >>> import numpy as np
    >>> from scipy.linalg import expm
    >>> from ddmr.stability import linearised_matrix
    >>> def steady(time):
    ...     return (2.0, 1.0, 0.0, 0.0)
    >>> Phi = monodromy(reference=steady, period=1.0).matrix
    >>> bool(np.allclose(Phi, expm(linearised_matrix(0.0, reference=steady))))
    True
    """
    gains = gains_of(params)
    t0 = real("t0", t0, low=None)
    check_reference(reference, t0)
    period = positive("period", period)
    rtol = in_range("rtol", rtol, RTOL_RANGE)
    atol = in_range("atol", atol, ATOL_RANGE)
    _check_periodic(reference, period, t0)
    A = numeric.linearised_loop_function()
    calls = 0

    def rhs(time, y):
        nonlocal calls   # the work bounded as simulate's is: MAX_RHS evaluations
        calls += 1
        if calls > MAX_RHS:
            raise RuntimeError(
                f"the variational equation needed more than MAX_RHS = {MAX_RHS} evaluations, "
                f"at t = {time:.6g} s of the period [{t0:g}, {t0 + period:g}] s: a shorter period "
                f"or looser rtol, atol")
        values = check_reference(reference, time)
        return (A(values.v_r, values.omega_r, *gains) @ y.reshape(5, 5)).ravel()

    start = np.array(perturbed(tuple(np.eye(5).ravel())))
    sol = solve_ivp(rhs, (t0, t0 + period), start, method="DOP853", rtol=rtol, atol=atol)
    if sol.status != 0:
        raise RuntimeError(f"the variational equation was not integrated: {sol.message}")
    matrix = sol.y[:, -1].reshape(5, 5)
    matrix.flags.writeable = False
    return Floquet(matrix, period, t0, "variational",
                   dict(rtol=rtol, atol=atol, n_rhs=int(sol.nfev)))


def error_start(errors, params=TABLE_I, reference=paper_reference,
                reference_pose0=REFERENCE_POSE0):
    """(pose0, velocity0) of the robot that give the error eps = (x_e, y_e, phi_e, e4, e5) at
    t = 0, for the reference's pose reference_pose0 at t = 0: the pose from (14),
    q = q_r - R(phi) q_e with phi = phi_r - phi_e, the velocities from (20),
    (v, omega) = nu_d - (e4, e5) with nu_d the virtual control (18)."""
    x_e0, y_e0, phi_e0, e40, e50 = finite_vector("errors", errors, 5)
    x_r0, y_r0, phi_r0 = finite_vector("reference_pose0", reference_pose0, 3)
    gains = dict(zip(GAINS, gains_of(params)))
    values = check_reference(reference)
    v_r0, omega_r0 = values.v_r, values.omega_r
    heading = phi_r0 - phi_e0
    c, s = math.cos(heading), math.sin(heading)
    pose = (x_r0 - (c * x_e0 - s * y_e0), y_r0 - (s * x_e0 + c * y_e0), heading)
    at = {control.x_e: x_e0, control.y_e: y_e0, control.phi_e: phi_e0, control.v_r: v_r0,
          control.omega_r: omega_r0, **gains}
    v_d, omega_d = (float(e.xreplace(at)) for e in control.virtual_control())
    return pose, (v_d - e40, omega_d - e50)


def error_path(sim):
    """The error eps = (x_e, y_e, phi_e, e4, e5) at each output time of a run: shape (5, len(t))."""
    return np.array([sim.x_e, sim.y_e, sim.phi_e, sim.e4, sim.e5])


def monodromy_by_differences(params=TABLE_I, reference=paper_reference, period=REFERENCE_PERIOD,
                             step=DIFFERENCE_STEP, rtol=DIFFERENCE_RTOL, atol=DIFFERENCE_ATOL,
                             reference_pose0=REFERENCE_POSE0):
    """The monodromy matrix Phi(period, 0) of the nonlinear loop, by central differences.

    Ten runs of ddmr.simulation.simulate (the reduced model (10), the torque law (11), the law
    (27)) from the errors +-step along each axis (error_start), and Phi = D(T) D(0)^-1, D(t) the
    differences of the errors at t of each pair of runs (the errors each run really starts from,
    so that a perturbed start is accounted for).

    Parameters
    ----------
    params : RobotParameters, optional
        The robot and its gains (Table I by default).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r'), repeating after `period` in v_r, omega_r; Sec. V's
        by default.
    period : float, optional
        The period (s), > 0; Sec. V's reference's, 2 pi, by default.
    step : float, optional
        The size of the start errors, > 0.
    rtol, atol : float, optional
        The tolerances of the runs.
    reference_pose0 : sequence of 3 floats, optional
        The reference's pose (x_r, y_r, phi_r) at t = 0.

    Returns
    -------
    Floquet
        The matrix with its multipliers (method "differences").

    Raises
    ------
    ValueError
        Naming a bad argument, or if the reference does not repeat after `period`.

    Examples
    --------
    >>> import numpy as np
    >>> from ddmr.stability import monodromy, monodromy_by_differences
    >>> def steady(time):
    ...     return (2.0, 1.0, 0.0, 0.0)
    >>> nonlinear = monodromy_by_differences(reference=steady, period=0.5)
    >>> linear = monodromy(reference=steady, period=0.5)
    >>> bool(np.abs(nonlinear.matrix - linear.matrix).max() < 1e-5)
    True
    >>> f"{nonlinear.spectral_radius:.3g}"
    '0.724'
    """
    gains_of(params)
    period = positive("period", period)
    step = positive("step", step)
    _check_periodic(reference, period, 0.0)
    columns = []
    for axis in range(5):
        ends = []
        for sign in (1.0, -1.0):
            pose0, velocity0 = error_start(sign * step * np.eye(5)[axis], params, reference,
                                           reference_pose0)
            run = simulate(params, reference, t_final=period,
                           start=Start(pose0, velocity0, reference_pose0),
                           solver=Solver(rtol=rtol, atol=atol), t_eval=np.array([0.0, period]))
            ends.append(error_path(run))
        columns.append(ends[0] - ends[1])
    at_start = np.column_stack([c[:, 0] for c in columns])
    at_end = np.column_stack([c[:, -1] for c in columns])
    matrix = at_end @ np.linalg.inv(at_start)
    matrix.flags.writeable = False
    return Floquet(matrix, period, 0.0, "differences", dict(step=step, rtol=rtol, atol=atol))
