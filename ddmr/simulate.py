"""The closed-loop simulation of Section V, its key numbers, and the paper's quoted numbers.

One simulation core, fed only by what ddmr derives:

  plant       the reduced dynamics nu' = f(nu, tau) of ddmr.dynamics (the paper's (10)) and the
              kinematics q' = S(q) nu of ddmr.kinematics (wheel angles included), for the
              tracked point "C" (x' = v cos phi, y' = v sin phi: what the error model (15)
              assumes) or the paper's point "A" (its (6));
  torques     the torque law (11) of ddmr.dynamics, tau = B_bar^-1 (M_bar u + V_bar nu);
  controller  the error pose (14), the velocity errors (20) and the acceleration law (27) of
              ddmr.control, "corrected" or "printed";
  reference   x_r' = v_r cos phi_r, y_r' = v_r sin phi_r, phi_r' = omega_r (Sec. IV.A), the
              unicycle kinematics of ddmr.kinematics driven by a `reference` callable.

simulate()          integrates this with scipy's solve_ivp (DOP853, rtol 1e-10, atol 1e-12)
simulate_sampled()  the same loop with the law evaluated at a fixed sample step, torques held,
                    and optionally the derivatives of (26) taken by backward differences (E38)
key_numbers()       the numbers of issue 5 (torques at 0 and 0.1 s, u(0), largest errors,
                    settling time, final errors), with the paper's value where it quotes one
PAPER_QUOTES        every number Sec. V quotes, typed once (the thing under test)
READINGS            the readings of Sec. V that the text leaves open; run_reading() runs one
comparison_rows()   the paper-versus-reproduction table, with the verdict rule applied in code
"""
from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import warnings

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

from . import control as ctl
from . import dynamics as dyn
from . import kinematics as kin
from .paper import PAPER_QUOTES
from .parameters import TABLE_I, RobotParameters
from .scenario import POSE0, REFERENCE_POSE0, T_FINAL, VELOCITY0, paper_reference
from .symbols import omega, phi, substitutions, tau_L, tau_R, v, x, y

#: The integrated state, in this order: the tracked point's pose, nu, wheel angles, reference pose.
STATE_NAMES = ("x", "y", "phi", "v", "omega", "theta_R", "theta_L", "x_r", "y_r", "phi_r")
#: Signals along the run, computed with the functions the right-hand side uses.
SIGNAL_NAMES = ("u1", "u2", "tau_R", "tau_L", "x_e", "y_e", "phi_e", "e4", "e5", "v_r", "omega_r")

PLANT_POINTS = ("C", "A")
VARIANTS = ("corrected", "printed")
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
#: too late).  key_numbers() warns about any run looser than RTOL, ATOL.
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
#: The settling criterion of key_numbers (issue 5): position error below 2 cm, heading error
#: below 0.02 rad, for the rest of the run.
SETTLE_POSITION = 0.02
SETTLE_HEADING = 0.02
#: The window (s) in which key_numbers looks for the right torque's early peak (Sec. V, Fig. 8).
PEAK_WINDOW = 0.5


class SimulationError(RuntimeError):
    """A run that blew up (a state non-finite or absurdly large) or that the integrator gave up."""


def wrap_angle(angle):
    """angle mapped into [-pi, pi): the heading error phi_r - phi modulo 2 pi.

    The law (27), the Lyapunov functions (16), (24) and the velocity errors (20) depend on phi_e
    only through sin and cos, so the signal phi_e, every metric of it and every figure use this
    wrapped value; a robot that starts a whole turn off the reference is not 6.28 rad off it.
    """
    return np.mod(np.asarray(angle, dtype=float) + math.pi, 2 * math.pi) - math.pi


# --- validation ------------------------------------------------------------------------------

def _finite_vector(name, value, size):
    try:
        items = tuple(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {size} finite numbers, got {value!r}") from None
    if len(items) != size or not all(isinstance(i, numbers.Real) and not isinstance(i, bool)
                                     and math.isfinite(i) for i in items):
        raise ValueError(f"{name} must be a sequence of {size} finite numbers, got {value!r}")
    return tuple(float(i) for i in items)


def _positive(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) \
            or not value > 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _choice(name, value, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")


def _in_range(name, value, bounds):
    value = _positive(name, value)
    low, high = bounds
    if not low <= value <= high:
        raise ValueError(f"{name} must lie in [{low:.3g}, {high:.3g}] (what the method supports), "
                         f"got {value!r}")
    return value


def _grid_size(name, t_final, step):
    points = t_final / step + 1
    if points > MAX_OUTPUT_POINTS:
        raise ValueError(f"t_final = {t_final:g} s at a step of {step:g} s makes {points:.3g} points, "
                         f"more than MAX_OUTPUT_POINTS = {MAX_OUTPUT_POINTS}; shorten t_final or "
                         f"coarsen {name}")


def _reference_at(reference, t, s):
    """reference(t) checked on every call: 4 finite numbers, else SimulationError naming t."""
    value = reference(t)
    try:
        count = len(value)
    except TypeError:
        count = None
    if count != 4:
        got = f"{count} values" if count is not None else repr(value)
        raise SimulationError(_describe(t, s, f"the reference returned {got} "
                                              f"({value!r}) instead of 4 (v_r, omega_r, v_r', omega_r')"))
    if not all(map(math.isfinite, value)):
        raise SimulationError(_describe(t, s, f"the reference returned {tuple(value)!r}"))
    return value


def check_reference(reference, t=0.0):
    """Validate a reference: callable, returning 4 finite numbers at t.  Returns them."""
    if not callable(reference):
        raise ValueError(f"reference must be callable t -> (v_r, omega_r, v_r', omega_r'), "
                         f"got {reference!r}")
    value = reference(t)
    try:
        return _finite_vector("reference", value, 4)
    except ValueError:
        raise ValueError(f"reference must return 4 finite numbers (v_r, omega_r, v_r', omega_r'), "
                         f"got {value!r} at t = {t}") from None


def _check_common(params, reference, t_final, pose0, velocity0, reference_pose0, plant_point, law,
                  error_pose):
    if not isinstance(params, RobotParameters):
        raise ValueError(f"params must be a RobotParameters, got {params!r}")
    check_reference(reference)
    _positive("t_final", t_final)
    _choice("plant_point", plant_point, PLANT_POINTS)
    _choice("law", law, VARIANTS)
    _choice("error_pose", error_pose, VARIANTS)
    return (_finite_vector("pose0", pose0, 3), _finite_vector("velocity0", velocity0, 2),
            _finite_vector("reference_pose0", reference_pose0, 3))


# --- the closed loop, generated from ddmr's symbolic model and law -----------------------------

_PHI, _V, _OMEGA = sp.symbols("phi v omega")
#: Plain symbols for a measured error-pose rate, the inputs of the finite-difference law.
XE_DOT, YE_DOT, PHIE_DOT = sp.symbols("xdot_e ydot_e phidot_e")


@dataclasses.dataclass(frozen=True)
class ClosedLoop:
    """The numeric functions one run uses (all lambdified from ddmr's symbolic objects).

    rates(phi, v, omega) -> (x', y', phi', theta_R', theta_L')   q' = S(q) nu of the plant point
    reference_rates(phi_r, v_r, omega_r) -> (x_r', y_r', phi_r', ...)  the reference unicycle
    law(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r', omega_r')
        -> (u1, u2, x_e, y_e, phi_e, e4, e5)                      ddmr.control.control_law
    torques(v, omega, u1, u2) -> (tau_R, tau_L)                 the torque law (11)
    nu_dot(v, omega, tau_R, tau_L) -> (v', omega')              the reduced dynamics (10)
    law_array, torques_array: law and torques from the numpy backends (the same expressions),
    which compute the signals on a whole output grid in one call
    """

    rates: object
    reference_rates: object
    law: object
    torques: object
    nu_dot: object
    law_array: object
    torques_array: object


@functools.lru_cache(maxsize=None)
def _rates(params, point):
    """q' = S(q) nu (5 rates) for `point`, from ddmr.kinematics.velocity_map."""
    rates = (sp.Matrix(kin.velocity_map(point)) * sp.Matrix(kin.nu_vector()))
    rates = rates.xreplace({phi: _PHI, v: _V, omega: _OMEGA}).xreplace(substitutions(params))
    return sp.lambdify((_PHI, _V, _OMEGA), tuple(rates), modules="math", cse=True)


@functools.lru_cache(maxsize=None)
def vector_field(params=TABLE_I, plant_point="C", law="corrected", error_pose="corrected"):
    """The closed loop's right-hand side as one generated function (what simulate() integrates).

    f(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r', omega_r') -> the 10 rates in
    STATE_NAMES order: the law (14), (27) of ddmr.control put into the torque law (11), that
    into the reduced dynamics (10) of ddmr.dynamics, with q' = S(q) nu of ddmr.kinematics for
    the plant point and the reference unicycle, composed symbolically and lambdified once
    (math backend, cse=True).  One call per evaluation instead of five: the same expressions
    as ClosedLoop's functions, less per-call overhead.
    """
    _choice("plant_point", plant_point, PLANT_POINTS)
    _choice("law", law, VARIANTS)
    _choice("error_pose", error_pose, VARIANTS)
    values = substitutions(params)
    plain = sp.symbols(ctl.CONTROL_LAW_ARGS)
    to_plain = dict(zip((x, y, phi, v, omega, ctl.x_r, ctl.y_r, ctl.phi_r, ctl.v_r, ctl.omega_r),
                        plain[:10]))
    to_plain.update({ctl.v_r_dot: plain[10], ctl.omega_r_dot: plain[11]})
    pose = dict(zip((ctl.x_e, ctl.y_e, ctl.phi_e), ctl.error_pose(error_pose)))
    u1, u2 = (sp.sympify(u).xreplace(pose) for u in ctl.acceleration_law(law))
    tau = dyn.torque_law().xreplace({dyn.u1: u1, dyn.u2: u2})
    nu_dot = dyn.reduced_model().nu_dot.xreplace({tau_R: tau[0], tau_L: tau[1]})
    nu = sp.Matrix(kin.nu_vector())
    rates = sp.Matrix(kin.velocity_map(plant_point)) * nu
    reference = (sp.Matrix(kin.velocity_map("C")) * nu)[:3, :].xreplace(
        {phi: ctl.phi_r, v: ctl.v_r, omega: ctl.omega_r})
    out = [*rates[:3], *nu_dot, *rates[3:], *reference]
    out = [sp.sympify(e).xreplace(values).xreplace(to_plain) for e in out]
    return sp.lambdify(plain, tuple(out), modules="math", cse=True)


@functools.lru_cache(maxsize=None)
def closed_loop(params=TABLE_I, plant_point="C", law="corrected", error_pose="corrected"):
    """The ClosedLoop of one configuration (cached: the symbolic builds happen once)."""
    _choice("plant_point", plant_point, PLANT_POINTS)
    model = dyn.numeric_model(params)
    return ClosedLoop(rates=_rates(params, plant_point), reference_rates=_rates(params, "C"),
                      law=ctl.control_law(params, variant=law, error_variant=error_pose),
                      torques=model.torques, nu_dot=model.nu_dot,
                      law_array=ctl.control_law(params, variant=law, error_variant=error_pose,
                                                backend="numpy"),
                      torques_array=dyn.numeric_model(params, backend="numpy").torques)


def _measured_derivative(expr):
    """d/dt of expr(x_e, y_e, phi_e, v_r, omega_r) with q_e' given as the symbols XE_DOT, ... ."""
    return (expr.diff(ctl.x_e) * XE_DOT + expr.diff(ctl.y_e) * YE_DOT + expr.diff(ctl.phi_e) * PHIE_DOT
            + expr.diff(ctl.v_r) * ctl.v_r_dot + expr.diff(ctl.omega_r) * ctl.omega_r_dot)


@functools.lru_cache(maxsize=None)
def finite_difference_law(variant="corrected"):
    """(u1, u2) of (26) with the error-pose rates q_e' left as inputs XE_DOT, YE_DOT, PHIE_DOT.

    The law (26) is u = [x_e, sin phi_e] + nu_d' + [k3 e4, k4 e5]; in ddmr.control's
    acceleration_law the derivative nu_d' of the virtual control (18) is taken along the
    error dynamics (15), which gives (27).  Here that term is swapped for nu_d' written with
    measured rates of the error pose, which is what Sec. V's finite difference estimates
    (erratum E38).  Putting q_e' = (15) back gives (27) exactly (checked in the tests).
    Symbols: ddmr.control's x_e, y_e, phi_e, v, omega, v_r, omega_r, v_r_dot, omega_r_dot,
    k1..k4, and XE_DOT, YE_DOT, PHIE_DOT.
    """
    _choice("variant", variant, VARIANTS)
    law = ctl.acceleration_law(variant)
    return tuple(sp.expand(u - ctl.time_derivative(nd) + _measured_derivative(nd))
                 for u, nd in zip(law, ctl.virtual_control()))


_FD_ARGS = sp.symbols("x_e y_e phi_e xdot_e ydot_e phidot_e v omega v_r omega_r v_r_dot omega_r_dot")


@functools.lru_cache(maxsize=None)
def _numeric_finite_difference_law(params, variant):
    """Scalar f(x_e, y_e, phi_e, x_e', y_e', phi_e', v, omega, v_r, omega_r, v_r', omega_r') -> (u1, u2)."""
    source = (ctl.x_e, ctl.y_e, ctl.phi_e, XE_DOT, YE_DOT, PHIE_DOT, v, omega, ctl.v_r, ctl.omega_r,
              ctl.v_r_dot, ctl.omega_r_dot)
    plain = dict(zip(source, _FD_ARGS))
    exprs = [u.xreplace(substitutions(params)).xreplace(plain) for u in finite_difference_law(variant)]
    return sp.lambdify(_FD_ARGS, exprs, modules="math", cse=True)


# --- results ---------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True, eq=False)
class Simulation:
    """One closed-loop run: states and signals on the output grid t (arrays, read-only).

    States (integrated): x, y (the tracked point: C or A), phi, v, omega, theta_R, theta_L,
    x_r, y_r, phi_r.  Signals (computed with the functions of the right-hand side): u1, u2 (27),
    tau_R, tau_L (11), x_e, y_e, phi_e (14), e4, e5 (20), v_r, omega_r.
    `settings` records how the run was made; `solution` is solve_ivp's dense output (None for
    a sampled run), used by evaluate() between grid points.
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

    @property
    def v_d(self):
        """The virtual control v_d of (18), from its velocity error: e4 = v_d - v (20)."""
        return self.v + self.e4

    @property
    def omega_d(self):
        """The virtual control omega_d of (18), from its velocity error: e5 = omega_d - omega (20)."""
        return self.omega + self.e5


def _signals(loop, reference, t, s):
    """The signals at time t and state s (a sequence in STATE_NAMES order)."""
    x, y, ph, vv, om, _, _, xr, yr, phr = s
    v_r, om_r, v_r_dot, om_r_dot = reference(t)
    u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law(x, y, ph, vv, om, xr, yr, phr, v_r, om_r, v_r_dot, om_r_dot)
    tau_R, tau_L = loop.torques(vv, om, u1, u2)
    return (u1, u2, tau_R, tau_L, x_e, y_e, float(wrap_angle(phi_e)), e4, e5, v_r, om_r)


def _signals_on_grid(loop, reference, times, states):
    """The signals at many times at once (states: shape (10, len(times))), numpy backends:
    the same expressions as _signals, one call for the whole grid instead of one per time."""
    x, y, ph, vv, om, _, _, xr, yr, phr = states
    ref = np.array([tuple(reference(ti)) for ti in times], dtype=float).reshape(len(times), 4).T
    v_r, om_r, v_r_dot, om_r_dot = ref
    u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law_array(x, y, ph, vv, om, xr, yr, phr, v_r, om_r,
                                                     v_r_dot, om_r_dot)
    tau_R, tau_L = loop.torques_array(vv, om, u1, u2)
    phi_e = wrap_angle(phi_e)
    return np.array(np.broadcast_arrays(u1, u2, tau_R, tau_L, x_e, y_e, phi_e, e4, e5, v_r, om_r),
                    dtype=float)


def _make(t, states, signals, params, reference, settings, solution=None):
    arrays = {}
    for name, column in zip(STATE_NAMES + SIGNAL_NAMES, list(states) + list(signals)):
        a = np.asarray(column, dtype=float)
        a.flags.writeable = False
        arrays[name] = a
    t = np.asarray(t, dtype=float)
    t.flags.writeable = False
    return Simulation(t=t, params=params, reference=reference, settings=settings, solution=solution,
                      **arrays)


def _describe(t, s, what):
    name, value = max(zip(STATE_NAMES, s), key=lambda p: abs(p[1]) if math.isfinite(p[1]) else math.inf)
    return f"run stopped at t = {t:.6g} s: {what} (largest state {name} = {value:.6g})"


def simulate(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, pose0=POSE0,
             velocity0=VELOCITY0, reference_pose0=REFERENCE_POSE0, plant_point="C",
             law="corrected", error_pose="corrected", rtol=RTOL, atol=ATOL, max_step=math.inf,
             t_eval=None, state_limit=STATE_LIMIT, method=METHOD):
    """Integrate the closed loop from t = 0 to t_final; return a Simulation.

    params           RobotParameters (Table I by default): the robot and the gains k1..k4
    reference        callable t -> (v_r, omega_r, v_r', omega_r'); the paper's by default
    pose0            (x, y, phi) of the tracked point at t = 0; velocity0 (v, omega) at t = 0
    reference_pose0  (x_r, y_r, phi_r) at t = 0
    plant_point      "C": the tracked point moves as x' = v cos phi, y' = v sin phi (what (15)
                     assumes; the main scenario); "A": the paper's (6)
    law              "corrected" or "printed" (27) (erratum E33); error_pose: "corrected" or
                     "printed" (14) (erratum E22)
    rtol, atol, max_step  solve_ivp's
    t_eval           output times (increasing, in [0, t_final]); default a grid of step OUTPUT_STEP;
                     "steps": the integrator's own steps, with no dense output kept, so the run
                     is what a plot of the solver's output shows (extremes are not refined,
                     evaluate() interpolates linearly: a reading of Sec. V, see ddmr.reproduction)
    state_limit      a state beyond this magnitude stops the run with SimulationError
    method           one of METHODS (solve_ivp's name); DOP853 by default (see METHOD)

    Wheel angles start at 0.  Bad input raises ValueError naming the argument; a run that blows
    up raises SimulationError saying when and which state.
    """
    pose0, velocity0, reference_pose0 = _check_common(params, reference, t_final, pose0, velocity0,
                                                      reference_pose0, plant_point, law, error_pose)
    rtol, atol = _in_range("rtol", rtol, RTOL_RANGE), _in_range("atol", atol, ATOL_RANGE)
    if isinstance(max_step, bool) or not isinstance(max_step, numbers.Real) or not max_step > 0:
        raise ValueError(f"max_step must be a number > 0, got {max_step!r}")
    state_limit = _positive("state_limit", state_limit)
    _choice("method", method, METHODS)
    t_final = float(t_final)
    steps = isinstance(t_eval, str) and t_eval == "steps"
    t_eval = None if steps else _output_grid(t_final, t_eval)

    loop = closed_loop(params, plant_point, law, error_pose)
    rhs = _right_hand_side(vector_field(params, plant_point, law, error_pose), reference)

    def too_large(t, s):
        return state_limit - max(map(abs, s))
    too_large.terminal = True

    s0 = (*pose0, *velocity0, 0.0, 0.0, *reference_pose0)
    sol = solve_ivp(rhs, (0.0, t_final), s0, method=method, rtol=rtol, atol=atol, max_step=max_step,
                    dense_output=not steps, events=too_large)
    if sol.status == 1:
        t_end, s_end = sol.t_events[0][0], sol.y_events[0][0]
        raise SimulationError(_describe(t_end, s_end, f"a state exceeded state_limit = {state_limit:g}"))
    if sol.status != 0:
        raise SimulationError(_describe(sol.t[-1], sol.y[:, -1], f"the integrator stopped: {sol.message}"))

    if steps:
        t_eval, states = sol.t, sol.y
    else:
        states = sol.sol(t_eval)
    signals = _signals_on_grid(loop, reference, t_eval, states)
    settings = dict(kind="steps" if steps else "continuous", plant_point=plant_point, law=law,
                    error_pose=error_pose, pose0=pose0, velocity0=velocity0,
                    reference_pose0=reference_pose0, t_final=t_final, method=method, rtol=rtol,
                    atol=atol, max_step=float(max_step), n_rhs=int(sol.nfev))
    return _make(t_eval, states, signals, params, reference, settings, None if steps else sol.sol)


def _output_grid(t_final, t_eval):
    """The output times: t_eval checked, or a grid of step at most OUTPUT_STEP ending at t_final."""
    if t_eval is None:
        _grid_size("the output step", t_final, OUTPUT_STEP)
        return np.linspace(0.0, t_final, max(1, round(t_final / OUTPUT_STEP)) + 1)
    if isinstance(t_eval, str):
        raise ValueError(f"t_eval must be None, 'steps' or increasing times, got {t_eval!r}")
    t_eval = np.asarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size < 2 or not np.all(np.isfinite(t_eval)) \
            or np.any(np.diff(t_eval) <= 0) or t_eval[0] < 0 or t_eval[-1] > t_final:
        raise ValueError(f"t_eval must be increasing finite times in [0, t_final], got {t_eval!r}")
    if t_eval.size > MAX_OUTPUT_POINTS:
        raise ValueError(f"t_eval has {t_eval.size} points, more than MAX_OUTPUT_POINTS = {MAX_OUTPUT_POINTS}")
    return t_eval


def _right_hand_side(field, reference, max_rhs=MAX_RHS):
    """solve_ivp's f(t, s) from the generated vector field, with every call checked and counted."""
    isfinite = math.isfinite
    calls = 0

    def rhs(t, s):
        nonlocal calls
        calls += 1
        if calls > max_rhs:
            raise SimulationError(_describe(t, s, f"more than MAX_RHS = {max_rhs} evaluations of the "
                                                  f"right-hand side; the loop is probably stiff (gains "
                                                  f"far above Table I's?): try method='Radau' or "
                                                  f"smaller gains"))
        # Python floats: arithmetic on numpy scalars (what unpacking s gives) is ~3x slower.
        x, y, ph, vv, om, _, _, xr, yr, phr = s.tolist()
        ref = _reference_at(reference, t, s)
        try:
            out = field(x, y, ph, vv, om, xr, yr, phr, *ref)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(_describe(t, s, f"the model could not be evaluated ({error})")) from None
        if not all(map(isfinite, out)):
            bad = next(n for n, val in zip(STATE_NAMES, out) if not isfinite(val))
            raise SimulationError(_describe(t, s, f"the rate of {bad} is not finite"))
        return out
    return rhs


def simulate_sampled(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, step=1e-3,
                     derivative="backward", pose0=POSE0, velocity0=VELOCITY0,
                     reference_pose0=REFERENCE_POSE0, plant_point="C", law="corrected",
                     error_pose="corrected", state_limit=STATE_LIMIT, plant_step=PLANT_STEP):
    """A fixed-step, sampled-data reading of Sec. V (erratum E38): return a Simulation.

    At each sample t_k = k step the controller measures the state and computes
    u = (26) and tau = (11); tau is held until t_{k+1} (zero-order hold), and the plant and
    the reference are integrated over the sample with classical RK4 substeps of at most
    plant_step (PLANT_STEP by default).  derivative="exact": (26) with q_e' from (15), i.e. the law (27) as ddmr builds
    it, only sampled; "backward": q_e' = (q_e(t_k) - q_e(t_{k-1})) / step, the "finite
    difference time approximation" of Sec. V, with q_e' = 0 at the first sample (no previous
    sample; what Simulink's Derivative block outputs).  The quantity differenced is the error
    pose q_e, because that is the derivative (26) contains (Sec. V says v_e'; see
    reproduce/03_readings.ipynb).  The grid of the result is the sample times; the signals are
    the ones the controller used.  Other arguments as simulate().
    """
    pose0, velocity0, reference_pose0 = _check_common(params, reference, t_final, pose0, velocity0,
                                                      reference_pose0, plant_point, law, error_pose)
    step = _positive("step", step)
    _choice("derivative", derivative, DERIVATIVES)
    state_limit = _positive("state_limit", state_limit)
    _grid_size("step", t_final, step)
    n = int(round(t_final / step))
    if n < 1 or not math.isclose(n * step, t_final, rel_tol=1e-9):
        raise ValueError(f"step must divide t_final = {t_final!r}, got {step!r}")
    loop = closed_loop(params, plant_point, law, error_pose)
    fd_law = _numeric_finite_difference_law(params, law)
    plant_step = _positive("plant_step", plant_step)
    substeps = max(1, math.ceil(step / plant_step - 1e-9))
    hold = _held_torque_step(loop, reference, step / substeps, substeps)

    s = np.array((*pose0, *velocity0, 0.0, 0.0, *reference_pose0))
    times, states, signals = [], [], []
    previous = None
    for k in range(n + 1):
        t = k * step
        if not np.all(np.isfinite(s)) or np.max(np.abs(s)) > state_limit:
            raise SimulationError(_describe(t, s, f"a state is not finite or exceeds state_limit = "
                                                  f"{state_limit:g}"))
        x, y, ph, vv, om, _, _, xr, yr, phr = s
        ref = v_r, om_r, v_r_dot, om_r_dot = _reference_at(reference, t, s)
        u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law(x, y, ph, vv, om, xr, yr, phr, *ref)
        if derivative == "backward":
            # q_e' by a backward difference, the heading's modulo 2 pi (a wrap is not a turn)
            rate = (0.0, 0.0, 0.0) if previous is None else \
                ((x_e - previous[0]) / step, (y_e - previous[1]) / step,
                 float(wrap_angle(phi_e - previous[2])) / step)
            u1, u2 = fd_law(x_e, y_e, phi_e, *rate, vv, om, v_r, om_r, v_r_dot, om_r_dot)
            previous = (x_e, y_e, phi_e)
        tau_R, tau_L = loop.torques(vv, om, u1, u2)
        times.append(t)
        states.append(s.copy())
        signals.append((u1, u2, tau_R, tau_L, x_e, y_e, float(wrap_angle(phi_e)), e4, e5, v_r, om_r))
        if k < n:
            s = hold(t, s, tau_R, tau_L)
    settings = dict(kind="sampled", plant_point=plant_point, law=law, error_pose=error_pose,
                    pose0=pose0, velocity0=velocity0, reference_pose0=reference_pose0,
                    t_final=float(t_final), step=step, derivative=derivative, substeps=substeps)
    return _make(times, np.array(states).T, np.array(signals, dtype=float).T, params, reference, settings)


def _held_torque_step(loop, reference, h, substeps):
    """advance(t, s, tau_R, tau_L): the plant and the reference over one sample, torques held,
    by `substeps` classical RK4 steps of h."""
    rates, ref_rates, nu_dot = loop.rates, loop.reference_rates, loop.nu_dot

    def f(t, s, tau_R, tau_L):
        _, _, ph, vv, om, _, _, _, _, phr = s
        v_r, om_r = _reference_at(reference, t, s)[:2]
        v_dot, om_dot = nu_dot(vv, om, tau_R, tau_L)
        xd, yd, phd, thRd, thLd = rates(ph, vv, om)
        xrd, yrd, phrd = ref_rates(phr, v_r, om_r)[:3]
        return np.array((xd, yd, phd, v_dot, om_dot, thRd, thLd, xrd, yrd, phrd))

    def advance(t, s, tau_R, tau_L):
        try:
            with np.errstate(over="ignore", invalid="ignore"):  # checked at the next sample
                for j in range(substeps):
                    tj = t + j * h
                    k1 = f(tj, s, tau_R, tau_L)
                    k2 = f(tj + h / 2, s + h / 2 * k1, tau_R, tau_L)
                    k3 = f(tj + h / 2, s + h / 2 * k2, tau_R, tau_L)
                    k4 = f(tj + h, s + h * k3, tau_R, tau_L)
                    s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(_describe(t, s, f"the model could not be evaluated ({error})")) from None
        return s
    return advance


def evaluate(sim, times):
    """States and signals of `sim` at arbitrary `times` (a dict of arrays, STATE_NAMES + SIGNAL_NAMES).

    A continuous run uses its dense output and the run's own functions; a sampled run
    interpolates linearly between samples (its signals are piecewise constant in truth).
    """
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if times.ndim != 1 or not np.all(np.isfinite(times)) or np.any(times < sim.t[0]) \
            or np.any(times > sim.t[-1]):
        raise ValueError(f"times must be finite and inside the run, [{sim.t[0]:g}, {sim.t[-1]:g}] s, "
                         f"got {times!r}")
    if sim.solution is None:
        out = {n: np.interp(times, sim.t, getattr(sim, n)) for n in STATE_NAMES + SIGNAL_NAMES}
        out["phi_e"] = wrap_angle(np.interp(times, sim.t, np.unwrap(sim.phi_e)))  # not across a wrap
        return out
    st = sim.settings
    loop = closed_loop(sim.params, st["plant_point"], st["law"], st["error_pose"])
    states = sim.solution(times)
    signals = np.array([_signals(loop, sim.reference, ti, si) for ti, si in zip(times, states.T)]).T
    return {**dict(zip(STATE_NAMES, states)), **dict(zip(SIGNAL_NAMES, signals))}


# --- key numbers ---------------------------------------------------------------------------

def _signal_at(sim, name, t):
    return float(evaluate(sim, [t])[name][0])


def grid_extreme(t, values):
    """(t, value) at the grid point where |values| is largest."""
    i = int(np.argmax(np.abs(values)))
    return float(t[i]), float(values[i])


def signed_extreme(sim, name, t_max=None, sign=None):
    """(t, value) where |signal `name`| is largest: the grid maximum, refined on the dense output.

    t_max: look only at t <= t_max; sign=1: the largest value instead of the largest magnitude.
    A sampled or plotted run (no dense output) is not refined: its grid is what it has.
    """
    keep = sim.t <= (np.inf if t_max is None else t_max)
    grid = getattr(sim, name)[keep]
    size = (lambda val: val) if sign == 1 else abs
    i = int(np.argmax(size(grid)))
    if sim.solution is None:
        return float(sim.t[i]), float(grid[i])
    lo, hi = sim.t[max(i - 1, 0)], sim.t[min(i + 1, len(grid) - 1)]
    res = minimize_scalar(lambda t: -size(_signal_at(sim, name, t)), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10})
    if size(_signal_at(sim, name, res.x)) >= size(grid[i]):
        return float(res.x), _signal_at(sim, name, res.x)
    return float(sim.t[i]), float(grid[i])


def settle_margin(values, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """max(sqrt(x_e^2 + y_e^2) / position, |phi_e| / heading) - 1 (< 0: inside the band)."""
    return np.maximum(np.hypot(values["x_e"], values["y_e"]) / position,
                      np.abs(values["phi_e"]) / heading) - 1.0


def settle_time(sim, position=SETTLE_POSITION, heading=SETTLE_HEADING):
    """The time after which sqrt(x_e^2 + y_e^2) < position and |phi_e| < heading to the end.

    Defaults: 0.02 m and 0.02 rad (issue 5).  The last grid point outside the band is found;
    the crossing after it is located on the dense output by Brent's method (xtol 1e-12 s), or by
    linear interpolation between samples for a sampled run.  Returns 0.0 if the run never
    leaves the band, None if it ends outside it.
    """
    position, heading = _positive("position", position), _positive("heading", heading)
    margin = settle_margin({n: getattr(sim, n) for n in ("x_e", "y_e", "phi_e")}, position, heading)
    outside = np.flatnonzero(margin >= 0)
    if outside.size == 0:
        return 0.0
    j = int(outside[-1])
    if j == len(sim.t) - 1:
        return None
    a, b = sim.t[j], sim.t[j + 1]
    if sim.solution is None:
        return float(a + (b - a) * margin[j] / (margin[j] - margin[j + 1]))
    return float(brentq(lambda t: settle_margin(evaluate(sim, [t]), position, heading)[0], a, b,
                        xtol=1e-12))


#: Definitions and units of key_numbers(); the paper's value comes from PAPER_QUOTES.
KEY_DEFINITIONS = {
    "tau_R_0": ("N m", "right wheel torque (11) at t = 0"),
    "tau_L_0": ("N m", "left wheel torque (11) at t = 0"),
    "tau_R_0p1": ("N m", "right wheel torque (11) at t = 0.1 s"),
    "tau_L_0p1": ("N m", "left wheel torque (11) at t = 0.1 s"),
    "u1_0": ("m/s^2", "acceleration input u1 (27) at t = 0"),
    "u2_0": ("rad/s^2", "acceleration input u2 (27) at t = 0"),
    "max_abs_x_e": ("m", "largest |x_e| over the run, x_e the robot-frame error of (14)"),
    "max_abs_y_e": ("m", "largest |y_e| over the run, y_e the robot-frame error of (14)"),
    "max_abs_phi_e": ("rad", "largest |phi_e| over the run, phi_e = phi_r - phi of (14)"),
    "extreme_x_e": ("m", "x_e (14) where |x_e| is largest, with its sign"),
    "extreme_y_e": ("m", "y_e (14) where |y_e| is largest, with its sign"),
    "extreme_phi_e": ("rad", "phi_e (14) where |phi_e| is largest, with its sign"),
    "extreme_x_e_time": ("s", "the time of extreme_x_e"),
    "extreme_y_e_time": ("s", "the time of extreme_y_e"),
    "extreme_phi_e_time": ("s", "the time of extreme_phi_e"),
    "tau_R_peak": ("N m", "largest right wheel torque (11) over the first 0.5 s"),
    "tau_R_peak_time": ("s", "the time of tau_R_peak"),
    "settle_time": ("s", "time after which sqrt(x_e^2 + y_e^2) < 0.02 m and |phi_e| < 0.02 rad "
                         "for the rest of the run (null: not settled by the end)"),
    "settle_time_1cm": ("s", "as settle_time, with 0.01 m and 0.01 rad"),
    "settle_time_5mm": ("s", "as settle_time, with 0.005 m and 0.005 rad"),
    "final_abs_x_e": ("m", "|x_e| at the end of the run"),
    "final_abs_y_e": ("m", "|y_e| at the end of the run"),
    "final_abs_phi_e": ("rad", "|phi_e| at the end of the run"),
}


def paper_value(key):
    """The paper's value for a key of key_numbers(): a number, a list if Sec. V quotes several,
    or None.  For max_abs_* it is the magnitude of the signed quote."""
    base = {"max_abs_x_e": "extreme_x_e", "max_abs_y_e": "extreme_y_e",
            "max_abs_phi_e": "extreme_phi_e"}.get(key, key)
    values = [q["value"] for q in PAPER_QUOTES.values() if q["key"] == base]
    if base != key:
        values = [abs(val) for val in values]
    if not values:
        return None
    return values[0] if len(values) == 1 else values


def key_numbers(sim):
    """The key numbers of a run: {key: {"value", "unit", "definition", "paper_value"}}.

    Extremes are the grid extremes refined on the dense output (the grid is fine enough that
    refining it changes nothing at 4 significant figures: reproduce/04_numerical_trust.ipynb).
    A run integrated more loosely than the main scenario (RTOL, ATOL) gets a UserWarning: its
    settling times and small values may be off.
    """
    st = sim.settings
    if st.get("kind") in ("continuous", "steps") and (st["rtol"] > RTOL or st["atol"] > ATOL):
        warnings.warn(f"key numbers of a run with rtol = {st['rtol']:g}, atol = {st['atol']:g}, looser "
                      f"than the main scenario's ({RTOL:g}, {ATOL:g}): settling times and values near "
                      f"0 may be off", UserWarning, stacklevel=2)
    values = {}
    for name in ("tau_R", "tau_L"):
        values[f"{name}_0"] = _signal_at(sim, name, 0.0)
        values[f"{name}_0p1"] = _signal_at(sim, name, 0.1) if sim.t[-1] >= 0.1 else None
    values["u1_0"] = _signal_at(sim, "u1", 0.0)
    values["u2_0"] = _signal_at(sim, "u2", 0.0)
    for name in ("x_e", "y_e", "phi_e"):
        when, extreme = signed_extreme(sim, name)
        values[f"max_abs_{name}"] = abs(extreme)
        values[f"extreme_{name}"] = extreme
        values[f"extreme_{name}_time"] = when
        values[f"final_abs_{name}"] = abs(float(getattr(sim, name)[-1]))
    values["tau_R_peak_time"], values["tau_R_peak"] = signed_extreme(sim, "tau_R", t_max=PEAK_WINDOW,
                                                                     sign=1)
    values["settle_time"] = settle_time(sim)
    values["settle_time_1cm"] = settle_time(sim, 0.01, 0.01)
    values["settle_time_5mm"] = settle_time(sim, 0.005, 0.005)
    return {key: {"value": values[key], "unit": unit, "definition": definition,
                  "paper_value": paper_value(key)}
            for key, (unit, definition) in KEY_DEFINITIONS.items()}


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


#: Significant figures of the key numbers as published in figures/key_numbers.json (each digit
#: survives a 100-fold tightening of the tolerances and a second integrator: reproduce/04).
KEY_NUMBER_DIGITS = 6


def rounded_key_numbers(numbers_, digits=KEY_NUMBER_DIGITS):
    """key_numbers() with values and paper values rounded by round_significant()."""
    return {key: {**entry, "value": round_significant(entry["value"], digits),
                  "paper_value": round_significant(entry["paper_value"], digits)}
            for key, entry in numbers_.items()}
