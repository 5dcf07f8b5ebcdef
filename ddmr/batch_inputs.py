"""The arguments of ddmr.batch.simulate_batch checked and shaped: the robots' parameters as
numbers or arrays over runs, the initial conditions, the limits, the disturbance and what to
record, with the number of runs they agree on (ValueError naming a bad one)."""
from __future__ import annotations

import dataclasses
import numbers
from collections.abc import Mapping

import numpy as np

from . import control as ctl
from . import numeric
from .checks import check_reference, choice, positive, real
from .closed_loop import STATE_NAMES
from .kinematics import POINTS
from .parameters import TABLE_I, RobotParameters
from .symbols import GAINS, PARAMETERS

__all__ = ["FIELDS", "BATCH_SIGNAL_NAMES", "RECORDABLE", "parameter_arrays", "BatchInputs",
           "checked_inputs"]

#: The fields of RobotParameters, in the order the generated functions take them.
FIELDS = tuple(s.name for s in PARAMETERS + GAINS)


#: Signals a batch records besides the states (a single run's are ddmr.simulation.SIGNAL_NAMES):
#: the controller's outputs (ddmr.control.CONTROL_LAW_OUTPUTS), the commanded torques (11) and the
#: applied torques (after saturation, before the disturbance).
BATCH_SIGNAL_NAMES = ctl.CONTROL_LAW_OUTPUTS + ("tau_R_cmd", "tau_L_cmd", "tau_R", "tau_L")


RECORDABLE = STATE_NAMES + BATCH_SIGNAL_NAMES


def _column(name, value):
    """A float, or a 1-D float array over runs (a length-1 array counts as a float)."""
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number or a 1-D array of numbers, got {value!r}")
    if isinstance(value, numbers.Real):
        return float(value)
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or a 1-D array of numbers, got {value!r}") from None
    if array.ndim == 0:
        return float(array)
    if array.ndim != 1:
        raise ValueError(f"{name} must be a number or a 1-D array over runs, got shape {array.shape}")
    if array.size == 0:
        raise ValueError(f"{name} is empty: a batch needs at least one run")
    return float(array[0]) if array.size == 1 else array


def parameter_arrays(base=TABLE_I, **fields):
    """{field: value} for simulate_batch: the fields of ``base``, those given as arrays over runs.

    Parameters
    ----------
    base : RobotParameters, optional
        The values of the fields not given.
    **fields
        Fields of RobotParameters, each a number or an array over runs.

    Returns
    -------
    dict
        Every field of RobotParameters, in the order FIELDS.

    Raises
    ------
    ValueError
        If base is not a RobotParameters, or a field name is unknown.

    Examples
    --------
    >>> fields = parameter_arrays(TABLE_I, m_a=[10.0, 20.0])
    >>> fields["m_a"], fields["k1"] == TABLE_I.k1
    ([10.0, 20.0], True)
    """
    if not isinstance(base, RobotParameters):
        raise ValueError(f"base must be a RobotParameters, got {base!r}")
    unknown = sorted(set(fields) - set(FIELDS))
    if unknown:
        raise ValueError(f"unknown parameter fields {unknown}; the fields are {FIELDS}")
    return {name: fields.get(name, getattr(base, name)) for name in FIELDS}


def _parameter_columns(name, params):
    """{field: float or array} from a RobotParameters, a sequence of them, or a mapping."""
    if isinstance(params, RobotParameters):
        return {f: float(getattr(params, f)) for f in FIELDS}
    if isinstance(params, Mapping):
        missing, unknown = sorted(set(FIELDS) - set(params)), sorted(set(params) - set(FIELDS))
        if missing or unknown:
            raise ValueError(f"{name} must have exactly the fields {FIELDS}; missing {missing}, "
                             f"unknown {unknown} (see parameter_arrays)")
        columns = {f: _column(f"{name}[{f!r}]", params[f]) for f in FIELDS}
    elif isinstance(params, (list, tuple)):
        if not params:
            raise ValueError(f"{name} is empty: a batch needs at least one run")
        wrong = [i for i, p in enumerate(params) if not isinstance(p, RobotParameters)]
        if wrong:
            raise ValueError(f"{name}[{wrong[0]}] must be a RobotParameters, got {params[wrong[0]]!r}")
        columns = {f: _column(f"{name}[{f!r}]", [getattr(p, f) for p in params]) for f in FIELDS}
    else:
        raise ValueError(f"{name} must be a RobotParameters, a list of them, or a mapping of "
                         f"fields to arrays, got {params!r}")
    for f, value in columns.items():
        real(f"{name}[{f!r}]", value, strict=f != "d")
    return columns


def _batch_size(named_columns, n_runs):
    """The common number of runs of all array inputs; ValueError names mismatched ones."""
    lengths = {label: np.size(value) for label, value in named_columns if np.ndim(value) == 1}
    sizes = sorted(set(lengths.values()))
    if n_runs is not None:
        if isinstance(n_runs, bool) or not isinstance(n_runs, numbers.Integral) or n_runs < 1:
            raise ValueError(f"n_runs must be an integer >= 1, got {n_runs!r}")
        sizes = sorted(set(sizes) | {int(n_runs)})
    if len(sizes) > 1:
        first = {}  # one label per (input, length): "plant_params['m_a']: 3", not every field
        for label, size in lengths.items():
            first.setdefault((label.split("[")[0], size), label)
        shown = ", ".join(f"{label}: {size}" for (_, size), label in first.items())
        raise ValueError(f"array inputs must all have the same number of runs, got {shown}"
                         + (f" and n_runs = {n_runs}" if n_runs is not None else ""))
    return sizes[0] if sizes else 1


def _vector(name, value, size):
    try:
        items = list(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of {size} numbers or arrays, got {value!r}") from None
    if len(items) != size:
        raise ValueError(f"{name} must have {size} entries, got {len(items)}")
    columns = [_column(f"{name}[{i}]", item) for i, item in enumerate(items)]
    for i, c in enumerate(columns):
        real(f"{name}[{i}]", c, low=None)
    return columns


def _disturbance_values(disturbance, t):
    """disturbance(t) checked: two entries, each a number or a 1-D array, all finite.

    Checked at t = 0 and, by _checked_disturbance, at every later call."""
    value = disturbance(t)
    try:
        pair = [np.asarray(component, dtype=float) for component in value]
    except (TypeError, ValueError):
        raise ValueError(f"disturbance must return (tau_dR, tau_dL), got {value!r} at t = {t}") from None
    if len(pair) != 2 or any(c.ndim > 1 for c in pair):
        raise ValueError(f"disturbance must return (tau_dR, tau_dL), each a number or a 1-D array "
                         f"over runs, got {value!r} at t = {t}")
    for name, c in zip(("tau_dR", "tau_dL"), pair):
        real(f"disturbance {name} at t = {t}", c, low=None)
    return pair


def _checked_disturbance(disturbance):
    """disturbance wrapped so that every call is checked like the first, with the same shapes."""
    shapes = [np.shape(c) for c in _disturbance_values(disturbance, 0.0)]

    def checked(t):
        pair = _disturbance_values(disturbance, t)
        if [np.shape(c) for c in pair] != shapes:
            raise ValueError(f"disturbance changed shape at t = {t:g}: {[np.shape(c) for c in pair]} "
                             f"instead of {shapes} at t = 0")
        return pair
    return checked


@dataclasses.dataclass(frozen=True)
class BatchInputs:
    """simulate_batch's arguments, checked: parameter columns, initial conditions, limits."""

    plant: dict
    controller: dict
    pose: list
    velocity: list
    ref_pose: list
    limit: object
    record: tuple
    disturbance_at: object
    n: int


def checked_inputs(plant_params, controller_params, reference, t_final, step, output_step, method,
                   methods, pose0, velocity0, reference_pose0, plant_point, law, error_pose,
                   torque_limit, disturbance, n_runs, record, state_limit):
    """Every argument of simulate_batch checked (ValueError naming it), as BatchInputs."""
    plant = _parameter_columns("plant_params", plant_params)
    controller = plant if controller_params is None else _parameter_columns("controller_params",
                                                                           controller_params)
    choice("plant_point", plant_point, POINTS)
    choice("law", law, numeric.LAWS)
    choice("error_pose", error_pose, ctl.VARIANTS)
    choice("method", method, methods)
    if law == "point_A":
        real("controller_params['d'] (the point-A law needs d > 0)", controller["d"])
        if error_pose != "corrected":
            raise ValueError(f"error_pose must be 'corrected' for law 'point_A', got {error_pose!r}")
    check_reference(reference)
    for name, value in (("t_final", t_final), ("step", step), ("output_step", output_step),
                        ("state_limit", state_limit)):
        positive(name, value)
    pose = _vector("pose0", pose0, 3)
    velocity = _vector("velocity0", velocity0, 2)
    ref_pose = _vector("reference_pose0", reference_pose0, 3)
    limit = None
    if torque_limit is not None:
        limit = _column("torque_limit", torque_limit)
        real("torque_limit", limit, allow_inf=True)
        if np.all(np.isinf(limit)):
            limit = None
    record = (record,) if isinstance(record, str) else tuple(record)
    unknown = [r for r in record if r not in RECORDABLE]
    if unknown:
        raise ValueError(f"record must name items of {RECORDABLE}, got {unknown}")

    named = ([(f"plant_params[{f!r}]", c) for f, c in plant.items()]
             + [(f"controller_params[{f!r}]", c) for f, c in controller.items()]
             + [(f"pose0[{i}]", c) for i, c in enumerate(pose)]
             + [(f"velocity0[{i}]", c) for i, c in enumerate(velocity)]
             + [(f"reference_pose0[{i}]", c) for i, c in enumerate(ref_pose)]
             + ([("torque_limit", limit)] if limit is not None else []))
    disturbance_at = None
    if disturbance is not None:
        if not callable(disturbance):
            raise ValueError(f"disturbance must be None or callable t -> (tau_dR, tau_dL), "
                             f"got {disturbance!r}")
        named += [(f"disturbance(0)[{i}]", _column(f"disturbance(0)[{i}]", c))
                  for i, c in enumerate(_disturbance_values(disturbance, 0.0))]
        disturbance_at = _checked_disturbance(disturbance)
    return BatchInputs(plant, controller, pose, velocity, ref_pose, limit, record, disturbance_at,
                   _batch_size(named, n_runs))

