"""The closed loop of Sec. V integrated, one run at a time: simulate() with scipy's solve_ivp,
simulate_sampled() with the law sampled at a fixed step and the torques held (erratum E38), and
evaluate() for states and signals at any time inside a run.

The plant (10) and kinematics, the torque law (11), the law (14), (20), (27) and the unicycle
reference reach this module as the generated functions of ddmr.numeric.  The record of a run
(Simulation) and the checks both loops share are in ddmr.closed_loop; many runs at once in
ddmr.batch; run metrics in ddmr.metrics; the comparison with the paper in ddmr.reproduction.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp

from . import numeric, tableaus
from .checks import choice, grid_size, in_range, perturbed, positive, real
from .closed_loop import (SIGNAL_NAMES, STATE_NAMES, Simulation, SimulationError, check_run,
                          check_start, describe, make_simulation, reference_at, signals_on_grid,
                          stage_signals)
from .control import wrap_angle
from .parameters import TABLE_I
from .scenario import POSE0, REFERENCE_POSE0, T_FINAL, VELOCITY0, paper_reference

__all__ = ["STATE_NAMES", "SIGNAL_NAMES", "DERIVATIVES", "METHOD", "METHODS", "RTOL", "ATOL",
           "RTOL_RANGE", "ATOL_RANGE", "MAX_RHS", "MAX_OUTPUT_POINTS", "OUTPUT_STEP", "STATE_LIMIT",
           "PLANT_STEP", "SimulationError", "Simulation", "simulate", "simulate_sampled",
           "evaluate"]

#: How simulate_sampled() takes the derivatives of (26): from (15), or by backward differences.
DERIVATIVES = ("exact", "backward")

#: Integrator settings of the main scenario.  DOP853 (Dormand-Prince 8(5,3)): the closed loop
#: is smooth and not stiff (its fastest rates are the gains, ~10 1/s), so a high-order explicit
#: method reaches tight tolerances in few steps, and its 7th-order dense output gives the
#: signals between steps to about the same accuracy.
METHOD = "DOP853"
#: The methods simulate() accepts (solve_ivp's): others serve as independent checks
#: (reproduce/04_numerical_trust.ipynb) and as the Simulink-defaults reading (ode45 is RK45's pair).
METHODS = ("DOP853", "RK45", "Radau", "LSODA")
RTOL = 1e-10
ATOL = 1e-12
#: The tolerances simulate() accepts: below 100 machine epsilons solve_ivp raises rtol itself;
#: above 1e-3 (rtol) or 1e-6 (atol), Simulink's defaults, the dense output and the settling times
#: computed from it are no longer trustworthy (at rtol 1e-2 a settling time comes out 9 times
#: too late).  ddmr.reproduction.key_numbers() warns about any run looser than RTOL, ATOL.
RTOL_RANGE = (100 * np.finfo(float).eps, 1e-3)
ATOL_RANGE = (1e-300, 1e-6)
#: The most right-hand-side evaluations simulate() spends before it stops: the main scenario
#: needs about 3000 (DOP853) or 20000 (Radau); an explicit method on a stiff loop (gains of 1e4
#: and more) needs millions, so the bound turns a hang into an error in a few seconds.
MAX_RHS = 300_000
#: The largest output grid (and sample count of simulate_sampled): 21 arrays of this many floats
#: take about 170 MB.  A longer run needs a coarser t_eval (or step).
MAX_OUTPUT_POINTS = 1_000_001
#: Default output grid step (s): fine enough for the figures and for locating extrema.
OUTPUT_STEP = 1e-3
#: A state whose magnitude exceeds this is taken as a blown-up run (SI units; a 10 s run of the
#: paper's scenario stays below 10^3).  Raise it for very long horizons.
STATE_LIMIT = 1e6
#: Largest plant step (s) inside one sample of simulate_sampled (RK4 substeps).
PLANT_STEP = 1e-3
#: Where a sample of simulate_sampled's record holds the torques the plant holds until the next.
_TAU_R, _TAU_L = SIGNAL_NAMES.index("tau_R"), SIGNAL_NAMES.index("tau_L")


# --- the generated functions of one run -------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class _Loop:
    """One run's generated functions (scalar and array) and the arguments its robot gives them."""

    scalar: numeric.LoopFunctions
    array: numeric.LoopFunctions
    arguments: numeric.Arguments


def _loop(params, plant_point, law, error_pose):
    scalar = numeric.loop_functions(law, error_pose, plant_point, "math")
    return _Loop(scalar, numeric.loop_functions(law, error_pose, plant_point, "numpy"),
                 scalar.arguments(params))


# --- the continuous loop -----------------------------------------------------------------------

def simulate(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, pose0=POSE0,
             velocity0=VELOCITY0, reference_pose0=REFERENCE_POSE0, plant_point="C",
             law="corrected", error_pose="corrected", rtol=RTOL, atol=ATOL, max_step=math.inf,
             t_eval=None, state_limit=STATE_LIMIT, method=METHOD, max_rhs=MAX_RHS):
    """Integrate the closed loop from t = 0 to t_final with solve_ivp.

    Parameters
    ----------
    params : RobotParameters, optional
        The robot and the gains k1..k4 (Table I by default).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r'); the paper's (ddmr.scenario.paper_reference) by
        default.
    t_final : float, optional
        The end of the run (s), > 0.
    pose0 : sequence of 3 floats, optional
        (x, y, phi) of the tracked point at t = 0.  The wheel angles start at 0.
    velocity0 : sequence of 2 floats, optional
        (v, omega) at t = 0.
    reference_pose0 : sequence of 3 floats, optional
        (x_r, y_r, phi_r) at t = 0.
    plant_point : {"C", "A"}, optional
        "C": the tracked point moves as x' = v cos phi, y' = v sin phi (what (15) assumes; the
        main scenario); "A": the paper's (6).
    law : {"corrected", "printed"}, optional
        (27) as derived or as printed (erratum E33).
    error_pose : {"corrected", "printed"}, optional
        (14) as derived or as printed (erratum E22).
    rtol, atol : float, optional
        solve_ivp's tolerances, in RTOL_RANGE and ATOL_RANGE.
    max_step : float, optional
        solve_ivp's largest step (s); inf by default.
    t_eval : None, "steps" or sequence of float, optional
        The output times, increasing, in [0, t_final]; by default a grid of step OUTPUT_STEP.
        "steps": the integrator's own steps, with no dense output kept, so the run is what a plot
        of the solver's output shows (extremes are not refined, evaluate() interpolates
        linearly: a reading of Sec. V, see ddmr.reproduction).
    state_limit : float, optional
        A state beyond this magnitude stops the run (an initial state beyond it is refused).
    method : {"DOP853", "RK45", "Radau", "LSODA"}, optional
        solve_ivp's method (METHODS; METHOD by default).
    max_rhs : int, optional
        The most right-hand-side evaluations (MAX_RHS by default).

    Returns
    -------
    Simulation
        The states and signals on the output grid, with solve_ivp's dense output.

    Raises
    ------
    ValueError
        Naming a bad argument (parameters too: ddmr.numeric.LoopFunctions.arguments).
    SimulationError
        Saying when and why, if the run blows up, the reference is not 4 finite numbers at a
        time it is called (an output time included), or it needs more than max_rhs evaluations.

    Examples
    --------
    >>> sim = simulate(t_final=0.1)
    >>> round(float(sim.tau_L[0]), 3), round(float(sim.x_e[-1]), 3)
    (6.726, 0.063)
    """
    pose0, velocity0, reference_pose0 = check_run(params, reference, t_final, pose0, velocity0,
                                                      reference_pose0, plant_point, law, error_pose)
    rtol, atol = in_range("rtol", rtol, RTOL_RANGE), in_range("atol", atol, ATOL_RANGE)
    real("max_step", max_step, allow_inf=True)
    state_limit = positive("state_limit", state_limit)
    choice("method", method, METHODS)
    t_final = float(t_final)
    steps = isinstance(t_eval, str) and t_eval == "steps"
    t_eval = None if steps else _output_grid(t_final, t_eval)

    loop = _loop(params, plant_point, law, error_pose)
    gains = max(params.k1, params.k2, params.k3, params.k4)
    rhs = _right_hand_side(loop, reference, int(positive("max_rhs", max_rhs)), gains)

    def too_large(t, s):
        return state_limit - max(map(abs, s))
    too_large.terminal = True

    s0 = (*perturbed("pose0", pose0), *perturbed("velocity0", velocity0), 0.0, 0.0,
          *perturbed("reference_pose0", reference_pose0))
    check_start(s0, state_limit)   # the event above fires only on crossing the limit
    sol = solve_ivp(rhs, (0.0, t_final), s0, method=method, rtol=rtol, atol=atol, max_step=max_step,
                    dense_output=not steps, events=too_large)
    if sol.status == 1:
        t_end, s_end = sol.t_events[0][0], sol.y_events[0][0]
        raise SimulationError(describe(t_end, s_end, f"a state exceeded state_limit = {state_limit:g}"))
    if sol.status != 0:
        raise SimulationError(describe(sol.t[-1], sol.y[:, -1], f"the integrator stopped: {sol.message}"))

    t_eval, states = (sol.t, sol.y) if steps else (t_eval, sol.sol(t_eval))
    signals = signals_on_grid(loop, reference, t_eval, states)
    settings = dict(kind="steps" if steps else "continuous", plant_point=plant_point, law=law,
                    error_pose=error_pose, pose0=pose0, velocity0=velocity0,
                    reference_pose0=reference_pose0, t_final=t_final, method=method, rtol=rtol,
                    atol=atol, max_step=float(max_step), n_rhs=int(sol.nfev))
    return make_simulation(t_eval, states, signals, params, reference, settings, None if steps else sol.sol)


def _output_grid(t_final, t_eval):
    """The output times: t_eval checked, or a grid of step at most OUTPUT_STEP ending at t_final."""
    if t_eval is None:
        grid_size("the output step", t_final, OUTPUT_STEP, MAX_OUTPUT_POINTS)
        return np.linspace(0.0, t_final, max(1, round(t_final / OUTPUT_STEP)) + 1)
    if isinstance(t_eval, str):
        raise ValueError(f"t_eval must be None, 'steps' or increasing times, got {t_eval!r}")
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size < 2:
        raise ValueError(f"t_eval must be a sequence of at least two times, got {t_eval!r}")
    if not np.all(np.isfinite(t_eval)) or np.any(np.diff(t_eval) <= 0) or t_eval[0] < 0 \
            or t_eval[-1] > t_final:
        raise ValueError(f"t_eval must be increasing finite times in [0, t_final], got {t_eval!r}")
    if t_eval.size > MAX_OUTPUT_POINTS:
        raise ValueError(f"t_eval has {t_eval.size} points, more than MAX_OUTPUT_POINTS = {MAX_OUTPUT_POINTS}")
    return t_eval


def _too_much_work(t, calls, gains):
    """Why the right-hand side was called more than `calls` times by time t.  An explicit method
    on a loop made stiff by its gains needs steps of about 1/gains (a dozen calls each); calls far
    closer together than that mean that something else, the state or the reference, changes that
    fast, and then the gains are not blamed."""
    why = f"more than MAX_RHS = {calls} evaluations of the right-hand side"
    if t / calls * gains >= 1e-3:
        return f"{why}; the loop is probably stiff (its largest gain is {gains:g} 1/s): try " \
               f"method='Radau' or smaller gains"
    return f"{why}, {t / calls:.2g} s of run time each, far less than the gains' time scale " \
           f"1/k = {1 / gains:.2g} s: not the gains but the state or the reference changes this fast"


def _right_hand_side(loop, reference, max_rhs, gains):
    """solve_ivp's f(t, s) from the generated closed loop, with every call checked and counted
    (gains: the largest gain, to say why MAX_RHS was reached)."""
    field, parameters = loop.scalar.field, loop.arguments.stage + loop.arguments.nu
    isfinite = math.isfinite
    calls = 0

    def rhs(t, s):
        nonlocal calls
        calls += 1
        if calls > max_rhs:
            raise SimulationError(describe(t, s, _too_much_work(t, max_rhs, gains)))
        # Python floats: arithmetic on numpy scalars (what unpacking s gives) is ~3x slower.
        x, y, ph, vv, om, _, _, xr, yr, phr = s.tolist()
        ref = reference_at(reference, t, s)
        try:
            out = field(x, y, ph, vv, om, xr, yr, phr, *ref, *parameters)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(describe(t, s, f"the model could not be evaluated ({error})")) from None
        if not all(map(isfinite, out)):
            bad = next(n for n, val in zip(STATE_NAMES, out) if not isfinite(val))
            raise SimulationError(describe(t, s, f"the rate of {bad} is not finite"))
        return out
    return rhs


# --- the sampled loop --------------------------------------------------------------------------

def simulate_sampled(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, step=1e-3,
                     derivative="backward", pose0=POSE0, velocity0=VELOCITY0,
                     reference_pose0=REFERENCE_POSE0, plant_point="C", law="corrected",
                     error_pose="corrected", state_limit=STATE_LIMIT, plant_step=PLANT_STEP):
    """A fixed-step, sampled-data reading of Sec. V (erratum E38).

    At each sample t_k = k step the controller measures the state and computes u = (26) and
    tau = (11); tau is held until t_{k+1} (zero-order hold), and the plant and the reference are
    integrated over the sample with classical RK4 substeps of at most plant_step.

    Parameters
    ----------
    step : float, optional
        The sample step (s); it must divide t_final.
    derivative : {"backward", "exact"}, optional
        "exact": (26) with q_e' from (15), i.e. the law (27) as ddmr builds it, only sampled;
        "backward": q_e' = (q_e(t_k) - q_e(t_{k-1})) / step, the "finite difference time
        approximation" of Sec. V, with q_e' = 0 at the first sample (no previous sample; what
        Simulink's Derivative block outputs).  The quantity differenced is the error pose q_e,
        because that is the derivative (26) contains (Sec. V says v_e'; see
        reproduce/03_readings.ipynb).
    plant_step : float, optional
        The largest RK4 substep (s) of the plant inside a sample.
    params, reference, t_final, pose0, velocity0, reference_pose0 : optional
        As simulate().
    plant_point, law, error_pose, state_limit : optional
        As simulate().

    Returns
    -------
    Simulation
        On the sample times; the signals are the ones the controller used.

    Raises
    ------
    ValueError
        Naming a bad argument.
    SimulationError
        Saying when and why, if the run blows up or the reference is not 4 finite numbers.

    Examples
    --------
    At the first sample the backward difference has no previous sample, so the torque differs
    from the law's:

    >>> sampled = simulate_sampled(t_final=0.1, step=0.01)
    >>> exact = simulate_sampled(t_final=0.1, step=0.01, derivative="exact")
    >>> sampled.t.size
    11
    >>> round(float(sampled.tau_L[0]), 3), round(float(exact.tau_L[0]), 3)
    (5.597, 6.726)
    """
    pose0, velocity0, reference_pose0 = check_run(params, reference, t_final, pose0, velocity0,
                                                      reference_pose0, plant_point, law, error_pose)
    step = positive("step", step)
    choice("derivative", derivative, DERIVATIVES)
    state_limit = positive("state_limit", state_limit)
    grid_size("step", t_final, step, MAX_OUTPUT_POINTS)
    n = int(round(t_final / step))
    if n < 1 or not math.isclose(n * step, t_final, rel_tol=1e-9):
        raise ValueError(f"step must divide t_final = {t_final!r}, got {step!r}")
    loop = _loop(params, plant_point, law, error_pose)
    plant_step = positive("plant_step", plant_step)
    substeps = max(1, math.ceil(step / plant_step - 1e-9))
    hold = _held_torque_step(loop, reference, step / substeps, substeps)
    controller = _sampled_controller(loop, params, derivative, step)

    s = np.array((*perturbed("pose0", pose0), *perturbed("velocity0", velocity0), 0.0, 0.0,
                  *perturbed("reference_pose0", reference_pose0)))
    check_start(s, state_limit)
    times, states, signals = [], [], []
    for k in range(n + 1):
        t = k * step
        if not np.all(np.isfinite(s)) or np.max(np.abs(s)) > state_limit:
            raise SimulationError(describe(t, s, f"a state is not finite or exceeds state_limit = "
                                                  f"{state_limit:g}"))
        sample = controller(t, s, reference_at(reference, t, s))
        times.append(t)
        states.append(s.copy())
        signals.append(sample)
        if k < n:
            s = hold(t, s, sample[_TAU_R], sample[_TAU_L])
    settings = dict(kind="sampled", plant_point=plant_point, law=law, error_pose=error_pose,
                    pose0=pose0, velocity0=velocity0, reference_pose0=reference_pose0,
                    t_final=float(t_final), step=step, derivative=derivative, substeps=substeps)
    return make_simulation(times, np.array(states).T, np.array(signals, dtype=float).T, params, reference, settings)


def _sampled_controller(loop, params, derivative, step):
    """signals(t, s, reference value): what the controller computes at one sample (SIGNAL_NAMES),
    with the law (27), or (26) with q_e' by a backward difference (kept between calls)."""
    gains = tuple(getattr(params, name) for name in ("k1", "k2", "k3", "k4"))
    tau_args = loop.arguments.torque
    pose = [numeric.STAGE[name] for name in ("x_e", "y_e", "phi_e")]
    previous = None

    def signals(t, s, ref):
        nonlocal previous
        x, y, ph, vv, om, _, _, xr, yr, phr = s
        out = loop.scalar.stage(x, y, ph, vv, om, xr, yr, phr, *ref, *loop.arguments.stage)
        if derivative == "backward":
            x_e, y_e, phi_e = (out[i] for i in pose)
            # q_e' by a backward difference, the heading's modulo 2 pi (a wrap is not a turn)
            rate = (0.0, 0.0, 0.0) if previous is None else \
                ((x_e - previous[0]) / step, (y_e - previous[1]) / step,
                 float(wrap_angle(phi_e - previous[2])) / step)
            u1, u2 = loop.scalar.fd_law(x_e, y_e, phi_e, *rate, vv, om, *ref, *gains)
            out = list(out)   # (26)'s law and its torques in place of (27)'s
            out[numeric.STAGE["u1"]], out[numeric.STAGE["u2"]] = u1, u2
            out[numeric.TORQUES] = loop.scalar.torques(u1, u2, vv, om, *tau_args)
            previous = (x_e, y_e, phi_e)
        return tuple(float(value) for value in stage_signals(out, ref[0], ref[1]))
    return signals


def _held_torque_step(loop, reference, h, substeps):
    """advance(t, s, tau_R, tau_L): the plant and the reference over one sample, torques held,
    by `substeps` classical RK4 steps of h (tableaus.step)."""
    rates, ref_rates, nu_dot = loop.scalar.rates, loop.scalar.reference_rates, loop.scalar.nu_dot
    plant, nu_args = loop.arguments.plant, loop.arguments.nu
    tableau = tableaus.rk4()

    def advance(t, s, tau_R, tau_L):
        def f(t, state, out):
            _, _, ph, vv, om, _, _, _, _, phr = state[0]
            v_r, om_r = reference_at(reference, t, state[0])[:2]
            v_dot, om_dot = nu_dot(vv, om, tau_R, tau_L, *nu_args)
            xd, yd, phd, thRd, thLd = rates(ph, vv, om, *plant)
            out[0][:] = (xd, yd, phd, v_dot, om_dot, thRd, thLd, *ref_rates(phr, v_r, om_r))

        try:
            with np.errstate(over="ignore", invalid="ignore"):  # checked at the next sample
                for j in range(substeps):
                    (s,) = tableaus.step(f, t + j * h, (s,), h, tableau)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(describe(t, s, f"the model could not be evaluated ({error})")) from None
        return s
    return advance


# --- between the grid points -------------------------------------------------------------------

def evaluate(sim, times):
    """States and signals of a run at any times inside it.

    A continuous run uses its dense output and the run's own generated functions; a sampled run
    (or one kept at the solver's steps) interpolates linearly between its points, phi_e without
    crossing a wrap.

    Parameters
    ----------
    sim : Simulation
        The run.
    times : float or sequence of float
        Times inside the run, [sim.t[0], sim.t[-1]].

    Returns
    -------
    dict
        {name: array over times} for STATE_NAMES and SIGNAL_NAMES.

    Raises
    ------
    ValueError
        If a time is not finite or outside the run.

    Examples
    --------
    >>> sim = simulate(t_final=0.1)
    >>> values = evaluate(sim, [0.0, 0.05])
    >>> [round(float(tau), 3) for tau in values["tau_L"]]
    [6.726, 3.689]
    """
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any(times < sim.t[0]) \
            or np.any(times > sim.t[-1]):
        raise ValueError(f"times must be finite and inside the run, [{sim.t[0]:g}, {sim.t[-1]:g}] s, "
                         f"got {times!r}")
    if sim.solution is None:
        out = {n: np.interp(times, sim.t, getattr(sim, n)) for n in STATE_NAMES + SIGNAL_NAMES}
        out["phi_e"] = wrap_angle(np.interp(times, sim.t, np.unwrap(sim.phi_e)))
        return out
    st = sim.settings
    loop = _loop(sim.params, st["plant_point"], st["law"], st["error_pose"])
    states = sim.solution(times)
    signals = signals_on_grid(loop, sim.reference, times, states)
    return {**dict(zip(STATE_NAMES, states)), **dict(zip(SIGNAL_NAMES, signals))}
