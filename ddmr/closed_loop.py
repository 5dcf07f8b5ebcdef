"""One closed-loop run: its record (Simulation), its error (SimulationError), and what the
integrators of ddmr.simulation share: the input and reference checks and the signals computed
from the generated stage function (ddmr.numeric)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import numeric
from .checks import check_reference, choice, finite_vector, positive, real
from .control import VARIANTS, wrap_angle
from .kinematics import POINTS
from .parameters import RobotParameters

__all__ = ["STATE_NAMES", "SIGNAL_NAMES", "SimulationError", "Simulation", "check_run",
           "describe", "reference_at", "checked_reference", "stage_signals", "signals_on_grid",
           "make_simulation", "check_start"]

#: The integrated state, in this order: the tracked point's pose, nu, wheel angles, reference pose.
STATE_NAMES = ("x", "y", "phi", "v", "omega", "theta_R", "theta_L", "x_r", "y_r", "phi_r")


#: Signals along the run, computed with the functions the right-hand side uses.
SIGNAL_NAMES = ("u1", "u2", "tau_R", "tau_L", "x_e", "y_e", "phi_e", "e4", "e5", "v_r", "omega_r")


class SimulationError(RuntimeError):
    """A run that blew up (a state non-finite or absurdly large) or that the integrator gave up.

    Its message says when the run stopped, why, and its largest state then.

    Examples
    --------
    >>> from ddmr import simulate
    >>> def failing(t):
    ...     v_r = 0.5 if t < 0.05 else math.nan
    ...     return (v_r, 0.0, 0.0, 0.0)
    >>> simulate(reference=failing, t_final=0.1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
        ...
    ddmr.closed_loop.SimulationError: run stopped at t = ... s: the reference returned (nan...
    """


def check_run(params, reference, t_final, pose0, velocity0, reference_pose0, plant_point, law,
                  error_pose):
    """The arguments both integrators share, checked (ValueError naming the first bad one);
    returns pose0, velocity0 and reference_pose0 as tuples of floats."""
    if not isinstance(params, RobotParameters):
        raise ValueError(f"params must be a RobotParameters, got {params!r}")
    check_reference(reference)
    positive("t_final", t_final)
    choice("plant_point", plant_point, POINTS)
    choice("law", law, VARIANTS)
    choice("error_pose", error_pose, VARIANTS)
    return (finite_vector("pose0", pose0, 3), finite_vector("velocity0", velocity0, 2),
            finite_vector("reference_pose0", reference_pose0, 3))


def describe(t, s, what):
    """Why a run stopped at time t in state s (STATE_NAMES order), naming its largest state."""
    name, value = max(zip(STATE_NAMES, s), key=lambda p: abs(p[1]) if math.isfinite(p[1]) else math.inf)
    return f"run stopped at t = {t:.6g} s: {what} (largest state {name} = {value:.6g})"


def reference_at(reference, t, s):
    """reference(t) checked on every call: 4 finite numbers, else SimulationError naming t."""
    return checked_reference(reference(t), t, s)


def checked_reference(value, t, s):
    """value, reference(t) in state s, if it is 4 finite numbers, else SimulationError naming t."""
    try:
        count = len(value)
    except TypeError:
        count = None
    if count != 4:
        got = f"{count} values" if count is not None else repr(value)
        raise SimulationError(describe(t, s, f"the reference returned {got} "
                                              f"({value!r}) instead of 4 (v_r, omega_r, v_r', omega_r')"))
    try:
        finite = all(map(math.isfinite, value))
    except TypeError:   # not numbers
        finite = False
    if not finite:
        raise SimulationError(describe(t, s, f"the reference returned {tuple(value)!r}, not 4 finite "
                                              f"numbers (v_r, omega_r, v_r', omega_r')"))
    return value


@dataclasses.dataclass(frozen=True, eq=False)
class Simulation:
    """One closed-loop run: states and signals on the output grid ``t``.

    Made by ddmr.simulation's simulate() and simulate_sampled().  Every array has the shape of
    ``t`` and is read-only.  The states are integrated (STATE_NAMES); the signals are computed
    with the functions of the right-hand side (SIGNAL_NAMES).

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
    settings : dict
        How the run was made (its kind, the options and the solver's settings).
    solution : object or None
        solve_ivp's dense output, used by evaluate() between grid points (None for a sampled run
        or one kept at the solver's steps).

    Examples
    --------
    >>> from ddmr import simulate
    >>> sim = simulate(t_final=0.1)
    >>> sim.t.size, round(float(sim.tau_L[0]), 3), sim.settings["kind"]
    (101, 6.726, 'continuous')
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
    params: RobotParameters
    reference: object
    settings: dict
    solution: object = None

    def state(self):
        """The states as an array of shape (len(t), 10), columns in STATE_NAMES order."""
        return np.column_stack([getattr(self, n) for n in STATE_NAMES])

    def samples_until(self, t_end, name="t_end"):
        """How many of the run's times are at most t_end (s), to a relative 1e-12 (so that a time
        of the grid, as a sum of steps, counts as reached).  ValueError, naming the argument as
        `name`, if t_end is not a real number or keeps fewer than two times."""
        t_end = real(name, t_end)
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


def stage_signals(stage_out, v_r, om_r):
    """SIGNAL_NAMES from the outputs of a stage function (scalars or arrays)."""
    u1, u2, x_e, y_e, phi_e, e4, e5 = stage_out[numeric.LAW]
    tau_R, tau_L = stage_out[numeric.TORQUES]
    return (u1, u2, tau_R, tau_L, x_e, y_e, wrap_angle(phi_e), e4, e5, v_r, om_r)


def signals_on_grid(loop, reference, times, states):
    """The signals at many times at once (states: shape (10, len(times))), from the numpy
    backend of the same generated stage function the right-hand side uses."""
    x, y, ph, vv, om, _, _, xr, yr, phr = states
    ref = _reference_on_grid(reference, times, states)
    out = loop.array.stage(x, y, ph, vv, om, xr, yr, phr, *ref, *loop.arguments.stage)
    return np.array(np.broadcast_arrays(*stage_signals(out, ref[0], ref[1])), dtype=float)


def _reference_on_grid(reference, times, states):
    """reference(t) at every output time, shape (4, len(times)), each value checked as in the
    right-hand side (the integrator may never have called the reference at an output time)."""
    values = [reference(ti) for ti in times]
    try:
        ref = np.array(values, dtype=float)
        good = ref.shape == (len(times), 4) and bool(np.isfinite(ref).all())
    except (TypeError, ValueError):   # values of different lengths, or not numbers
        good = False
    if not good:   # find the first bad one: SimulationError naming its time
        for ti, s, value in zip(times, np.asarray(states).T, values):
            checked_reference(value, ti, s)
    return ref.T


def make_simulation(t, states, signals, params, reference, settings, solution=None):
    """The Simulation of a run: its times, states and signals (STATE_NAMES and SIGNAL_NAMES order)
    as read-only float arrays."""
    arrays = {}
    for name, column in zip(STATE_NAMES + SIGNAL_NAMES, list(states) + list(signals)):
        a = np.asarray(column, dtype=float)
        a.flags.writeable = False
        arrays[name] = a
    t = np.asarray(t, dtype=float)
    t.flags.writeable = False
    return Simulation(t=t, params=params, reference=reference, settings=settings, solution=solution,
                      **arrays)


def check_start(s0, state_limit):
    """Refuse an initial state (STATE_NAMES order) beyond state_limit, naming its largest entry."""
    if max(map(abs, s0)) > state_limit:
        name, value = max(zip(STATE_NAMES, s0), key=lambda p: abs(p[1]))
        raise ValueError(f"the initial state exceeds state_limit = {state_limit:g}: {name} = {value:g} "
                         f"(raise state_limit, or start nearer the origin)")

