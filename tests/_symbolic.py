"""An independent route from the symbolic modules to numbers, for tests only: the law of
ddmr.control, the torque law (11) and the reduced model (10) of ddmr.dynamics lambdified straight
from their expressions with the parameters substituted (no hoisting, no cache, no fused loop), to
hold ddmr.numeric's generated functions against."""
import functools

import sympy as sp

from ddmr import control as ctl
from ddmr import dynamics as dyn
from ddmr.symbols import omega, phi, substitutions, tau_L, tau_R, v, x, y

#: The arguments of law(), in the order of the generated functions' arguments (ddmr.layout's
#: ARGUMENTS), typed here again so that a change of that order fails the comparisons.
ARGS = sp.symbols("x y phi v omega x_r y_r phi_r v_r omega_r v_r_dot omega_r_dot")
_STATE = dict(zip((x, y, phi, v, omega, ctl.x_r, ctl.y_r, ctl.phi_r, ctl.v_r, ctl.omega_r,
                   ctl.v_r_dot, ctl.omega_r_dot), ARGS))
_STATE.update({tau_R: sp.Symbol("tau_R"), tau_L: sp.Symbol("tau_L")})
_V, _OMEGA = _STATE[v], _STATE[omega]


def _lambdify(args, exprs, params):
    values = substitutions(params)
    return sp.lambdify(args, [sp.sympify(e).xreplace(_STATE).xreplace(values) for e in exprs], "math")


@functools.lru_cache(maxsize=None)
def law(params, variant="corrected", error_variant="corrected"):
    """f(*ARGS) -> [u1, u2, x_e, y_e, phi_e, e4, e5]: (14), (20), (27) with `params`' gains."""
    pose = dict(zip((ctl.x_e, ctl.y_e, ctl.phi_e), ctl.error_pose(error_variant)))
    outputs = [*ctl.acceleration_law(variant), ctl.x_e, ctl.y_e, ctl.phi_e, *ctl.velocity_errors()]
    return _lambdify(ARGS, [sp.sympify(o).xreplace(pose) for o in outputs], params)


@functools.lru_cache(maxsize=None)
def torques(params):
    """f(v, omega, u1, u2) -> [tau_R, tau_L]: the torque law (11)."""
    return _lambdify((_V, _OMEGA, dyn.u1, dyn.u2), dyn.torque_law(), params)


@functools.lru_cache(maxsize=None)
def nu_dot(params):
    """f(v, omega, tau_R, tau_L) -> [v', omega']: the reduced model (10)."""
    return _lambdify((_V, _OMEGA, *sp.symbols("tau_R tau_L")), dyn.reduced_model().nu_dot, params)
