"""The closed loop's expressions in the plain symbols the generated functions take, and the
order of their arguments and outputs.

ddmr's symbolic model and law (ddmr.dynamics, ddmr.kinematics, ddmr.control,
ddmr.point_a_control) with the state and the reference as plain symbols (ARGS), the
parameter-only coefficients of (10) and (11) hoisted out, and `definitions`: the arguments and
expressions of every function of one configuration.  ddmr.numeric turns them into functions.
"""
from __future__ import annotations

import functools
import typing

import sympy as sp

from . import control as ctl
from . import dynamics as dyn
from . import kinematics as kin
from . import point_a_control as pac
from .checks import choice
from .symbols import GAINS, PARAMETERS, omega, phi, tau_L, tau_R, u1, u2, v, x, y

__all__ = ["LAWS", "ARGS", "RATE_OUTPUTS", "TORQUE_OUTPUTS", "STAGE_OUTPUTS", "STAGE", "RATES",
           "LAW", "TORQUES", "Arguments", "stage_arguments", "to_plain", "law_expressions",
           "torque_expressions", "kinematic_expressions", "dynamics_expressions",
           "reference_expressions", "finite_difference_expressions", "definitions",
           "definition_names"]

#: The laws: ddmr.control's variants of (27), or the point-A law (ddmr.point_a_control).
LAWS = (*ctl.VARIANTS, "point_A")

#: The plain symbols every generated function takes first (ddmr.control.CONTROL_LAW_ARGS).  The
#: argument lists below reuse them (a Symbol is its name): phi, v, omega, phi_r, v_r, omega_r.
ARGS = sp.symbols(ctl.CONTROL_LAW_ARGS)
_NU_ARGS = (ARGS[3], ARGS[4], *sp.symbols("tau_R tau_L"))
_REF_ARGS = ARGS[7:10]
_RATE_ARGS = ARGS[2:5]
_U = (u1, u2)
_FD_ARGS = sp.symbols("x_e y_e phi_e xdot_e ydot_e phidot_e v omega v_r omega_r v_r_dot omega_r_dot")
#: The plant's own parameters (they may differ from the controller's in ddmr.batch).
_PLANT = tuple(sp.Symbol(f"plant_{s.name}", positive=True) for s in PARAMETERS)
#: The outputs of `stage`, in three groups: the plant's kinematic rates q' = S nu, the law
#: (ddmr.control.CONTROL_LAW_OUTPUTS) and the torques (11) it commands.
RATE_OUTPUTS = ("x_dot", "y_dot", "phi_dot", "theta_R_dot", "theta_L_dot")
TORQUE_OUTPUTS = ("tau_R_cmd", "tau_L_cmd")
STAGE_OUTPUTS = RATE_OUTPUTS + ctl.CONTROL_LAW_OUTPUTS + TORQUE_OUTPUTS
#: Where each output of `stage` is (STAGE[name]), and the three groups as slices of its outputs.
STAGE = {name: i for i, name in enumerate(STAGE_OUTPUTS)}
RATES = slice(0, len(RATE_OUTPUTS))
LAW = slice(RATES.stop, RATES.stop + len(ctl.CONTROL_LAW_OUTPUTS))
TORQUES = slice(LAW.stop, len(STAGE_OUTPUTS))


class Arguments(typing.NamedTuple):
    """What one robot gives the generated functions after their state arguments."""

    #: stage() after ARGS, and field() after ARGS and before `nu` (stage_arguments' order)
    stage: tuple
    #: nu_dot() after (v, omega, tau_R, tau_L), and field() last: the plant's coefficients of (10)
    nu: tuple
    #: torques() after (u1, u2, v, omega): the controller's coefficients of (11)
    torque: tuple
    #: rates() after (phi, v, omega): the plant's parameters
    plant: tuple


def stage_arguments(parameters, gains, torque, plant):
    """The order of stage()'s arguments after ARGS, for its symbols and for a robot's values."""
    return (*parameters, *gains, *torque, *plant)


def to_plain(expr):
    """Replace the dynamicsymbols of the state and the reference by the plain symbols ARGS."""
    functions = dict(zip((x, y, phi, v, omega, ctl.x_r, ctl.y_r, ctl.phi_r, ctl.v_r, ctl.omega_r),
                         ARGS))
    functions.update({ctl.v_r_dot: ARGS[10], ctl.omega_r_dot: ARGS[11]})
    return sp.sympify(expr).xreplace(functions)


@functools.lru_cache(maxsize=None)
def law_expressions(law="corrected", error_pose="corrected"):
    """The law's outputs (ddmr.control.CONTROL_LAW_OUTPUTS) in ARGS, the parameters and gains.

    ddmr.control.acceleration_law(law) with the error pose of (14), or ddmr.point_a_control for
    law="point_A".  sin and cos of phi_e = phi_r - phi are expanded into those of phi and phi_r.
    """
    choice("law", law, LAWS)
    choice("error_pose", error_pose, ctl.VARIANTS)
    if law == "point_A":
        if error_pose != "corrected":
            raise ValueError(f"error_pose must be 'corrected' for law 'point_A', got {error_pose!r}")
        outputs = list(pac.symbolic_outputs())
    else:
        e4, e5 = ctl.velocity_errors()
        pose = dict(zip((ctl.x_e, ctl.y_e, ctl.phi_e), ctl.error_pose(error_pose)))
        outputs = [sp.expand_trig(sp.sympify(o).xreplace(pose))
                   for o in (*ctl.acceleration_law(law), ctl.x_e, ctl.y_e, ctl.phi_e, e4, e5)]
    return tuple(to_plain(e) for e in outputs)


@functools.lru_cache(maxsize=None)
def torque_expressions():
    """[tau_R, tau_L] of the torque law (11) (ddmr.dynamics.torque_law()) in u1, u2, v, omega."""
    return tuple(to_plain(e) for e in dyn.torque_law())


@functools.lru_cache(maxsize=None)
def kinematic_expressions(point="C"):
    """[x', y', phi', theta_R', theta_L'] of the plant, from ddmr.kinematics.velocity_map(point)."""
    choice("plant_point", point, kin.POINTS)
    rates = sp.Matrix(kin.velocity_map(point)) * sp.Matrix(kin.nu_vector())
    return tuple(to_plain(r) for r in rates)


@functools.lru_cache(maxsize=None)
def dynamics_expressions():
    """[v', omega'] from ddmr.dynamics.reduced_model() (the paper's (10); the same about A and C)."""
    plain = dict(zip((v, omega, tau_R, tau_L), _NU_ARGS))
    return tuple(sp.sympify(e).xreplace(plain) for e in dyn.reduced_model().nu_dot)


@functools.lru_cache(maxsize=None)
def reference_expressions():
    """[x_r', y_r', phi_r']: the reference is a unicycle (ddmr.kinematics' map for point C)."""
    rates = (sp.Matrix(kin.base_velocity_map("C")) * sp.Matrix(kin.nu_vector()))
    return tuple(rates.xreplace(dict(zip((phi, v, omega), _REF_ARGS))))


def finite_difference_expressions(law):
    """(u1, u2) of ddmr.control.finite_difference_law in the plain symbols _FD_ARGS and the gains."""
    source = (ctl.x_e, ctl.y_e, ctl.phi_e, ctl.XE_DOT, ctl.YE_DOT, ctl.PHIE_DOT, v, omega, ctl.v_r,
              ctl.omega_r, ctl.v_r_dot, ctl.omega_r_dot)
    plain = dict(zip(source, _FD_ARGS))
    return tuple(u.xreplace(plain) for u in ctl.finite_difference_law(law))


def _hoist(exprs, variables, prefix):
    """Write each expression, a polynomial in `variables`, as sum(c_i * monomial_i).

    Returns (expressions in fresh symbols c_i, the symbols, the c_i as functions of the
    parameters): the c_i are evaluated once per robot, and each monomial costs one operation.
    """
    coefficients, rewritten = {}, []
    for expr in exprs:
        terms = []
        for powers, coefficient in sp.Poly(sp.expand(expr), *variables).terms():
            c = coefficients.setdefault(sp.factor(coefficient),
                                        sp.Symbol(f"{prefix}{len(coefficients)}"))
            terms.append(c * sp.Mul(*(g**p for g, p in zip(variables, powers))))
        rewritten.append(sp.Add(*terms))
    return rewritten, tuple(coefficients.values()), tuple(coefficients)


def definitions(law, error_pose, point, backend):
    """{name: (arguments, expressions)} of every function of one configuration."""
    torques, tau_symbols, tau_coefficients = _hoist(torque_expressions(), (*_U, *ARGS[3:5]), "c_tau")
    rates, nu_symbols, nu_coefficients = _hoist(dynamics_expressions(), _NU_ARGS, "c_nu")
    law_outputs = law_expressions(law, error_pose)
    u = dict(zip(_U, law_outputs[:2]))
    to_plant = dict(zip(PARAMETERS, _PLANT))
    kinematics = [e.xreplace(to_plant) for e in kinematic_expressions(point)]
    stage_args = ARGS + stage_arguments(PARAMETERS, GAINS, tau_symbols, _PLANT)
    commanded = [e.xreplace(u) for e in torques]
    stage = [*kinematics, *law_outputs, *commanded]
    if len(stage) != len(STAGE_OUTPUTS):  # a guard: STAGE, RATES, LAW, TORQUES name these
        raise RuntimeError(f"stage has {len(stage)} outputs, STAGE_OUTPUTS {len(STAGE_OUTPUTS)}")
    defs = {
        "stage": (stage_args, stage),
        "torques": ((*_U, *ARGS[3:5], *tau_symbols), torques),
        "rates": (_RATE_ARGS + _PLANT, kinematics),
        "nu_dot": (_NU_ARGS + nu_symbols, rates),
        "reference_rates": (_REF_ARGS, reference_expressions()),
        "torque_coefficients": (PARAMETERS, tau_coefficients),
        "dynamics_coefficients": (PARAMETERS, nu_coefficients),
    }
    if backend == "math" and law != "point_A":
        nu_dot = [e.xreplace(dict(zip(_NU_ARGS[2:], commanded))) for e in rates]
        defs["field"] = (stage_args + nu_symbols,
                         [*kinematics[:3], *nu_dot, *kinematics[3:], *reference_expressions()])
        defs["fd_law"] = (_FD_ARGS + GAINS, finite_difference_expressions(law))
    return defs




def definition_names(law, backend):
    """The names of the functions `definitions` gives one configuration, in its order."""
    names = ["stage", "torques", "rates", "nu_dot", "reference_rates", "torque_coefficients",
             "dynamics_coefficients"]
    if backend == "math" and law != "point_A":
        names += ["field", "fd_law"]
    return names
