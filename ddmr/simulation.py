"""The closed loop of Sec. V integrated, one run at a time: simulate() with scipy's solve_ivp,
simulate_sampled() with the law sampled at a fixed step and the torques held (erratum E38), and
evaluate() for states and signals at any time inside a run; the record of a run (Simulation) and
the options of each integrator (Solver, Sampling).

The plant (10) and kinematics, the torque law (11), the law (14), (20), (27) and the unicycle
reference reach this module as the generated functions of ddmr.numeric.  A run starts at a
ddmr.scenario.Start in a ddmr.codegen.LoopConfig; its state and signals are laid out as
ddmr.layout names them.  Many runs at once: ddmr.batch; run metrics: ddmr.metrics; the
comparison with the paper: ddmr.reproduction.
"""
from __future__ import annotations

import dataclasses
import math
import weakref

import numpy as np
from scipy.integrate import solve_ivp

from . import numeric, tableaus
from .checks import choice, grid_size, in_range, of_type, positive, real
from .codegen import LoopConfig
from .control import wrap_angle
from .layout import (INDEX, KINEMATIC, LAW, LAW_OUTPUTS, REFERENCE_POSE, SIGNAL_NAMES, STAGE,
                     STATE_LIMIT, STATE_NAMES, TORQUES, VELOCITY, ReferenceValues, SimulationError,
                     arguments, check_reference, check_start, describe, picker, positions,
                     reference_at)
from .parameters import TABLE_I, robot_parameters
from .scenario import T_FINAL, Start, paper_reference

__all__ = ["DERIVATIVES", "METHODS", "RTOL", "ATOL", "RTOL_RANGE", "ATOL_RANGE", "MAX_RHS",
           "MAX_OUTPUT_POINTS", "MAX_PLANT_STEPS", "OUTPUT_STEP", "PLANT_STEP", "output_grid", "Solver",
           "Sampling", "Simulation", "simulate", "simulate_sampled", "evaluate"]

#: The methods simulate() accepts (solve_ivp's): DOP853 (Dormand-Prince 8(5,3)) by default, as
#: the closed loop is smooth and not stiff (its fastest rates are the gains, ~10 1/s), so a
#: high-order explicit method reaches tight tolerances in few steps, and its 7th-order dense
#: output gives the signals between steps to about the same accuracy.  The others serve as
#: independent checks (reproduce/04_numerical_trust.ipynb) and as the Simulink-defaults reading
#: (ode45 is RK45's pair).
METHODS = ("DOP853", "RK45", "Radau", "LSODA")
#: The main scenario's relative tolerance ...
RTOL = 1e-10
#: ... and its absolute tolerance.
ATOL = 1e-12
#: The tolerances solve_ivp is given (here and in ddmr.stability): below 100 machine epsilons
#: solve_ivp raises rtol itself; above 1e-3 (rtol) or 1e-6 (atol), Simulink's defaults, the dense
#: output and the settling times computed from it are no longer trustworthy (at rtol 1e-2 a
#: settling time comes out 9 times too late).  ddmr.summary.key_numbers() warns about any run
#: looser than RTOL, ATOL.
RTOL_RANGE = (100 * np.finfo(float).eps, 1e-3)
#: ... and the absolute tolerances.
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
#: How simulate_sampled() takes the derivatives of (26): from (15), or by backward differences.
DERIVATIVES = ("exact", "backward")
#: Largest plant step (s) inside one sample of simulate_sampled (RK4 substeps).
PLANT_STEP = 1e-3
#: The most RK4 steps of the plant simulate_sampled() takes (samples times substeps), checked
#: before it starts: as many as the samples of its longest run at one substep each (a substep
#: costs about 0.1 ms, so the bound is a few minutes, not a hang; a tiny plant_step would
#: otherwise make each sample take hours).
MAX_PLANT_STEPS = MAX_OUTPUT_POINTS - 1


# --- the options ----------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Solver:
    """How simulate() integrates a run: solve_ivp's method and tolerances, and its bounds.

    Attributes
    ----------
    method : {"DOP853", "RK45", "Radau", "LSODA"}
        solve_ivp's method (METHODS).
    rtol, atol : float
        solve_ivp's tolerances, in RTOL_RANGE and ATOL_RANGE.
    max_step : float
        solve_ivp's largest step (s), > 0; inf by default.
    max_rhs : int
        The most right-hand-side evaluations before the run stops (MAX_RHS).
    state_limit : float
        A state beyond this magnitude stops the run (an initial state beyond it is refused).

    Raises
    ------
    ValueError
        Naming the field, if a value is out of its range.

    Examples
    --------
    >>> Solver(method="Radau").rtol
    1e-10
    >>> Solver(rtol=0.1)
    Traceback (most recent call last):
    ...
    ValueError: rtol must lie in [2.22e-14, 0.001] (what the method supports), got 0.1
    """

    method: str = "DOP853"
    rtol: float = RTOL
    atol: float = ATOL
    max_step: float = math.inf
    max_rhs: int = MAX_RHS
    state_limit: float = STATE_LIMIT

    def __post_init__(self):
        choice("method", self.method, METHODS)
        for name, value in (("rtol", in_range("rtol", self.rtol, RTOL_RANGE)),
                            ("atol", in_range("atol", self.atol, ATOL_RANGE)),
                            ("max_step", real("max_step", self.max_step, allow_inf=True,
                                              arrays=False)),
                            ("max_rhs", positive("max_rhs", self.max_rhs)),
                            ("state_limit", positive("state_limit", self.state_limit))):
            object.__setattr__(self, name, value)
        if self.max_rhs < 1 or self.max_rhs != int(self.max_rhs):   # a count (it divides)
            raise ValueError(f"max_rhs must be a whole number >= 1, got {self.max_rhs!r}")
        object.__setattr__(self, "max_rhs", int(self.max_rhs))


@dataclasses.dataclass(frozen=True)
class Sampling:
    """How simulate_sampled() runs the loop: the law sampled every `step`, the torques held.

    Attributes
    ----------
    step : float
        The sample step (s), > 0; it must divide the run's t_final.
    derivative : {"backward", "exact"}
        "exact": (26) with q_e' from (15), i.e. the law (27) as ddmr builds it, only sampled;
        "backward": q_e' = (q_e(t_k) - q_e(t_{k-1})) / step, the "finite difference time
        approximation" of Sec. V, with q_e' = 0 at the first sample (no previous sample; what
        Simulink's Derivative block outputs).  The quantity differenced is the error pose q_e,
        because that is the derivative (26) contains (Sec. V says v_e'; see
        reproduce/03_readings.ipynb).
    plant_step : float
        The largest RK4 substep (s) of the plant inside a sample.
    state_limit : float
        A state beyond this magnitude (or not finite) at a sample stops the run.

    Raises
    ------
    ValueError
        Naming the field, if a value is out of its range.
    """

    step: float = 1e-3
    derivative: str = "backward"
    plant_step: float = PLANT_STEP
    state_limit: float = STATE_LIMIT

    def __post_init__(self):
        choice("derivative", self.derivative, DERIVATIVES)
        for name in ("step", "plant_step", "state_limit"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))


# --- the record of a run --------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True, eq=False)
class Simulation:
    """One closed-loop run: states and signals on the output grid ``t``.

    Made by simulate() and simulate_sampled() (and ddmr.contact_model's MuJoCo loop).  Every
    array has the shape of ``t`` and is read-only.  The states are integrated
    (ddmr.layout.STATE_NAMES); the signals are computed with the functions of the right-hand
    side (ddmr.layout.SIGNAL_NAMES).

    Attributes
    ----------
    t : numpy.ndarray
        The output times (s).
    x, y, phi : numpy.ndarray
        The pose of the tracked point (C or A).
    v, omega : numpy.ndarray
        The forward and angular velocities nu.
    theta_R, theta_L : numpy.ndarray
        The wheel angles (0 at t = 0).
    x_r, y_r, phi_r : numpy.ndarray
        The reference pose.
    u1, u2 : numpy.ndarray
        The acceleration law (27).
    tau_R, tau_L : numpy.ndarray
        The wheel torques (11) it commands.
    x_e, y_e, phi_e : numpy.ndarray
        The error pose (14), phi_e modulo 2 pi.
    e4, e5 : numpy.ndarray
        The velocity errors (20).
    v_r, omega_r : numpy.ndarray
        The reference's velocities.
    params : RobotParameters
        The robot and its gains.
    reference : callable
        t -> (v_r, omega_r, v_r', omega_r'), as given.
    start : ddmr.scenario.Start
        Where the run started (as given, before any perturbation).
    loop : ddmr.codegen.LoopConfig
        Its law, error pose and plant point.
    settings : dict
        How the run was integrated: its kind ("continuous", "steps", "sampled", "mujoco"),
        t_final, and the integrator's options (a Solver's or a Sampling's fields).
    solution : object or None
        solve_ivp's dense output, used by evaluate() between grid points (None for a sampled run
        or one kept at the solver's steps).

    Examples
    --------
    >>> from ddmr import simulate
    >>> sim = simulate(t_final=0.1)
    >>> sim.t.size, round(float(sim.tau_L[0]), 3), sim.settings["kind"], sim.loop.law
    (101, 6.726, 'continuous', 'corrected')
    >>> sim.state().shape
    (101, 10)
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    theta_R: np.ndarray
    theta_L: np.ndarray
    x_r: np.ndarray
    y_r: np.ndarray
    phi_r: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    tau_R: np.ndarray
    tau_L: np.ndarray
    x_e: np.ndarray
    y_e: np.ndarray
    phi_e: np.ndarray
    e4: np.ndarray
    e5: np.ndarray
    v_r: np.ndarray
    omega_r: np.ndarray
    params: object
    reference: object
    start: Start
    loop: LoopConfig
    settings: dict
    solution: object = None

    @property
    def span(self):
        """(start, end) of the times the run can give values at (s): with a dense output, from 0
        to settings["t_final"], whatever part of it the grid ``t`` records; else the grid's
        first and last times."""
        if self.solution is None:
            return float(self.t[0]), float(self.t[-1])
        return 0.0, float(self.settings.get("t_final", self.t[-1]))

    def state(self):
        """The states as an array of shape (len(t), 10), columns in STATE_NAMES order."""
        return np.column_stack([getattr(self, n) for n in STATE_NAMES])

    def samples_until(self, t_end, name="t_end"):
        """How many of the run's times are at most t_end (s), to a relative 1e-12 (so that a time
        of the grid, as a sum of steps, counts as reached).  ValueError, naming the argument as
        `name`, if t_end is not a real number or keeps fewer than two times."""
        t_end = real(name, t_end, arrays=False)
        n = int(np.searchsorted(self.t, t_end * (1 + 1e-12), side="right"))
        if n < 2:
            raise ValueError(f"{name} must cover at least two times of the run, got {t_end!r}")
        return n

    def until(self, t_end):
        """The run up to t_end (s), as if it had stopped there: every array cut after
        samples_until(t_end) times, settings["t_final"] the last time kept."""
        n = self.samples_until(t_end)
        cut = {f.name: getattr(self, f.name)[:n] for f in dataclasses.fields(self)
               if isinstance(getattr(self, f.name), np.ndarray)}
        return dataclasses.replace(self, settings=dict(self.settings, t_final=float(self.t[n - 1])),
                                   **cut)

    @property
    def v_d(self):
        """The virtual control v_d of (18), from its velocity error: e4 = v_d - v (20)."""
        return self.v + self.e4

    @property
    def omega_d(self):
        """The virtual control omega_d of (18), from its velocity error: e5 = omega_d - omega (20)."""
        return self.omega + self.e5


def make_simulation(t, states, signals, params, reference, start, loop, settings, solution=None):
    """The Simulation of a run: its times, states and signals (STATE_NAMES and SIGNAL_NAMES
    order, the rows of `states` and `signals`) as read-only float arrays."""
    arrays = {}
    for name, column in zip(STATE_NAMES + SIGNAL_NAMES, list(states) + list(signals)):
        a = np.asarray(column, dtype=float)
        a.flags.writeable = False
        arrays[name] = a
    t = np.asarray(t, dtype=float)
    t.flags.writeable = False
    return Simulation(t=t, params=params, reference=reference, start=start, loop=loop,
                      settings=settings, solution=solution, **arrays)


# --- what both integrators share --------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class _Functions:
    """One run's generated functions (scalar and array) and the arguments its robot gives them."""

    scalar: numeric.LoopFunctions
    array: numeric.LoopFunctions
    arguments: object


def _functions(params, loop):
    scalar = numeric.loop_functions(loop, "math")
    return _Functions(scalar, numeric.loop_functions(loop, "numpy"), scalar.arguments(params))


def _checked(params, reference, t_final, start, loop):
    """The arguments both integrators share, checked (TypeError for a wrong type, ValueError
    naming the first bad value); returns t_final as a float and the start's state, perturbed."""
    robot_parameters("params", params)
    check_reference(reference)
    t_final = positive("t_final", t_final)
    of_type("start", start, Start, "such as Start(pose=(0.0, 0.3, 0.0))")
    of_type("loop", loop, LoopConfig, "such as LoopConfig(law='printed')")
    if start.runs != 1:
        raise ValueError(f"start must hold one run's numbers, got arrays over {start.runs} runs "
                         f"(ddmr.batch.simulate_batch runs many)")
    state = start.state()
    return t_final, [state[name] for name in STATE_NAMES]


#: Where SIGNAL_NAMES come from: the law's outputs, the torques it commands (applied as such in
#: one run) and the reference's velocities, in this order (stage_signals).
_SIGNAL_SOURCES = LAW_OUTPUTS + ("tau_R", "tau_L", "v_r", "omega_r")
_signals_in_order = picker(SIGNAL_NAMES, _SIGNAL_SOURCES)
_PHI_E = SIGNAL_NAMES.index("phi_e")


def stage_signals(stage_out, values):
    """SIGNAL_NAMES from the outputs of a stage function (scalars or arrays) and the reference's
    values (ReferenceValues), phi_e modulo 2 pi."""
    signals = list(_signals_in_order((*stage_out[LAW], *stage_out[TORQUES], values.v_r,
                                      values.omega_r)))
    signals[_PHI_E] = wrap_angle(signals[_PHI_E])
    return signals


def _signals_on_grid(functions, reference, times, states):
    """The signals at many times at once (states: shape (10, len(times))), from the numpy
    backend of the same generated stage function the right-hand side uses."""
    values = _reference_on_grid(reference, times, states)
    out = functions.array.stage(*arguments(states, values), *functions.arguments.stage)
    return np.array(np.broadcast_arrays(*stage_signals(out, values)), dtype=float)


def _reference_on_grid(reference, times, states):
    """reference(t) at every output time as ReferenceValues of arrays, each value checked as in
    the right-hand side (the integrator may never have called the reference at an output time)."""
    values = [reference(ti) for ti in times]
    try:   # the common case at once: every value 4 finite floats
        table = np.array(values)
        good = table.dtype == float and table.shape == (len(times), 4) and np.isfinite(table).all()
    except (TypeError, ValueError):   # values of different lengths, or not numbers
        good = False
    if not good:   # one by one, naming the first bad value and its time (SimulationError)
        table = np.array([reference_at(lambda _: value, ti, s)
                          for ti, s, value in zip(times, np.asarray(states).T, values)])
    return ReferenceValues._make(table.T)


# --- the continuous loop --------------------------------------------------------------------------

def simulate(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, *, start=Start(),
             loop=LoopConfig(), t_eval=None, solver=Solver()):
    """Integrate the closed loop from t = 0 to t_final with solve_ivp.

    Parameters
    ----------
    params : RobotParameters, optional
        The robot and the gains k1..k4 (Table I by default).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r') (ddmr.layout: a sequence, in that order); the
        paper's (ddmr.scenario.paper_reference) by default.
    t_final : float, optional
        The end of the run (s), > 0.
    start : ddmr.scenario.Start, optional
        The robot's pose and velocity and the reference's pose at t = 0 (the paper's, E44, by
        default).  The wheel angles start at 0.
    loop : ddmr.codegen.LoopConfig, optional
        The law, the error pose and the plant's tracked point (the main scenario's by default).
    t_eval : None, "steps" or sequence of float, optional
        The output times, increasing, in [0, t_final]; by default a grid of step OUTPUT_STEP.
        "steps": the integrator's own steps, with no dense output kept, so the run is what a plot
        of the solver's output shows (extremes are not refined, evaluate() interpolates
        linearly: a reading of Sec. V, see ddmr.reproduction).
    solver : Solver, optional
        solve_ivp's method and tolerances, the most evaluations, the state limit.

    Returns
    -------
    Simulation
        The states and signals on the output grid, with solve_ivp's dense output.

    Raises
    ------
    TypeError
        If params, start, loop or solver is not of its type.
    ValueError
        Naming a bad argument (parameters too: ddmr.numeric.LoopFunctions.arguments).
    SimulationError
        Saying when and why, if the run blows up, the reference is not 4 finite numbers at a
        time it is called (an output time included), or it needs more than solver.max_rhs
        evaluations.

    Examples
    --------
    >>> sim = simulate(t_final=0.1)
    >>> round(float(sim.tau_L[0]), 3), round(float(sim.x_e[-1]), 3)
    (6.726, 0.063)
    >>> from ddmr.codegen import LoopConfig
    >>> printed = simulate(t_final=0.1, loop=LoopConfig(law="printed"), solver=Solver(rtol=1e-8))
    >>> round(float(printed.tau_L[0]), 3)
    6.918
    """
    t_final, s0 = _checked(params, reference, t_final, start, loop)
    of_type("solver", solver, Solver, "such as Solver(method='Radau')")
    steps = isinstance(t_eval, str) and t_eval == "steps"
    t_eval = None if steps else output_grid(t_final, t_eval)

    functions = _functions(params, loop)
    gains = max(params.k1, params.k2, params.k3, params.k4)
    rhs = _right_hand_side(functions, reference, solver, t_final, gains)

    def too_large(t, s):
        return solver.state_limit - max(map(abs, s))
    too_large.terminal = True

    check_start(s0, solver.state_limit)   # the event above fires only on crossing the limit
    sol = solve_ivp(rhs, (0.0, t_final), s0, method=solver.method, rtol=solver.rtol,
                    atol=solver.atol, max_step=solver.max_step, dense_output=not steps,
                    events=too_large)
    if sol.status == 1:
        raise SimulationError(describe(sol.t_events[0][0], sol.y_events[0][0],
                                       f"a state exceeded state_limit = {solver.state_limit:g}"))
    if sol.status != 0:
        raise SimulationError(describe(sol.t[-1], sol.y[:, -1],
                                       f"the integrator stopped: {sol.message}"))

    t_eval, states = (sol.t, sol.y) if steps else (t_eval, sol.sol(t_eval))
    signals = _signals_on_grid(functions, reference, t_eval, states)
    settings = dict(kind="steps" if steps else "continuous", t_final=t_final,
                    **dataclasses.asdict(solver), n_rhs=int(sol.nfev))
    return make_simulation(t_eval, states, signals, params, reference, start, loop, settings,
                           None if steps else sol.sol)


def output_grid(t_final, t_eval=None):
    """simulate()'s output times: t_eval checked, or by default a grid from 0 to t_final of
    round(t_final / OUTPUT_STEP) equal steps (one at least).

    Raises
    ------
    ValueError
        If t_eval is not increasing finite times in [0, t_final], or the grid would have more
        than MAX_OUTPUT_POINTS points.

    Examples
    --------
    >>> output_grid(0.0105)[[1, -1]]
    array([0.00105, 0.0105 ])
    """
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


#: Gains (1/s) from which a loop is called stiff for an explicit method: its steps are held at
#: about 1/gain by stability, where Sec. V's reference needs steps of about 0.04 s at the main
#: scenario's tolerances (about 3000 evaluations in 10 s with Table I's gains of 5 and 10).
_STIFF_GAINS = 1e3
#: Fewer evaluations than this say nothing of the run's time scales: solve_ivp's first step is a
#: probe of about 1e-6 s, and each step grows at most tenfold (DOP853: 12 evaluations a step).
_FEW_CALLS = 100


def _too_much_work(t, calls, gains, solver, t_final):
    """Why the right-hand side was called more than `calls` times by time t: what was exceeded,
    how far the run got and what to change.  The steps were held by max_step if the run time per
    evaluation is within 20 of it (DOP853 spends 12 evaluations a step); by large gains (an
    explicit method on a stiff loop needs steps of about 1/gains); by something else, the state
    or the reference, if evaluations are far closer together than the gains' time scale; else
    the run is long for max_rhs."""
    if calls < _FEW_CALLS or t <= 0:   # the first steps are probes (of about 1e-6 s)
        return f"more than max_rhs = {calls} evaluations of the right-hand side at t = {t:.2g} s, " \
               f"in the integrator's first steps (which grow from about 1e-6 s): too few to " \
               f"say what holds the run; raise max_rhs"
    each = t / calls   # run time per evaluation
    why = f"more than max_rhs = {calls} evaluations of the right-hand side, {each:.2g} s of run " \
          f"time each (at that rate the run to t_final = {t_final:g} s needs about " \
          f"{calls * t_final / t:.2g})"
    if 20 * each >= solver.max_step:
        return f"{why}: max_step = {solver.max_step:g} s holds the steps; raise max_step or max_rhs"
    if each * gains < 1e-3:
        return f"{why}, far less than the gains' time scale 1/k = {1 / gains:.2g} s: not the gains " \
               f"but the state or the reference changes this fast"
    if gains >= _STIFF_GAINS and solver.method in ("DOP853", "RK45"):
        return f"{why}: the loop is stiff (its largest gain is {gains:g} 1/s; from " \
               f"{_STIFF_GAINS:g} an explicit method's steps are held by stability): try " \
               f"method='Radau' or smaller gains"
    return f"{why}: the run is long for max_rhs; raise Solver(max_rhs=...) above that, or " \
           f"shorten t_final"


def _right_hand_side(functions, reference, solver, t_final, gains):
    """solve_ivp's f(t, s) from the generated closed loop, with every call checked and counted
    (gains: the largest gain, to say why solver.max_rhs was reached)."""
    field, parameters = functions.scalar.field, functions.arguments.stage + functions.arguments.nu
    isfinite = math.isfinite
    calls, max_rhs = 0, solver.max_rhs

    def rhs(t, s):
        nonlocal calls
        calls += 1
        if calls > max_rhs:
            raise SimulationError(describe(t, s, _too_much_work(t, max_rhs, gains, solver, t_final)))
        # Python floats: arithmetic on numpy scalars (what indexing s gives) is ~3x slower.
        state = s.tolist()
        values = reference_at(reference, t, s)
        try:
            out = field(*arguments(state, values), *parameters)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(describe(t, s, f"the model could not be evaluated ({error})")) from None
        if not all(map(isfinite, out)):
            bad = next(n for n, val in zip(STATE_NAMES, out) if not isfinite(val))
            raise SimulationError(describe(t, s, f"the rate of {bad} is not finite"))
        return out
    return rhs


# --- the sampled loop -------------------------------------------------------------------------------

def simulate_sampled(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, *, start=Start(),
                     loop=LoopConfig(), sampling=Sampling()):
    """A fixed-step, sampled-data reading of Sec. V (erratum E38).

    At each sample t_k = k step the controller measures the state and computes u = (26) and
    tau = (11); tau is held until t_{k+1} (zero-order hold), and the plant and the reference are
    integrated over the sample with classical RK4 substeps of at most sampling.plant_step.

    Parameters
    ----------
    params, reference, t_final, start, loop : optional
        As simulate().
    sampling : Sampling, optional
        The sample step, how (26)'s derivatives are taken, the plant's substep, the state limit
        (by default 1 ms, backward differences).

    Returns
    -------
    Simulation
        On the sample times; the signals are the ones the controller used.

    Raises
    ------
    TypeError
        If params, start, loop or sampling is not of its type.
    ValueError
        Naming a bad argument.
    SimulationError
        Saying when and why, if the run blows up or the reference is not 4 finite numbers.

    Examples
    --------
    At the first sample the backward difference has no previous sample, so the torque differs
    from the law's:

    >>> sampled = simulate_sampled(t_final=0.1, sampling=Sampling(step=0.01))
    >>> exact = simulate_sampled(t_final=0.1, sampling=Sampling(step=0.01, derivative="exact"))
    >>> sampled.t.size
    11
    >>> round(float(sampled.tau_L[0]), 3), round(float(exact.tau_L[0]), 3)
    (5.597, 6.726)
    """
    t_final, s0 = _checked(params, reference, t_final, start, loop)
    of_type("sampling", sampling, Sampling, "such as Sampling(step=1e-2)")
    step = sampling.step
    grid_size("step", t_final, step, MAX_OUTPUT_POINTS)
    n = int(round(t_final / step))
    if n < 1 or not math.isclose(n * step, t_final, rel_tol=1e-9):
        raise ValueError(f"step must divide t_final = {t_final!r}, got {step!r}")
    substeps = max(1, math.ceil(step / sampling.plant_step - 1e-9))
    if n * substeps > MAX_PLANT_STEPS:
        raise ValueError(f"t_final = {t_final:g} s at a step of {step:g} s in substeps of at most "
                         f"plant_step = {sampling.plant_step:g} s makes {n * substeps:.3g} RK4 steps "
                         f"of the plant, more than MAX_PLANT_STEPS = {MAX_PLANT_STEPS}; shorten "
                         f"t_final or raise plant_step")
    functions = _functions(params, loop)
    hold = _held_torque_step(functions, reference, step / substeps, substeps)
    controller = _sampled_controller(functions, params, sampling.derivative, step)
    tau = positions(("tau_R", "tau_L"), SIGNAL_NAMES)

    s = np.array(s0)
    check_start(s, sampling.state_limit)
    times, states, signals = [], [], []
    for k in range(n + 1):
        t = k * step
        if not np.all(np.isfinite(s)) or np.max(np.abs(s)) > sampling.state_limit:
            raise SimulationError(describe(t, s, f"a state is not finite or exceeds state_limit = "
                                                  f"{sampling.state_limit:g}"))
        sample = controller(t, s, reference_at(reference, t, s))
        times.append(t)
        states.append(s.copy())
        signals.append(sample)
        if k < n:
            s = hold(t, s, *(sample[i] for i in tau))
    settings = dict(kind="sampled", t_final=t_final, **dataclasses.asdict(sampling),
                    substeps=substeps)
    return make_simulation(times, np.array(states).T, np.array(signals, dtype=float).T, params,
                           reference, start, loop, settings)


def _sampled_controller(functions, params, derivative, step):
    """signals(t, s, values): what the controller computes at one sample (SIGNAL_NAMES), with the
    law (27), or (26) with q_e' by a backward difference (kept between calls)."""
    gains = tuple(getattr(params, name) for name in ("k1", "k2", "k3", "k4"))
    tau_args = functions.arguments.torque
    pose = [STAGE[name] for name in ("x_e", "y_e", "phi_e")]
    previous = None

    def signals(t, s, values):
        nonlocal previous
        s = s.tolist()   # Python floats: the same arithmetic as on numpy scalars, and faster
        out = functions.scalar.stage(*arguments(s, values), *functions.arguments.stage)
        if derivative == "backward":
            x_e, y_e, phi_e = (out[i] for i in pose)
            # q_e' by a backward difference, the heading's modulo 2 pi (a wrap is not a turn)
            rate = (0.0, 0.0, 0.0) if previous is None else \
                ((x_e - previous[0]) / step, (y_e - previous[1]) / step,
                 float(wrap_angle(phi_e - previous[2])) / step)
            velocity = (s[INDEX["v"]], s[INDEX["omega"]])
            u = functions.scalar.fd_law(x_e, y_e, phi_e, *rate, *velocity, *values, *gains)
            out = list(out)   # (26)'s law and its torques in place of (27)'s
            out[STAGE["u1"]], out[STAGE["u2"]] = u
            out[TORQUES] = functions.scalar.torques(*u, *velocity, *tau_args)
            previous = (x_e, y_e, phi_e)
        return tuple(float(value) for value in stage_signals(out, values))
    return signals


def _held_torque_step(functions, reference, h, substeps):
    """advance(t, s, tau_R, tau_L): the plant and the reference over one sample, torques held,
    by `substeps` classical RK4 steps of h (tableaus.step)."""
    rates, ref_rates, nu_dot = (functions.scalar.rates, functions.scalar.reference_rates,
                                functions.scalar.nu_dot)
    plant, nu_args = functions.arguments.plant, functions.arguments.nu
    tableau = tableaus.rk4()
    in_state_order = picker(STATE_NAMES, KINEMATIC + VELOCITY + REFERENCE_POSE)
    velocity = picker(VELOCITY)
    heading, heading_r = INDEX["phi"], INDEX["phi_r"]
    work = (np.empty((len(tableau[1]), len(STATE_NAMES))),)   # the stages, reused every step

    def advance(t, s, tau_R, tau_L):
        def f(t, blocks, rates_out):   # tableaus.step's blocks: the one state array here
            (now,), (rate,) = blocks, rates_out
            values = reference_at(reference, t, now)
            # Python floats: the same arithmetic as on numpy scalars, three times faster
            state = now.tolist()
            nu = velocity(state)   # (v, omega), as the generated functions take them
            rate[:] = in_state_order((*rates(state[heading], *nu, *plant),
                                      *nu_dot(*nu, tau_R, tau_L, *nu_args),
                                      *ref_rates(state[heading_r], values.v_r, values.omega_r)))

        try:
            with np.errstate(over="ignore", invalid="ignore"):  # checked at the next sample
                for j in range(substeps):
                    (s,) = tableaus.step(f, t + j * h, (s,), h, tableau, work)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(describe(t, s, f"the model could not be evaluated ({error})")) from None
        return s
    return advance


# --- between the grid points ------------------------------------------------------------------------

#: The generated functions and arguments of each run evaluate() was given, computed once per run
#: (a run's params and loop never change; settle_time's root finding calls evaluate thousands
#: of times, and the arguments, checked coefficients, took half of each call).
_RUN_FUNCTIONS = weakref.WeakKeyDictionary()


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
        Times inside the run, sim.span: [0, t_final] with a dense output (also before and after
        the grid sim.t records), [sim.t[0], sim.t[-1]] without.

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
    first, last = sim.span
    if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any(times < first) \
            or np.any(times > last):
        raise ValueError(f"times must be finite and inside the run, [{first:g}, {last:g}] s, "
                         f"got {times!r}")
    if sim.solution is None:
        out = {n: np.interp(times, sim.t, getattr(sim, n)) for n in STATE_NAMES + SIGNAL_NAMES}
        out["phi_e"] = wrap_angle(np.interp(times, sim.t, np.unwrap(sim.phi_e)))
        return out
    functions = _RUN_FUNCTIONS.get(sim)
    if functions is None:
        functions = _RUN_FUNCTIONS[sim] = _functions(sim.params, sim.loop)
    states = sim.solution(times)
    signals = _signals_on_grid(functions, sim.reference, times, states)
    return {**dict(zip(STATE_NAMES, states)), **dict(zip(SIGNAL_NAMES, signals))}
