"""The one numeric layer: ddmr's symbolic model and law as fast functions, once per configuration
of the loop, with the robot's parameters and gains as arguments.

A configuration is a ddmr.codegen.LoopConfig (a law, an error pose, the plant's tracked point)
and a backend ("math": scalar functions for a step-by-step integrator; "numpy": arrays over a
grid or a batch).  loop_functions() returns its LoopFunctions, the only generated code
ddmr.simulation and ddmr.batch call, from the committed module ddmr/generated.py (or built in
memory by ddmr.codegen when ddmr's sources are not the ones it was generated from);
control_law, controller, numeric_model and plant_rates bind them to one robot.  function_of is
the route from any other expression of ddmr's to numbers.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import sympy as sp

from . import codegen
from . import control as ctl
from . import dynamics as dyn
from . import kinematics as kin
from .checks import choice, real
from .codegen import BACKENDS, LoopConfig, stage_arguments
from .layout import LAW, STAGE
from .parameters import robot_parameters
from .symbols import GAINS, PARAMETERS, omega, substitutions, t as time, v

__all__ = ["LoopFunctions", "MAX_WHEEL_CONDITION", "loop_functions", "parameter_values",
           "control_law", "controller", "NumericModel", "numeric_model", "plant_rates",
           "linearised_loop_function", "error_state_function", "function_of"]

@dataclasses.dataclass(frozen=True)
class LoopFunctions:
    """The generated functions of one configuration, as loop_functions() returns them:

    stage(*ARGUMENTS, *controller parameters and gains, *torque coefficients, *plant parameters)
        -> STAGE_OUTPUTS (ddmr.layout): the plant's kinematic rates, the law (u1, u2, x_e, y_e,
           phi_e, e4, e5), the torques (11) it commands
    torques(u1, u2, v, omega, *torque coefficients) -> (tau_R, tau_L)        (11)
    rates(phi, v, omega, *plant parameters) -> (x', y', phi', theta_R', theta_L')   q' = S nu
    nu_dot(v, omega, tau_R, tau_L, *dynamics coefficients) -> (v', omega')    (10)
    reference_rates(phi_r, v_r, omega_r) -> (x_r', y_r', phi_r')
    torque_coefficients(*parameters), dynamics_coefficients(*parameters)
    field (math backend, laws (27)): the closed loop of one robot with a perfect model, the rates
        in ddmr.layout's STATE_NAMES order: field(*stage arguments, *dynamics coefficients)
    fd_law (math backend, laws (27)): (26) with measured error rates,
        fd_law(x_e, y_e, phi_e, x_e', y_e', phi_e', v, omega, v_r, omega_r, v_r', omega_r', *gains)
    """

    config: LoopConfig
    backend: str
    stage: object
    torques: object
    rates: object
    nu_dot: object
    reference_rates: object
    torque_coefficients: object
    dynamics_coefficients: object
    field: object = None
    fd_law: object = None

    def arguments(self, controller, plant=None):
        """The Arguments of the generated functions for RobotParameters (or mappings of values or
        arrays by field name): the controller's and, if given, the plant's.

        Parameters the model cannot be computed with in floating point are refused (ValueError
        naming them): coefficients of (10) or (11) that are not finite, or an inertia for turning
        and one for driving, seen at the wheels, more than MAX_WHEEL_CONDITION apart
        (wheel_condition).  The controller's parameters are checked through the plant's model, and
        for the point-A law its d must be > 0 (J is singular at d = 0)."""
        same = plant is None or plant is controller
        plant = controller if plant is None else plant
        if self.config.law == "point_A":
            whose = "the parameters' d" if same else "the controller's d"
            real(f"{whose} (the point-A law needs d > 0: J is singular at d = 0)",
                 _scalar(np.asarray(_value(controller, "d"), dtype=float)))
        c_values = [_value(controller, s.name) for s in PARAMETERS]
        gains = [_value(controller, s.name) for s in GAINS]
        p_values = [_value(plant, s.name) for s in PARAMETERS]
        tau = self._coefficients(self.torque_coefficients, c_values, "the torque law (11)",
                                 "the parameters" if same else "the controller's parameters")
        nu = self._coefficients(self.dynamics_coefficients, p_values, "the reduced model (10)",
                                "the parameters" if same else "the plant's parameters")
        self._check_condition(p_values, nu, "the parameters" if same else "the plant's parameters")
        if not same:
            c_nu = self._coefficients(self.dynamics_coefficients, c_values, "the reduced model (10)",
                                      "the controller's parameters")
            self._check_condition(c_values, c_nu, "the controller's parameters")
        return codegen.Arguments(stage=stage_arguments(c_values, gains, tau, p_values), nu=tuple(nu),
                                 torque=tuple(tau), plant=tuple(p_values))

    @staticmethod
    def _coefficients(function, values, what, whose):
        """function(*values) as floats (or arrays), all finite, else ValueError naming whose."""
        try:
            with np.errstate(all="ignore"):
                coefficients = [_scalar(c) for c in function(*values)]
        except (OverflowError, ZeroDivisionError):
            coefficients = [math.inf]
        if not all(np.all(np.isfinite(c)) for c in coefficients):
            raise ValueError(f"{whose} make a coefficient of {what} overflow or divide by zero "
                             f"({_named(values)})")
        return coefficients

    def wheel_condition(self, values, nu):
        """max(r, 1/r) for the parameter values (PARAMETERS order) and their dynamics coefficients:
        r is the wheels' angular acceleration under equal torques (driving) over that under
        opposite torques (turning), from nu_dot and rates, i.e. the robot's inertia for turning
        over that for driving, seen at the wheels (the condition number of its inertia matrix in
        the wheel angles).  Table I: 3.2."""
        ratio = self._wheel_ratio(values, nu)
        return np.fmax(ratio, 1.0 / ratio)

    def _wheel_ratio(self, values, nu):
        with np.errstate(all="ignore"):
            drive = self.rates(0.0, *self.nu_dot(0.0, 0.0, 1.0, 1.0, *nu), *values)[3]
            turn = self.rates(0.0, *self.nu_dot(0.0, 0.0, 1.0, -1.0, *nu), *values)[3]
            return np.abs(np.asarray(drive, dtype=float) / np.asarray(turn, dtype=float))

    def _check_condition(self, values, nu, whose):
        ratio = np.atleast_1d(self._wheel_ratio(values, nu))
        with np.errstate(all="ignore"):
            bad = ~(np.fmax(ratio, 1.0 / ratio) <= MAX_WHEEL_CONDITION)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            where = f" (run {i})" if ratio.size > 1 else ""
            row = [np.atleast_1d(np.broadcast_to(v, ratio.shape))[i] for v in values]
            harder, easier = ("turning", "driving") if ratio[i] >= 1 else ("driving", "turning")
            cause = ("the half-track L is small for the inertia about C (I_a, I_m, m_a d^2)"
                     if harder == "turning" else "the mass is large for the inertia about C over L^2")
            raise ValueError(
                f"{whose}{where} cannot be computed with in floating point: the robot's inertia for "
                f"{harder} is {max(ratio[i], 1 / ratio[i]):.3g} times its inertia for {easier}, seen "
                f"at the wheels (at most MAX_WHEEL_CONDITION = {MAX_WHEEL_CONDITION:g}), "
                f"so the torques (11) of {easier} drown in the rounding of {harder}'s: {cause} "
                f"({_named(row)})")


#: The widest ratio of a robot's inertia for turning to its inertia for driving, seen at the
#: wheels, that ddmr computes with: the torques (11) are the sum and difference of the two motions'
#: parts, so the smaller part keeps about -log10(eps * ratio) significant digits, 8 here, when
#: the two motions are of a size (a motion on the scale of the wheel base).  Beyond it runs fail
#: or go wrong without notice (L = 1e-30 m tracked with x_e(1) = 0.73 m instead of -0.087 m).
MAX_WHEEL_CONDITION = 1e8


def _named(values):
    return ", ".join(f"{s.name} = {float(np.ravel(v)[0]) if np.ndim(v) else float(v):g}"
                     for s, v in zip(PARAMETERS, values))


def _value(params, name):
    return params[name] if isinstance(params, dict) else getattr(params, name)


def _scalar(value):
    """A coefficient as a Python float when it is one number (fast in the math backend)."""
    return float(value) if np.ndim(value) == 0 else value



@functools.lru_cache(maxsize=None)
def loop_functions(loop=LoopConfig(), backend="numpy"):
    """The generated functions of one configuration of the closed loop.

    From the committed module ddmr/generated.py while ddmr's sources are the ones it was
    generated from, else built in memory from the same source (ddmr.codegen.functions).  Once
    per process and argument set.

    Parameters
    ----------
    loop : ddmr.codegen.LoopConfig, optional
        The law, the error pose and the plant's tracked point (the main scenario's by default).
    backend : {"numpy", "math"}, optional
        Functions of arrays (a grid, a batch) or of scalars (a step-by-step integrator).

    Returns
    -------
    LoopFunctions
        The functions; ``LoopFunctions.arguments(params)`` gives what a robot passes them.

    Raises
    ------
    TypeError
        If loop is not a LoopConfig.
    ValueError
        If backend is not one of BACKENDS.

    Examples
    --------
    >>> from ddmr import TABLE_I
    >>> from ddmr.layout import LAW_OUTPUTS
    >>> functions = loop_functions(backend="math")
    >>> arguments = functions.arguments(TABLE_I)
    >>> state = (0, 0, 0, 0, 0, 0.1, 0, 0, 0.5, 0, 0, 0)
    >>> out = functions.stage(*state, *arguments.stage)
    >>> dict(zip(LAW_OUTPUTS[:3], (round(value, 4) for value in out[LAW])))
    {'u1': 12.6, 'u2': 0.0, 'x_e': 0.1}
    """
    loop = _loop_config(loop)
    choice("backend", backend, BACKENDS)
    return LoopFunctions(config=loop, backend=backend, **codegen.functions(loop, backend))


def _loop_config(loop):
    if not isinstance(loop, LoopConfig):
        raise TypeError(f"loop must be a LoopConfig (ddmr.codegen), such as "
                        f"LoopConfig(law='printed'), got {loop!r}")
    return loop


def parameter_values(params):
    """The robot parameters of a RobotParameters, in the order of ddmr.symbols.PARAMETERS."""
    return tuple(_value(params, s.name) for s in PARAMETERS)


def _bound_stage(params, loop, backend):
    """(stage, its arguments after ARGUMENTS) for one robot: the plant tracks C."""
    robot_parameters("params", params)
    loop = _loop_config(loop)
    functions = loop_functions(LoopConfig(loop.law, loop.error_pose, "C"), backend)
    return functions.stage, functions.arguments(params).stage


def control_law(params, loop=LoopConfig(), backend="math"):
    """The law (14), (20), (27) (or the point-A law) as a fast function for a robot.

    Parameters
    ----------
    params : RobotParameters
        The gains k1..k4 (and d, for law "point_A", which needs d > 0).
    loop : ddmr.codegen.LoopConfig, optional
        Its law and error pose (the plant's point plays no part: the law is the same whatever
        point the plant tracks).
    backend : {"math", "numpy"}, optional
        Scalars (fast, for a step-by-step integrator) or arrays.

    Returns
    -------
    callable
        f(x, y, phi, v, omega, x_r, y_r, phi_r, v_r, omega_r, v_r', omega_r') -> (u1, u2, x_e,
        y_e, phi_e, e4, e5) (ddmr.layout: ARGUMENTS and LAW_OUTPUTS; phi_e not wrapped), (x, y)
        the tracked point (C for the laws (27), A for "point_A"): the generated stage function
        of loop_functions, the function the simulations use.  Built once per argument set.

    Raises
    ------
    TypeError
        If params is not a RobotParameters or loop not a LoopConfig.
    ValueError
        Naming a bad argument.

    Examples
    --------
    >>> from ddmr import TABLE_I
    >>> law = control_law(TABLE_I)
    >>> [round(value, 4) for value in law(0, 0, 0, 0, 0, 0.1, 0, 0, 0.5, 0, 0, 0)[:2]]
    [12.6, 0.0]
    """
    choice("backend", backend, BACKENDS)
    stage, arguments = _bound_stage(params, loop, backend)
    return _control_law(stage, arguments)


@functools.lru_cache(maxsize=None)
def _control_law(stage, arguments):
    def control(*state):
        return tuple(stage(*state, *arguments)[LAW])
    return control


def controller(params, loop=LoopConfig()):
    """The controller alone, scalar: f(*ARGUMENTS) -> (u1, u2, x_e, y_e, phi_e, e4, e5, tau_R,
    tau_L), the law and the torques (11) it commands for a robot with `params` (phi_e modulo
    2 pi); loop as for control_law."""
    stage, arguments = _bound_stage(params, loop, "math")
    wrapped = STAGE["phi_e"] - LAW.start

    def control(*state):
        values = list(stage(*state, *arguments)[LAW.start:])
        values[wrapped] = float(ctl.wrap_angle(values[wrapped]))
        return tuple(values)
    return control


# --- the reduced model alone, for given parameters -------------------------------------------

@dataclasses.dataclass(frozen=True)
class NumericModel:
    """Fast functions of the reduced model (10) for given parameters.

    nu_dot(v, omega, tau_R, tau_L) -> (v', omega')            (10), loop_functions' nu_dot
    torques(v, omega, u1, u2) -> (tau_R, tau_L)                the torque law (11), its torques
    kinetic_energy(v, omega) -> float                          T of (8)
    multipliers(phi, v, omega, tau_R, tau_L) -> (l1, l2, l3)  lateral, right, left force
    """

    params: object
    backend: str
    point: str
    nu_dot: object
    torques: object

    def kinetic_energy(self, v_, omega_):
        """T of (8); generated on first use: nu_dot and torques come from ddmr/generated.py, and
        a symbolic build of the model for T alone would cost every user of them a second."""
        return _kinetic_energy(self.params, self.backend, self.point)(v_, omega_)

    def multipliers(self, phi_, v_, omega_, tau_R_, tau_L_):
        """(l1, l2, l3), from ddmr/generated.py (built in memory on first use where ddmr's
        sources changed: solving for lambda takes seconds that a simulation should not pay)."""
        return _multipliers(self.params, self.backend, self.point)(phi_, v_, omega_, tau_R_, tau_L_)


def numeric_model(params, backend="math", point="A"):
    """The reduced model (10) of ddmr.dynamics as fast functions for one robot.

    Parameters
    ----------
    params : RobotParameters
        The robot.
    backend : {"math", "numpy"}, optional
        Scalar functions, or the same accepting arrays.  The functions do not check their input.
    point : {"A", "C"}, optional
        The reference point; both give identical functions (the reduced model does not depend on
        it; derivations/04).

    Returns
    -------
    NumericModel
        ``nu_dot``, ``torques``, ``kinetic_energy`` and ``multipliers``.  Built once per
        (params, backend, point).

    Raises
    ------
    ValueError
        Naming a bad argument.

    Examples
    --------
    >>> from ddmr import TABLE_I
    >>> torques = numeric_model(TABLE_I).torques(0.0, 0.0, 1.0, 0.0)
    >>> [round(value, 4) for value in torques]
    [0.1775, 0.1775]
    """
    robot_parameters("params", params)
    choice("backend", backend, BACKENDS)
    choice("point", point, kin.POINTS)
    return _numeric_model(params, backend, point)


@functools.lru_cache(maxsize=None)
def _numeric_model(params, backend, point):
    functions = loop_functions(LoopConfig(plant_point=point), backend)
    values = parameter_values(params)
    tau, nu = functions.torque_coefficients(*values), functions.dynamics_coefficients(*values)
    return NumericModel(
        params=params, backend=backend, point=point,
        nu_dot=lambda v_, omega_, tau_R_, tau_L_: functions.nu_dot(v_, omega_, tau_R_, tau_L_, *nu),
        torques=lambda v_, omega_, u1_, u2_: functions.torques(u1_, u2_, v_, omega_, *tau))


@functools.lru_cache(maxsize=None)
def _kinetic_energy(params, backend, point):
    return function_of((v, omega), dyn.reduced_model(point).energy, params, backend, cse=True)


@functools.lru_cache(maxsize=None)
def _multipliers(params, backend, point):
    multipliers = codegen.functions(LoopConfig(plant_point=point), backend,
                                    roles=("multipliers",))["multipliers"]
    values = parameter_values(params)
    return lambda phi_, v_, omega_, tau_R_, tau_L_: multipliers(phi_, v_, omega_, tau_R_, tau_L_,
                                                                *values)


def function_of(args, expr, params=None, backend="numpy", cse=False):
    """A symbolic expression of ddmr's as a fast function of `args`, a robot's values substituted.

    The route from any other expression to numbers (a Lyapunov function along runs, a
    constraint residual, a point's position), as loop_functions is the closed loop's.

    Parameters
    ----------
    args : sequence of sympy symbols or functions of time
        The function's arguments, in order (``ddmr.kinematics.phi`` as well as a plain symbol).
    expr : sympy expression or matrix
        The quantity; a matrix gives a tuple of its entries, row by row.
    params : RobotParameters, optional
        Its parameters and gains are substituted before the function is generated.
    backend : {"numpy", "math"}, optional
        Functions of arrays or of scalars.
    cse : bool, optional
        Common subexpressions computed once (for large expressions).

    Returns
    -------
    callable
        ``f(*args)``, which gives a value (for a scalar expression) or a tuple of values (a matrix).

    Raises
    ------
    ValueError
        Naming any symbol or function of time in `expr` neither in `args` nor a parameter.

    Examples
    --------
    >>> from ddmr import TABLE_I
    >>> from ddmr.kinematics import phi, point_positions, x, y
    >>> right_wheel = function_of((x, y, phi), point_positions("C")["P_R"], TABLE_I)
    >>> [round(float(value), 3) for value in right_wheel(1.0, 2.0, 0.0)]   # L = 0.1 m
    [1.0, 1.9]
    >>> function_of((x, y, phi), point_positions("C")["P_R"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ValueError: expr must depend on x(t), y(t), phi(t) and the parameters only, got L (pass...
    """
    choice("backend", backend, BACKENDS)
    if params is not None:
        robot_parameters("params", params)
    args = [sp.sympify(a) for a in args]
    plain = {a: sp.Dummy(str(a.func) if isinstance(a, sp.core.function.AppliedUndef) else str(a))
             for a in args}
    values = {} if params is None else substitutions(params)
    entries = list(expr) if isinstance(expr, sp.MatrixBase) else [expr]
    entries = [sp.sympify(sp.sympify(e).xreplace(plain).xreplace(values)) for e in entries]
    functions = set().union(*(e.atoms(sp.core.function.AppliedUndef) for e in entries))
    symbols = set().union(*(e.free_symbols for e in entries)) - set(plain.values())
    leftover = functions | (symbols - {time} if functions else symbols)   # phi(t) names its t
    if leftover:
        hint = " (pass params=...?)" if params is None and leftover & set(PARAMETERS + GAINS) else ""
        raise ValueError(f"expr must depend on {', '.join(map(str, args))} and the parameters only, "
                         f"got {', '.join(sorted(map(str, leftover)))}{hint}")
    target = tuple(entries) if isinstance(expr, sp.MatrixBase) else entries[0]
    return sp.lambdify(list(plain.values()), target, modules=backend, cse=cse)


def plant_rates(params, point="C"):
    """q' = S(q) nu of the plant, scalar: f(phi, v, omega) -> (x', y', phi', theta_R', theta_L')."""
    functions = loop_functions(LoopConfig(plant_point=point), "math")
    values = parameter_values(params)
    return lambda phi_, v_, omega_: functions.rates(phi_, v_, omega_, *values)


# --- the closed loop in the error coordinates (derivations/07, ddmr.stability) ----------------

@functools.lru_cache(maxsize=None)
def linearised_loop_function():
    """A(v_r, omega_r, k1, k2, k3, k4) -> 5x5 array: ddmr.control.linearised_loop(), the closed
    loop linearised at eps = 0 (arguments: ddmr.codegen.LINEARISED_ARGS), generated with the
    loop's functions (numpy)."""
    return codegen.functions(LoopConfig(), "numpy", roles=["linearised_loop"])["linearised_loop"]


def error_state_function(expr):
    """expr, a function of the error state ddmr.control.ERROR_STATE = (x_e, y_e, phi_e, e4, e5)
    alone, as a numpy function f(x_e, y_e, phi_e, e4, e5): V2 along a simulated run, say
    (function_of, which names anything else expr holds)."""
    return function_of(ctl.ERROR_STATE, expr)
