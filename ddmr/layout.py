"""The closed loop's layout, stated once: the names of its state, of a reference's values and of
the generated functions' arguments and outputs, in order, and the positions derived from them.

Every other module of ddmr reads a state, an argument vector or a reference's values through the
names and pickers here, never by position (tests/test_layout.py scans ddmr for it).  Here too:
the one check of a reference's values, the error a run stops with (SimulationError), the bound
beyond which a state counts as blown up, and the seam every integrator's initial state passes
through (perturbed).

A reference is a callable of t returning the sequence (v_r, omega_r, v_r', omega_r'), in the
order of REFERENCE_VALUES: a tuple (as ddmr.scenario.paper_reference returns), a list, a 1-D
array or a ReferenceValues.  Each value it returns is checked and read as a ReferenceValues, by
name; a mapping, a set or anything but 4 finite numbers is refused, naming what it returned.
"""
from __future__ import annotations

import collections
import math
import numbers
import operator
from collections.abc import Mapping, Sequence
from math import isfinite

import numpy as np

from .checks import real

__all__ = ["POSE", "VELOCITY", "WHEEL_ANGLES", "REFERENCE_POSE", "ROBOT_STATE", "KINEMATIC",
           "STATE_NAMES",
           "REFERENCE_VALUES", "ARGUMENTS", "LAW_OUTPUTS", "RATE_OUTPUTS", "TORQUE_OUTPUTS",
           "STAGE_OUTPUTS", "STAGE", "RATES", "LAW", "TORQUES", "SIGNAL_NAMES", "INDEX",
           "positions", "picker", "joined", "arguments", "ReferenceValues", "check_reference",
           "reference_at", "STATE_LIMIT", "SimulationError", "describe", "check_start",
           "perturb_starts", "perturbed"]

# --- the names, in order ------------------------------------------------------------------------

#: The tracked point's pose (m, m, rad) ...
POSE = ("x", "y", "phi")
#: ... its velocities nu (m/s, rad/s) ...
VELOCITY = ("v", "omega")
#: ... and the wheel angles (rad): the robot's state.
WHEEL_ANGLES = ("theta_R", "theta_L")
#: The reference's pose, integrated beside the robot's (the reference is a unicycle).
REFERENCE_POSE = ("x_r", "y_r", "phi_r")
#: The robot's state, in order.
ROBOT_STATE = POSE + VELOCITY + WHEEL_ANGLES
#: The entries whose rates the kinematics give, q' = S nu: the pose and the wheel angles.
KINEMATIC = POSE + WHEEL_ANGLES
#: The closed loop's state, in the order every integrator holds it.
STATE_NAMES = ROBOT_STATE + REFERENCE_POSE
#: What a reference returns at a time t, in this order: v_r, omega_r and their rates.
REFERENCE_VALUES = ("v_r", "omega_r", "v_r_dot", "omega_r_dot")
#: The arguments every generated function of the loop takes first: the state the law reads (the
#: wheel angles are not read) and the reference's values.
ARGUMENTS = POSE + VELOCITY + REFERENCE_POSE + REFERENCE_VALUES

#: The outputs of the law ((27), or the point-A law): u = nu', the error pose (14) and the
#: velocity errors (20).
LAW_OUTPUTS = ("u1", "u2", "x_e", "y_e", "phi_e", "e4", "e5")
#: The first group of the generated stage function's outputs: the plant's kinematic rates
#: q' = S nu (of the pose and the wheel angles) ...
RATE_OUTPUTS = tuple(f"{name}_dot" for name in KINEMATIC)
#: ... then the law's (LAW_OUTPUTS), then the torques (11) the law commands.
TORQUE_OUTPUTS = ("tau_R_cmd", "tau_L_cmd")
#: The stage function's outputs, in order.
STAGE_OUTPUTS = RATE_OUTPUTS + LAW_OUTPUTS + TORQUE_OUTPUTS
#: Where each output of the stage function is (STAGE[name]) ...
STAGE = {name: i for i, name in enumerate(STAGE_OUTPUTS)}
#: ... its kinematic rates as a slice of its outputs ...
RATES = slice(0, len(RATE_OUTPUTS))
#: ... the law's ...
LAW = slice(RATES.stop, RATES.stop + len(LAW_OUTPUTS))
#: ... and the commanded torques.
TORQUES = slice(LAW.stop, len(STAGE_OUTPUTS))

#: The signals of a run (ddmr.simulation.Simulation), computed with the right-hand side's own
#: functions: the law's input u, the torques applied, the errors and the reference's velocities.
SIGNAL_NAMES = ("u1", "u2", "tau_R", "tau_L", "x_e", "y_e", "phi_e", "e4", "e5", "v_r", "omega_r")


#: Where each entry of the state is in a state vector (or the row of an array of states).
INDEX = {name: i for i, name in enumerate(STATE_NAMES)}


def positions(names, within=STATE_NAMES):
    """The positions of `names` in a vector laid out as `within` (a list, for fancy indexing)."""
    return [within.index(name) for name in names]


def picker(names, within=STATE_NAMES):
    """A function that takes the entries `names` (in that order) from a vector laid out as
    `within`, as a tuple: operator.itemgetter at the names' positions.

    Parameters
    ----------
    names : sequence of str
        The entries wanted, each a name of `within`.
    within : sequence of str
        The layout of the vectors it is given (STATE_NAMES, ROBOT_STATE, ...).

    Returns
    -------
    callable
        vector -> tuple of entries (rows of an array laid out so, as well as numbers).

    Examples
    --------
    >>> picker(("phi_r", "x"), STATE_NAMES)(range(10))
    (9, 0)
    """
    where = positions(names, within)
    if len(where) == 1:
        (i,) = where
        return lambda vector: (vector[i],)
    return operator.itemgetter(*where)


def joined(robot, reference_pose):
    """The state (STATE_NAMES order) from its two blocks, the robot's (ROBOT_STATE order) and the
    reference's pose (REFERENCE_POSE order): numbers, or rows of arrays (ddmr.batch holds the
    blocks apart, so that a reference pose shared by every run is one column)."""
    return tuple(robot) + tuple(reference_pose)


_state_arguments = picker([name for name in ARGUMENTS if name in STATE_NAMES])


def arguments(state, values):
    """The leading arguments of the generated functions (ARGUMENTS) from a state (STATE_NAMES
    order: numbers, or rows of arrays) and a reference's values (REFERENCE_VALUES order).

    Examples
    --------
    >>> arguments(range(10), ReferenceValues(2.0, 1.0, 0.0, 0.0))
    (0, 1, 2, 3, 4, 7, 8, 9, 2.0, 1.0, 0.0, 0.0)
    """
    return _state_arguments(state) + values   # a ReferenceValues is a tuple


# --- the reference's values ---------------------------------------------------------------------

#: A reference's values at one time, by name (REFERENCE_VALUES).
ReferenceValues = collections.namedtuple("ReferenceValues", REFERENCE_VALUES)
_REFERENCE_TEXT = "(v_r, omega_r, v_r', omega_r')"


def _reference_problem(value):
    """What is wrong with value as a reference's values ("" if nothing): it must be a sequence
    (not a mapping, a set or a string) of 4 finite real numbers, in the order REFERENCE_VALUES."""
    if isinstance(value, Mapping):
        return f"a mapping ({value!r}), values by key"
    array = isinstance(value, np.ndarray)
    if (array and value.ndim != 1) or not (array or isinstance(value, Sequence)) \
            or isinstance(value, (str, bytes)):  # a set, a number, a generator: no order
        return f"{value!r}, not a sequence"
    if len(value) != len(REFERENCE_VALUES):
        return f"{len(value)} values ({value!r})"
    if not all(isinstance(item, numbers.Real) and not isinstance(item, bool) and math.isfinite(item)
               for item in value):
        return f"{tuple(value)!r}, with a value that is not a finite number"
    return ""


def check_reference(reference, t=0.0):
    """A reference's values at t, if it is callable and returns 4 finite numbers there.

    Parameters
    ----------
    reference : callable
        t -> (v_r, omega_r, v_r', omega_r'), such as ddmr.scenario.paper_reference.
    t : float, optional
        The time it is called at (s); default 0.

    Returns
    -------
    ReferenceValues
        The values at t, as floats.

    Raises
    ------
    ValueError
        If reference is not callable, or does not return 4 finite numbers at t (a mapping is
        refused as one).

    Examples
    --------
    >>> check_reference(lambda t: (2, 2, 0, 1))
    ReferenceValues(v_r=2.0, omega_r=2.0, v_r_dot=0.0, omega_r_dot=1.0)
    >>> check_reference(lambda t: {"v_r": 2, "omega_r": 2, "v_r_dot": 0, "omega_r_dot": 1})
    Traceback (most recent call last):
    ...
    ValueError: reference must return 4 finite numbers (v_r, omega_r, v_r', omega_r'), in that order, got a mapping ({'v_r': 2, 'omega_r': 2, 'v_r_dot': 0, 'omega_r_dot': 1}), values by key, at t = 0.0
    """
    if not callable(reference):
        raise ValueError(f"reference must be callable t -> {_REFERENCE_TEXT}, got {reference!r}")
    value = reference(t)
    if _four_floats(value):   # the common case, fast (ddmr.batch checks every stage's value)
        return tuple.__new__(ReferenceValues, value)
    problem = _reference_problem(value)
    if problem:
        raise ValueError(f"reference must return 4 finite numbers {_REFERENCE_TEXT}, in that "
                         f"order, got {problem}, at t = {t}")
    return ReferenceValues._make(float(item) for item in value)


def _four_floats(value):
    """Whether value is a tuple of 4 finite floats (what paper_reference returns): the fast check
    of the common case; anything else goes through _reference_problem."""
    if type(value) is not tuple or len(value) != 4:
        return False
    v_r, omega_r, v_r_dot, omega_r_dot = value
    return (type(v_r) is float and type(omega_r) is float and type(v_r_dot) is float
            and type(omega_r_dot) is float and isfinite(v_r) and isfinite(omega_r)
            and isfinite(v_r_dot) and isfinite(omega_r_dot))


def reference_at(reference, t, state):
    """reference(t) during a run in `state` (STATE_NAMES order), as ReferenceValues; a value that
    is not 4 finite numbers stops the run with a SimulationError naming t and the value."""
    value = reference(t)
    if _four_floats(value):   # the common case, fast
        return tuple.__new__(ReferenceValues, value)
    problem = _reference_problem(value)
    if problem:
        raise SimulationError(describe(t, state, f"the reference returned {problem} (it must "
                                                 f"return 4 finite numbers {_REFERENCE_TEXT})"))
    return ReferenceValues._make(value)


# --- a run that stops -----------------------------------------------------------------------------

#: A state whose magnitude exceeds this counts as a blown-up run (SI units; a 10 s run of the
#: paper's scenario stays below 10^3).  Raise it for very long horizons.
STATE_LIMIT = 1e6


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
    ddmr.layout.SimulationError: run stopped at t = ... s: the reference returned (nan...
    """


def describe(t, state, what):
    """Why a run stopped at time t in `state` (STATE_NAMES order), naming its largest state."""
    name, value = max(zip(STATE_NAMES, state),
                      key=lambda pair: abs(pair[1]) if math.isfinite(pair[1]) else math.inf)
    return f"run stopped at t = {t:.6g} s: {what} (largest state {name} = {value:.6g})"


def check_start(states, state_limit):
    """Refuse initial states beyond state_limit, naming the first run that starts there (if
    there are several) and its largest entry.

    Parameters
    ----------
    states : array_like
        The initial states, shape (10,) for one run or (10, n_runs), STATE_NAMES order.
    state_limit : float
        The bound (> 0).

    Raises
    ------
    ValueError
        If an entry of magnitude above state_limit is found.
    """
    states = np.asarray(states, dtype=float)
    columns = states.reshape(len(STATE_NAMES), -1)
    beyond = np.abs(columns).max(axis=0) > state_limit
    if beyond.any():
        i = int(np.flatnonzero(beyond)[0])
        j = int(np.argmax(np.abs(columns[:, i])))
        which = "the initial state exceeds" if states.ndim == 1 else f"run {i} starts beyond"
        raise ValueError(f"{which} state_limit = {state_limit:g}: {STATE_NAMES[j]} = "
                         f"{columns[j, i]:g} (raise state_limit, or start nearer the origin)")


# --- the seam every initial state passes through -------------------------------------------------

_perturbation = {"size": 0.0}


def perturb_starts(size):
    """Move every integrator's initial state by the relative `size` from now on (0: as given).

    The perturbation sweep's stand-in for another CPU's last bits (CONTRIBUTING, "Results on
    every machine"): the test run calls it in each notebook's kernel from an IPython start-up
    file it installs (conftest.py's --perturb option); nothing in ddmr calls it, and no
    environment variable sets it.

    Parameters
    ----------
    size : float
        0, or a relative size in (0, 1e-6], such as 1e-12.

    Raises
    ------
    ValueError
        If size is neither 0 nor in (0, 1e-6].

    Examples
    --------
    >>> perturb_starts(1e-12)
    >>> moved = perturbed((0.0, 0.5))
    >>> perturb_starts(0)
    >>> [f"{new - old:.2g}" for new, old in zip(moved, (0.0, 0.5))], perturbed((0.0, 0.5))
    (['1e-12', '-1.1e-12'], (0.0, 0.5))
    """
    size = real("size", size, strict=False, arrays=False)
    if size > 1e-6:
        raise ValueError(f"size must be 0 or a relative size in (0, 1e-6], such as 1e-12, got {size!r}")
    _perturbation["size"] = size


def perturbed(values):
    """values, moved by the size perturb_starts() set (unchanged while it is 0, the default).

    Component k moves by ``size * max(abs(value), 1) * (-1)**k * (1 + k/10)``, in SI units, so
    that zeros move too and no two components move alike.  Every integrator passes its initial
    state through here (simulate, simulate_sampled, simulate_batch, ddmr.stability's monodromy,
    ddmr.contact_model's Robot).

    Parameters
    ----------
    values : tuple or list
        The initial state: numbers, or arrays of them.

    Returns
    -------
    tuple or list
        values unchanged when the size is 0; else the moved values (a tuple of floats for a
        tuple, a list of arrays for a list).
    """
    size = _perturbation["size"]
    if not size:
        return values
    moved = [np.asarray(v, dtype=float) + size * np.maximum(np.abs(v), 1.0) * (-1) ** k * (1 + k / 10)
             for k, v in enumerate(values)]
    return tuple(float(v) for v in moved) if isinstance(values, tuple) else moved
