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

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

from . import control as ctl
from . import dynamics as dyn
from . import kinematics as kin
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
RTOL = 1e-10
ATOL = 1e-12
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


class SimulationError(RuntimeError):
    """A run that blew up (a state non-finite or absurdly large) or that the integrator gave up."""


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


def _signals(loop, reference, t, s):
    """The signals at time t and state s (a sequence in STATE_NAMES order)."""
    x, y, ph, vv, om, _, _, xr, yr, phr = s
    v_r, om_r, v_r_dot, om_r_dot = reference(t)
    u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law(x, y, ph, vv, om, xr, yr, phr, v_r, om_r, v_r_dot, om_r_dot)
    tau_R, tau_L = loop.torques(vv, om, u1, u2)
    return (u1, u2, tau_R, tau_L, x_e, y_e, phi_e, e4, e5, v_r, om_r)


def _signals_on_grid(loop, reference, times, states):
    """The signals at many times at once (states: shape (10, len(times))), numpy backends:
    the same expressions as _signals, one call for the whole grid instead of one per time."""
    x, y, ph, vv, om, _, _, xr, yr, phr = states
    ref = np.array([tuple(reference(ti)) for ti in times], dtype=float).reshape(len(times), 4).T
    v_r, om_r, v_r_dot, om_r_dot = ref
    u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law_array(x, y, ph, vv, om, xr, yr, phr, v_r, om_r,
                                                     v_r_dot, om_r_dot)
    tau_R, tau_L = loop.torques_array(vv, om, u1, u2)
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
             t_eval=None, state_limit=STATE_LIMIT):
    """Integrate the closed loop from t = 0 to t_final; return a Simulation.

    params           RobotParameters (Table I by default): the robot and the gains k1..k4
    reference        callable t -> (v_r, omega_r, v_r', omega_r'); the paper's by default
    pose0            (x, y, phi) of the tracked point at t = 0; velocity0 (v, omega) at t = 0
    reference_pose0  (x_r, y_r, phi_r) at t = 0
    plant_point      "C": the tracked point moves as x' = v cos phi, y' = v sin phi (what (15)
                     assumes; the main scenario); "A": the paper's (6)
    law              "corrected" or "printed" (27) (erratum E33); error_pose: "corrected" or
                     "printed" (14) (erratum E22)
    rtol, atol, max_step  solve_ivp's (method DOP853; see METHOD)
    t_eval           output times (increasing, in [0, t_final]); default a grid of step OUTPUT_STEP
    state_limit      a state beyond this magnitude stops the run with SimulationError

    Wheel angles start at 0.  Bad input raises ValueError naming the argument; a run that blows
    up raises SimulationError saying when and which state.
    """
    pose0, velocity0, reference_pose0 = _check_common(params, reference, t_final, pose0, velocity0,
                                                      reference_pose0, plant_point, law, error_pose)
    rtol, atol = _positive("rtol", rtol), _positive("atol", atol)
    if isinstance(max_step, bool) or not isinstance(max_step, numbers.Real) or not max_step > 0:
        raise ValueError(f"max_step must be a number > 0, got {max_step!r}")
    state_limit = _positive("state_limit", state_limit)
    t_final = float(t_final)
    if t_eval is None:
        t_eval = np.linspace(0.0, t_final, int(round(t_final / OUTPUT_STEP)) + 1)
    else:
        t_eval = np.asarray(t_eval, dtype=float)
        if t_eval.ndim != 1 or t_eval.size < 2 or not np.all(np.isfinite(t_eval)) \
                or np.any(np.diff(t_eval) <= 0) or t_eval[0] < 0 or t_eval[-1] > t_final:
            raise ValueError(f"t_eval must be increasing finite times in [0, t_final], got {t_eval!r}")

    loop = closed_loop(params, plant_point, law, error_pose)
    field = vector_field(params, plant_point, law, error_pose)
    isfinite = math.isfinite

    def rhs(t, s):
        # Python floats: arithmetic on numpy scalars (what unpacking s gives) is ~3x slower.
        x, y, ph, vv, om, _, _, xr, yr, phr = s.tolist()
        ref = reference(t)
        if not all(map(isfinite, ref)):
            raise SimulationError(_describe(t, s, f"the reference returned {tuple(ref)!r}"))
        try:
            out = field(x, y, ph, vv, om, xr, yr, phr, *ref)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(_describe(t, s, f"the model could not be evaluated ({error})")) from None
        if not all(map(isfinite, out)):
            bad = next(n for n, val in zip(STATE_NAMES, out) if not isfinite(val))
            raise SimulationError(_describe(t, s, f"the rate of {bad} is not finite"))
        return out

    def too_large(t, s):
        return state_limit - max(map(abs, s))
    too_large.terminal = True

    s0 = (*pose0, *velocity0, 0.0, 0.0, *reference_pose0)
    sol = solve_ivp(rhs, (0.0, t_final), s0, method=METHOD, rtol=rtol, atol=atol, max_step=max_step,
                    dense_output=True, events=too_large)
    if sol.status == 1:
        t_end, s_end = sol.t_events[0][0], sol.y_events[0][0]
        raise SimulationError(_describe(t_end, s_end, f"a state exceeded state_limit = {state_limit:g}"))
    if sol.status != 0:
        raise SimulationError(_describe(sol.t[-1], sol.y[:, -1], f"the integrator stopped: {sol.message}"))

    states = sol.sol(t_eval)
    signals = _signals_on_grid(loop, reference, t_eval, states)
    settings = dict(kind="continuous", plant_point=plant_point, law=law, error_pose=error_pose,
                    pose0=pose0, velocity0=velocity0, reference_pose0=reference_pose0,
                    t_final=t_final, method=METHOD, rtol=rtol, atol=atol, max_step=float(max_step),
                    n_rhs=int(sol.nfev))
    return _make(t_eval, states, signals, params, reference, settings, sol.sol)


def simulate_sampled(params=TABLE_I, reference=paper_reference, t_final=T_FINAL, step=1e-3,
                     derivative="backward", pose0=POSE0, velocity0=VELOCITY0,
                     reference_pose0=REFERENCE_POSE0, plant_point="C", law="corrected",
                     error_pose="corrected", state_limit=STATE_LIMIT):
    """A fixed-step, sampled-data reading of Sec. V (erratum E38): return a Simulation.

    At each sample t_k = k step the controller measures the state and computes
    u = (26) and tau = (11); tau is held until t_{k+1} (zero-order hold), and the plant and
    the reference are integrated over the sample with classical RK4 substeps of at most
    PLANT_STEP.  derivative="exact": (26) with q_e' from (15), i.e. the law (27) as ddmr builds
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
    n = int(round(t_final / step))
    if n < 1 or not math.isclose(n * step, t_final, rel_tol=1e-9):
        raise ValueError(f"step must divide t_final = {t_final!r}, got {step!r}")
    loop = closed_loop(params, plant_point, law, error_pose)
    fd_law = _numeric_finite_difference_law(params, law)
    substeps = max(1, math.ceil(step / PLANT_STEP - 1e-9))
    h = step / substeps
    rates, ref_rates, nu_dot = loop.rates, loop.reference_rates, loop.nu_dot

    def f(t, s, tau_R, tau_L):
        _, _, ph, vv, om, _, _, _, _, phr = s
        v_r, om_r = reference(t)[:2]
        v_dot, om_dot = nu_dot(vv, om, tau_R, tau_L)
        xd, yd, phd, thRd, thLd = rates(ph, vv, om)
        xrd, yrd, phrd = ref_rates(phr, v_r, om_r)[:3]
        return np.array((xd, yd, phd, v_dot, om_dot, thRd, thLd, xrd, yrd, phrd))

    s = np.array((*pose0, *velocity0, 0.0, 0.0, *reference_pose0))
    times, states, signals = [], [], []
    previous = None
    for k in range(n + 1):
        t = k * step
        if not np.all(np.isfinite(s)) or np.max(np.abs(s)) > state_limit:
            raise SimulationError(_describe(t, s, f"a state is not finite or exceeds state_limit = "
                                                  f"{state_limit:g}"))
        x, y, ph, vv, om, _, _, xr, yr, phr = s
        ref = v_r, om_r, v_r_dot, om_r_dot = reference(t)
        if not all(map(math.isfinite, ref)):
            raise SimulationError(_describe(t, s, f"the reference returned {tuple(ref)!r}"))
        u1, u2, x_e, y_e, phi_e, e4, e5 = loop.law(x, y, ph, vv, om, xr, yr, phr, v_r, om_r, v_r_dot,
                                                   om_r_dot)
        if derivative == "backward":
            rate = (0.0, 0.0, 0.0) if previous is None else \
                tuple((now - before) / step for now, before in zip((x_e, y_e, phi_e), previous))
            u1, u2 = fd_law(x_e, y_e, phi_e, *rate, vv, om, v_r, om_r, v_r_dot, om_r_dot)
            previous = (x_e, y_e, phi_e)
        tau_R, tau_L = loop.torques(vv, om, u1, u2)
        times.append(t)
        states.append(s.copy())
        signals.append((u1, u2, tau_R, tau_L, x_e, y_e, phi_e, e4, e5, v_r, om_r))
        if k == n:
            break
        try:
            with np.errstate(over="ignore", invalid="ignore"):  # checked at the next sample
                for j in range(substeps):  # RK4 with the torques held
                    tj = t + j * h
                    k1 = f(tj, s, tau_R, tau_L)
                    k2 = f(tj + h / 2, s + h / 2 * k1, tau_R, tau_L)
                    k3 = f(tj + h / 2, s + h / 2 * k2, tau_R, tau_L)
                    k4 = f(tj + h, s + h * k3, tau_R, tau_L)
                    s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        except (OverflowError, ValueError, ZeroDivisionError) as error:
            raise SimulationError(_describe(t, s, f"the model could not be evaluated ({error})")) from None
    settings = dict(kind="sampled", plant_point=plant_point, law=law, error_pose=error_pose,
                    pose0=pose0, velocity0=velocity0, reference_pose0=reference_pose0,
                    t_final=float(t_final), step=step, derivative=derivative, substeps=substeps)
    return _make(times, np.array(states).T, np.array(signals, dtype=float).T, params, reference, settings)


def evaluate(sim, times):
    """States and signals of `sim` at arbitrary `times` (a dict of arrays, STATE_NAMES + SIGNAL_NAMES).

    A continuous run uses its dense output and the run's own functions; a sampled run
    interpolates linearly between samples (its signals are piecewise constant in truth).
    """
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if sim.solution is None:
        return {n: np.interp(times, sim.t, getattr(sim, n)) for n in STATE_NAMES + SIGNAL_NAMES}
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


def signed_extreme(sim, name):
    """(t, value) where |signal `name`| is largest: the grid maximum, refined on the dense output.

    A sampled run is not refined (its grid is its sample grid).
    """
    grid = getattr(sim, name)
    i = int(np.argmax(np.abs(grid)))
    if sim.solution is None:
        return float(sim.t[i]), float(grid[i])
    lo, hi = sim.t[max(i - 1, 0)], sim.t[min(i + 1, len(sim.t) - 1)]
    res = minimize_scalar(lambda t: -abs(_signal_at(sim, name, t)), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10})
    if abs(_signal_at(sim, name, res.x)) >= abs(grid[i]):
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


#: The numbers Sec. V quotes, typed once (the thing under test).  Each: value, unit, the key of
#: key_numbers() it is compared with (for the errors: the signed extreme, as the paper quotes
#: signed values), and where in Sec. V it is quoted (paraphrased: the paper's sentences are not
#: copied into the project).
PAPER_QUOTES = {
    "pose_agreement_time": dict(
        value=1.8, unit="s", key="settle_time",
        source="Sec. V, fourth paragraph (Fig. 4): position and orientation agree with the "
               "reference within 1.8 s"),
    "error_convergence_time": dict(
        value=2.0, unit="s", key="settle_time",
        source="Sec. V, last paragraph (Fig. 9): the tracking errors reach zero after 2 s"),
    "max_x_error": dict(
        value=-0.097, unit="m", key="extreme_x_e",
        source="Sec. V, last paragraph (Fig. 9): largest position error, x component, -0.097 m"),
    "max_y_error": dict(
        value=-0.278, unit="m", key="extreme_y_e",
        source="Sec. V, last paragraph (Fig. 9): largest position error, y component, -0.278 m"),
    "max_phi_error": dict(
        value=1.0, unit="rad", key="extreme_phi_e",
        source="Sec. V, last paragraph (Fig. 9): largest orientation error, 1 rad"),
    "tau_R_start": dict(
        value=0.0, unit="N m", key="tau_R_0",
        source="Sec. V, fifth paragraph (Fig. 8): the right torque starts from 0"),
    "tau_R_after_0p1": dict(
        value=2.116, unit="N m", key="tau_R_0p1",
        source="Sec. V, fifth paragraph (Fig. 8): the right torque reaches 2.116 N m at 0.1 s"),
    "tau_L_start": dict(
        value=6.726, unit="N m", key="tau_L_0",
        source="Sec. V, fifth paragraph (Fig. 8): the left torque falls from 6.726 N m at the start"),
}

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
    "settle_time": ("s", "time after which sqrt(x_e^2 + y_e^2) < 0.02 m and |phi_e| < 0.02 rad "
                         "for the rest of the run (null: not settled by the end)"),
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
    """
    values = {}
    for name in ("tau_R", "tau_L"):
        values[f"{name}_0"] = _signal_at(sim, name, 0.0)
        values[f"{name}_0p1"] = _signal_at(sim, name, 0.1) if sim.t[-1] >= 0.1 else None
    values["u1_0"] = _signal_at(sim, "u1", 0.0)
    values["u2_0"] = _signal_at(sim, "u2", 0.0)
    for name in ("x_e", "y_e", "phi_e"):
        _, extreme = signed_extreme(sim, name)
        values[f"max_abs_{name}"] = abs(extreme)
        values[f"extreme_{name}"] = extreme
        values[f"final_abs_{name}"] = abs(float(getattr(sim, name)[-1]))
    values["settle_time"] = settle_time(sim)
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
    value = round_significant(value, digits)
    if value is None:
        return "n/a"
    if isinstance(value, list):
        return ", ".join(format_significant(item, digits) for item in value)
    return "0" if value == 0 else f"{value:#.{digits}g}".rstrip(".")


def rounded_key_numbers(numbers_, digits=6):
    """key_numbers() with values and paper values rounded by round_significant()."""
    return {key: {**entry, "value": round_significant(entry["value"], digits),
                  "paper_value": round_significant(entry["paper_value"], digits)}
            for key, entry in numbers_.items()}


# --- the readings Sec. V leaves open --------------------------------------------------------

#: Readings of Sec. V, each a description and how to run it.  "kind": simulate or
#: simulate_sampled; "kwargs" for it; velocity0="reference" means (v_r(0), omega_r(0)).
READINGS = {
    "main": dict(kind="simulate", kwargs={},
                 label="main: phi_r(0) = -1, at rest, (14) and (27) corrected, point C"),
    "equal_headings": dict(kind="simulate", kwargs={"reference_pose0": POSE0},
                           label="reference starts on the robot, phi_r(0) = 0"),
    "reference_velocity": dict(kind="simulate", kwargs={"velocity0": "reference"},
                               label="robot starts at the reference velocity"),
    "printed_14": dict(kind="simulate", kwargs={"error_pose": "printed"},
                       label="printed (14) (E22)"),
    "printed_27": dict(kind="simulate", kwargs={"law": "printed"},
                       label="printed (27) (E33)"),
    "point_A": dict(kind="simulate", kwargs={"plant_point": "A"},
                    label="point-A kinematics (6) in the plant"),
    "sampled_1e-3": dict(kind="sampled", kwargs={"step": 1e-3, "derivative": "exact"},
                         label="sampled 1 ms, exact q_e'"),
    "fd_1e-3": dict(kind="sampled", kwargs={"step": 1e-3, "derivative": "backward"},
                    label="backward difference, 1 ms"),
    "fd_1e-2": dict(kind="sampled", kwargs={"step": 1e-2, "derivative": "backward"},
                    label="backward difference, 10 ms"),
}


def run_reading(name, params=TABLE_I, reference=paper_reference, t_final=T_FINAL):
    """Run the reading READINGS[name] of the paper's scenario; return its Simulation."""
    _choice("name", name, tuple(READINGS))
    spec = READINGS[name]
    kwargs = dict(spec["kwargs"])
    if kwargs.get("velocity0") == "reference":
        kwargs["velocity0"] = check_reference(reference, 0.0)[:2]
    run = simulate if spec["kind"] == "simulate" else simulate_sampled
    return run(params=params, reference=reference, t_final=t_final, **kwargs)


#: Frames and signs in which the tracking error can be plotted (E41): name -> function of a
#: Simulation giving (error in x, in y, in phi) arrays.
ERROR_VIEWS = {
    "robot frame, q_r - q": lambda s: (s.x_e, s.y_e, s.phi_e),
    "robot frame, q - q_r": lambda s: (-s.x_e, -s.y_e, -s.phi_e),
    "global frame, q_r - q": lambda s: (s.x_r - s.x, s.y_r - s.y, s.phi_r - s.phi),
    "global frame, q - q_r": lambda s: (s.x - s.x_r, s.y - s.y_r, s.phi - s.phi_r),
}


def reading_numbers(sim):
    """Numbers of one reading compared with the quotes: key_numbers() values, plus the signed
    error extremes in every ERROR_VIEWS view ({"view name": (x, y, phi) extremes})."""
    numbers_ = {k: e["value"] for k, e in key_numbers(sim).items()}
    views = {}
    for view, errors in ERROR_VIEWS.items():
        if view == "robot frame, q_r - q":
            views[view] = tuple(numbers_[f"extreme_{n}"] for n in ("x_e", "y_e", "phi_e"))
        else:
            views[view] = tuple(grid_extreme(sim.t, e)[1] for e in errors(sim))
    return {"key": numbers_, "views": views}


# --- the paper-versus-reproduction table ----------------------------------------------------

#: The verdict rule, applied by verdict(): relative difference |ours - paper| / |paper|.
REPRODUCED_WITHIN = 0.05
#: "Same order of magnitude": ours / paper within a factor sqrt(10) (half a decade) either way.
ORDER_OF_MAGNITUDE = math.sqrt(10.0)
#: A quoted 0 is matched only by a value this small (in the quote's unit).
ZERO_TOLERANCE = 1e-3

VERDICT_RULE = (
    f"reproduced: within {REPRODUCED_WITHIN:.0%} of the paper's value (a quoted 0: within "
    f"{ZERO_TOLERANCE:g} of 0); partly: same sign and within a factor sqrt(10) (the same order of "
    f"magnitude); otherwise not reproduced.")


def verdict(ours, paper):
    """(verdict, relative difference or None) by VERDICT_RULE."""
    if ours is None:
        return "not reproduced", None
    if paper == 0:
        return ("reproduced" if abs(ours) <= ZERO_TOLERANCE else "not reproduced"), None
    rel = abs(ours - paper) / abs(paper)
    if rel <= REPRODUCED_WITHIN:
        return "reproduced", rel
    if ours * paper > 0 and 1 / ORDER_OF_MAGNITUDE <= ours / paper <= ORDER_OF_MAGNITUDE:
        return "partly", rel
    return "not reproduced", rel


def _candidates(quote, readings):
    """(label, value) candidates for one quote: each reading changes one thing from the main
    scenario, so the error views (frame and sign) are applied to the main scenario, and the other
    readings are taken in the main view (robot frame, q_r - q)."""
    out = []
    key = quote["key"]
    index = ("extreme_x_e", "extreme_y_e", "extreme_phi_e").index(key) if key.startswith("extreme_") \
        else None
    for name, numbers_ in readings.items():
        label = READINGS[name]["label"] if name in READINGS else name
        if index is not None and name == "main":
            out += [(f"main; {view}", extremes[index]) for view, extremes in numbers_["views"].items()]
        else:
            out.append((label, numbers_["key"][key]))
    return out


def _distance(value, paper):
    if value is None:
        return math.inf
    return abs(value - paper) / (abs(paper) if paper else 1.0)


def _reason(ours, paper, verdict_, rel):
    """Why a row got its verdict, from the numbers (no '|': the text goes into a markdown table)."""
    if ours is None:
        return "the run does not settle by its end"
    if paper == 0:
        return f"a quoted 0 needs abs(ours) <= {ZERO_TOLERANCE:g}; ours is {format_significant(ours)}"
    if ours * paper < 0:
        return (f"opposite sign; the magnitudes differ by {abs(abs(ours) - abs(paper)) / abs(paper):.0%}")
    if verdict_ == "reproduced":
        return f"within {rel:.0%}"
    return f"{'larger' if abs(ours) > abs(paper) else 'smaller'} by {rel:.0%}"


def comparison_rows(readings):
    """One row per PAPER_QUOTES entry, from reading_numbers() of each reading (with "main").

    Row: quote, paper, ours (main scenario), difference, verdict and relative difference,
    closest reading and its value and verdict, reason (generated from these).
    """
    main = readings["main"]
    rows = []
    for name, quote in PAPER_QUOTES.items():
        key, paper = quote["key"], quote["value"]
        ours = main["key"][key]
        verdict_, rel = verdict(ours, paper)
        label, value = min(_candidates(quote, readings), key=lambda c: _distance(c[1], paper))
        closest_verdict, _ = verdict(value, paper)
        reason = _reason(ours, paper, verdict_, rel)
        if verdict_ != "reproduced":
            reason += ("; reproduced by the reading: " + label if closest_verdict == "reproduced"
                       else "; no reading reproduces it")
        rows.append(dict(quote=name, unit=quote["unit"], key=key, paper=paper, ours=ours,
                         difference=None if ours is None else ours - paper, verdict=verdict_,
                         relative=rel, closest=label, closest_value=value,
                         closest_verdict=closest_verdict, reason=reason))
    return rows


QUOTE_TITLES = {
    "pose_agreement_time": "pose agrees with the reference (Fig. 4)",
    "error_convergence_time": "tracking errors converge (Fig. 9)",
    "max_x_error": "maximum x error (Fig. 9)",
    "max_y_error": "maximum y error (Fig. 9)",
    "max_phi_error": "maximum orientation error (Fig. 9)",
    "tau_R_start": "right torque at the start (Fig. 8)",
    "tau_R_after_0p1": "right torque at 0.1 s (Fig. 8)",
    "tau_L_start": "left torque at the start (Fig. 8)",
}


def markdown_table(rows):
    """The comparison as a markdown table (values at 4 significant figures)."""
    lines = ["| quoted number | unit | paper | ours | ours - paper | verdict | closest reading "
             "(value) | reason |",
             "| --- | --- | ---: | ---: | ---: | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {QUOTE_TITLES[r['quote']]} | {r['unit']} | {r['paper']:g} | {format_significant(r['ours'])} "
                     f"| {format_significant(r['difference'])} | {r['verdict']} | {r['closest']} "
                     f"({format_significant(r['closest_value'])}) | {r['reason']} |")
    return "\n".join(lines) + "\n"
