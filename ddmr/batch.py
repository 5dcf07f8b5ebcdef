"""Many closed loops at once: a fixed-step explicit Runge-Kutta method (ddmr.tableaus) over numpy
arrays of runs, one evaluation of the right-hand side advancing every run.

The loop is ddmr.simulation's, from the same generated functions (ddmr.numeric), with the robot
parameters and gains as arguments, so that each run can have its own plant, controller, torque
limit, torque disturbance and start: every input given as an array over runs gives each run its
own value, and the number of runs is the length those arrays share.  A torque disturbance tau_d
of (7) enters the reduced model (10) as S^T tau_d, which the plant sees as the wheel torques
tau - B_nu^-1 S^T tau_d (extensions/04_disturbances.ipynb derives this).  A run whose state
becomes non-finite or exceeds the state limit is frozen and reported; the others go on.
ddmr.metrics.settle_time(result) gives each run's settling time.
"""
from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping

import numpy as np

from . import numeric, tableaus
from .checks import choice, column, of_type, positive, real
from .codegen import KERNEL_SIGNALS, LINEARISED_ARGS, LoopConfig
from .control import wrap_angle
from .layout import (KINEMATIC, LAW_OUTPUTS, RATES, REFERENCE_POSE, REFERENCE_VALUES,
                     ROBOT_STATE, STAGE, STATE_LIMIT, STATE_NAMES, TORQUE_OUTPUTS, TORQUES,
                     VELOCITY, arguments, check_reference, check_start, joined, positions)
from .parameters import TABLE_I, RobotParameters, robot_parameters
from .scenario import T_FINAL, Start, paper_reference
from .simulation import MAX_OUTPUT_POINTS
from .symbols import GAINS, PARAMETERS

__all__ = ["FIELDS", "BATCH_SIGNAL_NAMES", "RECORDABLE", "ENGINES", "FixedStep", "Torques",
           "parameter_arrays", "BatchResult", "simulate_batch", "STEP_FRACTION", "step_limit",
           "WORK_BYTES_PER_RUN", "memory_limit"]

#: The fields of RobotParameters, in the order the generated functions take them.
FIELDS = tuple(s.name for s in PARAMETERS + GAINS)
#: Signals a batch records besides the states (a single run's are ddmr.layout.SIGNAL_NAMES): the
#: controller's outputs (ddmr.layout.LAW_OUTPUTS), the commanded torques (11) and the applied
#: torques (after saturation, before the disturbance).
BATCH_SIGNAL_NAMES = LAW_OUTPUTS + TORQUE_OUTPUTS + ("tau_R", "tau_L")
#: What simulate_batch can record on its output grid (all by default).
RECORDABLE = STATE_NAMES + BATCH_SIGNAL_NAMES
#: How a batch is computed (FixedStep.engine): NumPy over all runs, or the compiled kernel.
ENGINES = ("numpy", "compiled")


# --- the options ----------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class FixedStep:
    """How simulate_batch integrates: an explicit Runge-Kutta tableau at a fixed step.

    A batch costs its number of right-hand-side evaluations, so the default is a high-order
    formula at a large step: DOP853's 12-stage tableau at 0.02 s (6000 stages for 10 s).  On the
    main scenario it agrees with ddmr.simulation.simulate to better than 1e-7 in every state
    (tests/test_batch.py).

    Attributes
    ----------
    tableau : {"DOP853", "RK4"}
        A key of ddmr.tableaus.TABLEAUS.
    step, output_step : float
        The integration step and the output grid step (s), > 0; both are shortened so that
        t_final is a whole number of output steps and an output step a whole number of steps.
        A run whose gains need a smaller step (step_limit) is flagged in BatchResult.too_coarse
        and given NaN for its numbers: beyond that limit it would come back plausible and
        wrong, or diverge.
    state_limit : float
        A run whose state becomes non-finite or exceeds this magnitude is frozen and flagged in
        BatchResult.diverged; the others go on.
    engine : {"numpy", "compiled"}
        "numpy": every stage one call of the generated NumPy functions over all runs.
        "compiled": the same method over the same generated expressions, compiled by Numba
        (ddmr.kernel), run by run on every core; where it is unavailable (Numba not installed,
        ddmr's sources not those of ddmr/generated.py, a torque disturbance) the NumPy path runs
        and BatchResult.engine and settings["fallback"] say so.  The first compiled batch of a
        configuration compiles it (seconds; then from Numba's cache).

    Raises
    ------
    ValueError
        Naming the field, if a value is out of its range.
    """

    tableau: str = "DOP853"
    step: float = 0.02
    output_step: float = 0.02
    state_limit: float = STATE_LIMIT
    engine: str = "numpy"

    def __post_init__(self):
        choice("engine", self.engine, ENGINES)
        if self.tableau not in tableaus.TABLEAUS:
            raise ValueError(f"tableau must be one of {tuple(tableaus.TABLEAUS)}, got {self.tableau!r}")
        for name in ("step", "output_step", "state_limit"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))


@dataclasses.dataclass(frozen=True)
class Torques:
    """How the commanded torques (11) reach the plant's wheels: clipped to [-limit, limit], then
    less a disturbance tau_d of (7) on the wheels.

    Attributes
    ----------
    limit : None, float or array over runs
        The torque limit (N m), > 0 (inf allowed); None: no clipping.
    disturbance : None or callable
        t -> (tau_dR, tau_dL), numbers or arrays over runs (N m): the plant gets tau - tau_d.
        Checked at t = 0 when the batch starts and at every call after.

    Raises
    ------
    ValueError
        If limit is not a number > 0 or an array of them, or disturbance is not callable.
    """

    limit: object = None
    disturbance: object = None

    def __post_init__(self):
        if self.limit is not None:
            limit = real("torque limit", column("torque limit", self.limit), allow_inf=True)
            object.__setattr__(self, "limit", None if np.all(np.isinf(limit)) else limit)
        if self.disturbance is not None and not callable(self.disturbance):
            raise ValueError(f"disturbance must be None or callable t -> (tau_dR, tau_dL), "
                             f"got {self.disturbance!r}")


# --- the robots, as numbers or arrays over runs -----------------------------------------------------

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
    TypeError
        If base is not a RobotParameters.
    ValueError
        If a field name is unknown.

    Examples
    --------
    >>> fields = parameter_arrays(TABLE_I, m_a=[10.0, 20.0])
    >>> fields["m_a"], fields["k1"] == TABLE_I.k1
    ([10.0, 20.0], True)
    """
    robot_parameters("base", base)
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
        columns = {f: column(f"{name}[{f!r}]", params[f]) for f in FIELDS}
    elif isinstance(params, (list, tuple)):
        if not params:
            raise ValueError(f"{name} is empty: a batch needs at least one run")
        for i, p in enumerate(params):
            robot_parameters(f"{name}[{i}]", p)
        columns = {f: column(f"{name}[{f!r}]", [getattr(p, f) for p in params]) for f in FIELDS}
    else:
        raise TypeError(f"{name} must be a RobotParameters, a list of them, or a mapping of "
                        f"fields to arrays (parameter_arrays), got {params!r}")
    for f, value in columns.items():
        real(f"{name}[{f!r}]", value, strict=f != "d")
    return columns


def _batch_size(named_columns):
    """The common number of runs of all array inputs (1 if none); ValueError names mismatched
    ones."""
    lengths = {label: np.size(value) for label, value in named_columns if np.ndim(value) == 1}
    sizes = sorted(set(lengths.values()))
    if len(sizes) > 1:
        first = {}  # one label per (input, length): "plant_params['m_a']: 3", not every field
        for label, size in lengths.items():
            first.setdefault((label.split("[")[0], size), label)
        shown = ", ".join(f"{label}: {size}" for (_, size), label in first.items())
        raise ValueError(f"array inputs must all have the same number of runs, got {shown}")
    return sizes[0] if sizes else 1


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
class _Inputs:
    """simulate_batch's arguments, checked: parameter columns, the start, limits, the batch size."""

    plant: dict
    controller: dict
    limit: object
    record: tuple
    disturbance_at: object
    n: int


def _checked_inputs(plant_params, controller_params, reference, t_final, start, loop, torques,
                    record, solver):
    """Every argument of simulate_batch checked (TypeError for a wrong type, ValueError naming a
    bad value), as _Inputs."""
    plant = _parameter_columns("plant_params", plant_params)
    controller = plant if controller_params is None else _parameter_columns("controller_params",
                                                                           controller_params)
    check_reference(reference)
    positive("t_final", t_final)
    of_type("start", start, Start, "such as Start(pose=([0.0, 0.1], 0.0, 0.0))")
    of_type("loop", loop, LoopConfig, "such as LoopConfig(law='point_A')")
    of_type("torques", torques, Torques, "such as Torques(limit=2.0)")
    of_type("solver", solver, FixedStep, "such as FixedStep(step=0.01)")
    record = (record,) if isinstance(record, str) else tuple(record)
    unknown = [r for r in record if r not in RECORDABLE]
    if unknown:
        raise ValueError(f"record must name items of {RECORDABLE}, got {unknown}")

    named = ([(f"plant_params[{f!r}]", c) for f, c in plant.items()]
             + [(f"controller_params[{f!r}]", c) for f, c in controller.items()]
             + [(f"start.{field}", c) for field in ("pose", "velocity", "reference_pose")
                for c in getattr(start, field)]
             + ([("torques.limit", torques.limit)] if torques.limit is not None else []))
    disturbance_at = None
    if torques.disturbance is not None:
        named += [(f"disturbance(0)[{i}]", column(f"disturbance(0)[{i}]", c))
                  for i, c in enumerate(_disturbance_values(torques.disturbance, 0.0))]
        disturbance_at = _checked_disturbance(torques.disturbance)
    return _Inputs(plant, controller, torques.limit, record, disturbance_at, _batch_size(named))


# --- the result -------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True, eq=False)
class BatchResult:
    """The runs of one simulate_batch call.

    Attributes
    ----------
    t : numpy.ndarray
        The output times, shape (n_out,).
    data : dict
        {name: array (n_runs, n_out)} for the recorded names (of RECORDABLE), NaN from the time
        a run diverged; also ``result[name]``.
    final : dict
        {state name: array (n_runs,)} at t_final (the frozen state if the run diverged).
    peak_abs_tau : numpy.ndarray
        The largest applied abs(tau_R), abs(tau_L) over every step, shape (n_runs,).
    peak_abs_tau_cmd : numpy.ndarray
        The same for the commanded torques (11), before saturation.
    diverged : numpy.ndarray
        bool (n_runs,): the state became non-finite or exceeded the state limit.
    t_diverged : numpy.ndarray
        When it was detected (NaN for the runs that did not diverge).
    loop : ddmr.codegen.LoopConfig
        The law, the error pose and the plant point of every run.
    settings : dict
        How the batch was integrated: the solver's fields (the steps as used), t_final, n_runs,
        the torque limit, whether a disturbance was given, the engine that ran and, if the
        compiled one was asked for and the NumPy path ran instead, why (``fallback``), and
        what is too coarse for its step (``too_coarse``: None, or the step, gains and limit).
    engine : {"numpy", "compiled"}
        Which computed the runs (FixedStep.engine, or "numpy" where the compiled kernel was
        unavailable).
    too_coarse : numpy.ndarray
        bool (n_runs,): the run's gains need a smaller step than the batch's (step_limit); its
        data, final state and peaks are NaN (its numbers would be plausible and wrong, or it
        diverges: diverged says which), and settings["too_coarse"] names the step, the worst
        run's gains and its limit.

    Examples
    --------
    >>> result = simulate_batch(torques=Torques(limit=[2.0, np.inf]), t_final=0.1)
    >>> result.peak_abs_tau.round(3).tolist()
    [2.0, 6.726]
    >>> result.peak_abs_tau_cmd.round(3).tolist()
    [6.726, 6.726]
    """

    t: np.ndarray
    data: dict
    final: dict
    peak_abs_tau: np.ndarray
    peak_abs_tau_cmd: np.ndarray
    diverged: np.ndarray
    t_diverged: np.ndarray
    loop: LoopConfig
    settings: dict
    engine: str = "numpy"
    too_coarse: np.ndarray = None

    @property
    def n_runs(self):
        """The number of runs in the batch."""
        return int(self.diverged.size)

    def __getitem__(self, name):
        if name not in self.data:
            raise KeyError(f"{name!r} was not recorded; recorded: {tuple(self.data)}")
        return self.data[name]

    def position_error(self):
        """sqrt(x_e^2 + y_e^2) (n_runs, n_out): the distance of the tracked point from p_r."""
        return np.hypot(self["x_e"], self["y_e"])


# --- the integrator ---------------------------------------------------------------------------------

def simulate_batch(plant_params=TABLE_I, controller_params=None, *, reference=paper_reference,
                   t_final=T_FINAL, start=Start(), loop=LoopConfig(), torques=Torques(),
                   record=RECORDABLE, solver=FixedStep()):
    """Integrate many closed loops at once, from t = 0 to t_final, at a fixed step.

    Every input given as an array over runs (a parameter, an entry of the start, the torque limit,
    the disturbance's values) gives each run its own value; the others are shared.  The number of
    runs is the length the arrays share (1 if none is an array).

    Parameters
    ----------
    plant_params : RobotParameters, list of RobotParameters or mapping, optional
        The simulated robots: one for every run, one per run, or a mapping {field: number or
        array over runs} with every field of RobotParameters (see parameter_arrays).
    controller_params : RobotParameters, list of RobotParameters or mapping, optional
        What the controller uses (the torque law (11) and the gains k1..k4), in the same forms;
        by default the plant's (a perfect model).
    reference : callable, optional
        t -> (v_r, omega_r, v_r', omega_r'), shared by every run; the paper's by default.
    t_final : float, optional
        The end of the runs (s).
    start : ddmr.scenario.Start, optional
        The start of every run (the paper's by default), each entry a number or an array over
        runs.  The wheel angles start at 0.
    loop : ddmr.codegen.LoopConfig, optional
        The law, the error pose and the plant's tracked point (as in ddmr.simulation.simulate).
    torques : Torques, optional
        The torque limit and the disturbance on the wheels (none by default).
    record : sequence of str, optional
        Which of RECORDABLE to keep on the output grid (n_runs x n_out floats each).
    solver : FixedStep, optional
        The tableau, the step, the output step and the state limit.

    Returns
    -------
    BatchResult
        The runs.

    Raises
    ------
    TypeError
        If an argument is not of its type (a robot, the start, the loop, torques, solver).
    ValueError
        Naming a bad input: an unknown name, a non-finite or non-positive parameter, parameters
        the model cannot be computed with (ddmr.numeric.LoopFunctions.arguments), arrays of
        different numbers of runs, a run that starts beyond the state limit, a reference that is
        not 4 finite numbers at some stage, or a batch that would need more than memory_limit().

    Examples
    --------
    Two plants, the base mass varied, under a controller that believes Table I:

    >>> plants = parameter_arrays(TABLE_I, m_a=[10.0, 20.0])
    >>> result = simulate_batch(plants, TABLE_I, t_final=0.1)
    >>> result.n_runs, result["x"].shape
    (2, (2, 6))
    >>> [round(float(x), 3) for x in result.final["x"]]
    [0.083, 0.058]
    """
    inputs = _checked_inputs(plant_params, controller_params, reference, t_final, start, loop,
                             torques, record, solver)
    t_final = float(t_final)
    n_out, k, n_steps, h = _grid(t_final, solver.step, solver.output_step)
    n = inputs.n
    _check_memory(n, n_out, inputs.record)
    t_out = np.linspace(0.0, t_final, n_out + 1)
    functions = numeric.loop_functions(loop, "numpy")
    arguments_ = functions.arguments(inputs.controller, inputs.plant)
    rhs = _right_hand_side(functions, arguments_.stage, arguments_.nu, reference, inputs.limit,
                           inputs.disturbance_at)

    # The robot's state (7, n) and the reference's pose (3, m): one column when every run starts
    # the reference at the same pose (then it costs nothing per run).
    initial = start.state()   # the start's entries, each a number or an array over runs
    m = n if any(np.ndim(initial[name]) for name in REFERENCE_POSE) else 1
    robot, ref = np.empty((len(ROBOT_STATE), n)), np.empty((len(REFERENCE_POSE), m))
    for block, names in ((robot, ROBOT_STATE), (ref, REFERENCE_POSE)):
        for i, name in enumerate(names):
            block[i] = initial[name]
    check_start(np.vstack(joined(robot, np.broadcast_to(ref, (len(REFERENCE_POSE), n)))),
                solver.state_limit)

    tableau = tableaus.TABLEAUS[solver.tableau]()
    too_coarse, unresolved = _too_coarse(inputs.controller, reference, t_out, h, solver.tableau, n)
    kernel, fallback = _kernel(solver.engine, loop, torques)
    recorder = _Recorder(inputs.record, n, n_out, allocate=kernel is None)
    if kernel is not None:
        robot, ref, alive, t_diverged = _integrate_compiled(
            kernel, robot, ref, (arguments_.stage, arguments_.nu), reference, tableau,
            (n_steps, k, h, t_final), inputs.limit, solver.state_limit, recorder)
    else:
        robot, ref, alive, t_diverged = _integrate(rhs, robot, ref, tableau, n_steps, k, h,
                                                   solver.state_limit, recorder)
        with np.errstate(all="ignore"):  # a diverged (frozen) run may hold inf
            out, applied = rhs(t_final, robot, ref, np.empty_like(robot), np.empty_like(ref))
        recorder.keep(n_out, robot, ref, out, applied)
    engine = "numpy" if kernel is None else "compiled"
    diverged = ~alive
    data = recorder.finish(t_out, diverged, t_diverged, too_coarse)
    final = {name: np.where(too_coarse, np.nan, np.broadcast_to(row, (n,)))
             for name, row in zip(STATE_NAMES, joined(robot, ref))}
    settings = dict(tableau=solver.tableau, t_final=t_final, step=h, output_step=t_final / n_out,
                    state_limit=solver.state_limit, n_runs=n, torque_limit=inputs.limit,
                    disturbance=torques.disturbance is not None, engine=engine,
                    fallback=fallback, too_coarse=unresolved)
    return BatchResult(t=t_out, data=data, final=final,
                       peak_abs_tau=np.where(too_coarse, np.nan, recorder.peak),
                       peak_abs_tau_cmd=np.where(too_coarse, np.nan, recorder.peak_cmd),
                       diverged=diverged, t_diverged=t_diverged, loop=loop, settings=settings,
                       engine=engine, too_coarse=too_coarse)


#: The largest step a batch takes, as a fraction of the explicit method's stability limit for the
#: controller's linearised loop (step_limit).  Gains k1 = k2 = k3 = k4 = k on the main scenario at
#: 0.02 s with DOP853 (stability limit 6.39 / k s), against a step of 0.001 s: x off by 8e-5 m at
#: k = 150 (0.47 of the limit), 1.5e-3 m at 200 (0.63), 0.078 m with a wrong peak torque at 250
#: (0.78), diverged at 275 (0.86): the nonlinear loop's transient needs a margin the linear limit
#: does not show.
STEP_FRACTION = 0.5
#: At most this many linearised loops (gains x reference samples) are solved for step_limit.
_EIGEN_BUDGET = 200_000


def step_limit(controller, reference, times, tableau="DOP853"):
    """The largest step at which the explicit method resolves each run's closed loop: STEP_FRACTION
    of its stability limit for the fastest mode of the controller's loop linearised at eps = 0
    (ddmr.control.linearised_loop), over the reference's (v_r, omega_r) at `times`.

    Parameters
    ----------
    controller : dict
        {field: number or array over runs} with the gains k1..k4 (as simulate_batch checks them).
    reference : callable
        t -> (v_r, omega_r, v_r', omega_r').
    times : array
        Where the reference is sampled (thinned evenly if gains x samples exceed _EIGEN_BUDGET).
    tableau : str
        A key of ddmr.tableaus.TABLEAUS.

    Returns
    -------
    numpy.ndarray
        (n_runs,) or (1,): the step limit (s) of each run (inf if no mode limits it).
    """
    method = tableaus.TABLEAUS[tableau]()
    gains = np.array(np.broadcast_arrays(*(np.asarray(controller[g.name], float) for g in GAINS)))
    gains = gains.reshape(len(GAINS), -1)
    unique, back = np.unique(gains.T, axis=0, return_inverse=True)
    times = np.asarray(times, dtype=float)
    if len(unique) * len(times) > _EIGEN_BUDGET:
        times = times[np.linspace(0, len(times) - 1, max(2, _EIGEN_BUDGET // len(unique))).astype(int)]
    samples = np.unique([(values.v_r, values.omega_r)
                         for values in (check_reference(reference, t) for t in times)], axis=0)
    matrices = _linearised_loops(samples, unique)            # (gains, samples, 5, 5)
    eigenvalues = np.linalg.eigvals(matrices).reshape(len(unique), -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        radius = tableaus.stability_radius(method, np.angle(eigenvalues) % (2 * np.pi))
        limit = np.where(eigenvalues.real < 0, radius / np.abs(eigenvalues), np.inf)
    return STEP_FRACTION * limit.min(axis=1)[back.ravel()], eigenvalues[back.ravel()]


def _linearised_loops(samples, gains):
    """The linearised loop's matrices (len(gains), len(samples), 5, 5) at each (v_r, omega_r) of
    samples and gain row: it is affine in its arguments (checked), so built from its values at 0
    and at the unit vectors instead of one call each."""
    function = numeric.linearised_loop_function()
    if tuple(map(str, LINEARISED_ARGS)) != ("v_r", "omega_r", *(g.name for g in GAINS)):
        raise RuntimeError(f"the linearised loop's arguments are {LINEARISED_ARGS}, not "
                           f"(v_r, omega_r, *gains)")
    n_args = 2 + len(GAINS)
    zero = np.asarray(function(*np.zeros(n_args)), dtype=float)
    basis = np.array([function(*row) for row in np.eye(n_args)], dtype=float) - zero
    probe = np.arange(1.0, n_args + 1)
    if not np.allclose(function(*probe), zero + np.tensordot(probe, basis, 1), rtol=1e-14, atol=0):
        raise RuntimeError("the linearised loop is no longer affine in (v_r, omega_r, gains)")
    return (zero + np.tensordot(samples, basis[:2], 1)[None, :]
            + np.tensordot(gains, basis[2:], 1)[:, None])


def _too_coarse(controller, reference, t_out, h, name, n):
    """(which runs' gains need a step below h (step_limit), None or what says so: the step, the
    worst run's gains and its limit).  Such a run would come back plausible and wrong (gains of 250
    at 0.02 s: x off by 0.078 m) or diverge: simulate_batch flags it and gives it no numbers."""
    limits, eigenvalues = step_limit(controller, reference, t_out, name)
    worst = int(np.argmin(limits))
    beyond = int(np.sum(h > limits))
    mask = np.broadcast_to(h > limits, (n,)).copy()
    if beyond:
        gains = ", ".join(f"{g.name} = {float(np.ravel(controller[g.name])[worst % np.size(controller[g.name])]):g}"
                          for g in GAINS)
        fastest = eigenvalues[worst][np.argmax(np.abs(eigenvalues[worst]))]
        return mask, (
            f"step {h:g} s is too large for run {worst}'s gains ({gains}) with {name}"
            f"{f' (and for {beyond - 1} other runs)' if beyond > 1 else ''}: its loop linearised "
            f"at eps = 0 has a mode at {fastest:.4g} 1/s, which allows steps up to "
            f"{limits[worst]:.4g} s ({STEP_FRACTION:g} of the method's stability limit "
            f"{limits[worst] / STEP_FRACTION:.4g} s): its numbers are NaN (too_coarse); pass "
            f"solver=FixedStep(step=...) at most that")
    return mask, None


#: Bytes a batch needs per run besides its recorded signals: the stages of the Runge-Kutta
#: method and the generated stage function's temporaries (measured with tracemalloc: 1.4 kB).
WORK_BYTES_PER_RUN = 1600


def memory_limit():
    """The most simulate_batch allocates: half the machine's physical memory (None if unknown)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2
    except (AttributeError, ValueError, OSError):
        return None


def _check_memory(n, n_out, record):
    """Refuse a batch whose arrays would not fit in memory_limit(), before allocating them."""
    _refuse_beyond_memory(n * (8 * len(record) * (n_out + 1) + WORK_BYTES_PER_RUN),
                          f"{n} runs recording {len(record)} signals at {n_out + 1} output times",
                          "record fewer signals (record=), coarsen the output step, or split the "
                          "runs over several calls")


def _check_stage_memory(n_steps, n_stages, n):
    """Refuse a compiled batch whose per-stage arrays would not fit in memory_limit(): the
    reference's values at every stage's time (4 numbers) and each thread's table of the reference
    pose (ddmr.kernel: 5 numbers a stage), which grow with the steps, not with the runs."""
    from .kernel import threads
    _refuse_beyond_memory(8 * (n_steps + 1) * n_stages * (len(REFERENCE_VALUES) + 5 * threads(n)),
                          f"{n_steps} steps of {n_stages} stages (the reference's values and the "
                          f"compiled kernel's tables)",
                          "shorten t_final, take a larger step, or split the run in time")


def _refuse_beyond_memory(need, what, remedy):
    """ValueError if `what` needs more than memory_limit() bytes, saying how to need less."""
    limit = memory_limit()
    if limit is not None and need > limit:
        raise ValueError(f"{what} need about {need / 2**30:.3g} GiB, more than the limit of "
                         f"{limit / 2**30:.3g} GiB (half this machine's memory); {remedy}")


def _grid(t_final, step, output_step):
    """(n_out, k, n_steps, h): n_out output steps of k integration steps of h each."""
    if t_final / output_step + 1 > MAX_OUTPUT_POINTS or t_final / step > 100 * MAX_OUTPUT_POINTS:
        raise ValueError(f"t_final = {t_final:g} s at an output step of {output_step:g} s and a step of "
                         f"{step:g} s makes too many points (at most MAX_OUTPUT_POINTS = "
                         f"{MAX_OUTPUT_POINTS} outputs); shorten t_final or coarsen the steps")
    n_out = max(1, math.ceil(t_final / output_step - 1e-9))
    k = max(1, math.ceil(t_final / n_out / step - 1e-9))
    return n_out, k, n_out * k, t_final / (n_out * k)


def _right_hand_side(functions, args, plant_args, reference, limit, disturbance_at):
    """rhs(t, robot, ref, d_robot, d_ref): write the rates at (t, robot, ref) into d_robot (7, n)
    and d_ref (3, m) (ddmr.layout's ROBOT_STATE and REFERENCE_POSE orders); return the stage
    outputs and the applied torques (tau_R, tau_L)."""
    stage, nu_dot, ref_rates = functions.stage, functions.nu_dot, functions.reference_rates
    kinematic, velocity = positions(KINEMATIC, ROBOT_STATE), positions(VELOCITY, ROBOT_STATE)
    heading_r = REFERENCE_POSE.index("phi_r")

    def rhs(t, robot, ref, d_robot, d_ref):
        # checked at every call: a NaN would otherwise mark every run diverged, naming nothing
        values = check_reference(reference, t)
        out = stage(*arguments(joined(robot, ref), values), *args)
        applied = out[TORQUES]
        if limit is not None:
            applied = tuple(np.clip(tau, -limit, limit) for tau in applied)
        plant = applied
        if disturbance_at is not None:
            plant = tuple(tau - tau_d for tau, tau_d in zip(applied, disturbance_at(t)))
        for block, rows, rates in (
                (d_robot, kinematic, out[RATES]),
                (d_robot, velocity, nu_dot(*(robot[i] for i in velocity), *plant, *plant_args)),
                (d_ref, range(len(REFERENCE_POSE)), ref_rates(ref[heading_r], values.v_r,
                                                              values.omega_r))):
            for i, row in zip(rows, rates):
                block[i] = row
        return out, applied
    return rhs


class _Recorder:
    """The recorded signals on the output grid, and the peak torques over every stage start."""

    def __init__(self, record, n, n_out, allocate=True):
        self.n_out = n_out   # allocate=False: the compiled kernel's arrays replace data
        self.data = {name: np.full((n, n_out + 1), np.nan) if allocate else None
                     for name in record}
        self.peak, self.peak_cmd = np.zeros(n), np.zeros(n)

    def keep(self, j, robot, ref, out, applied):
        self.peak = np.fmax(self.peak, np.fmax(*np.abs(applied)))
        self.peak_cmd = np.fmax(self.peak_cmd, np.fmax(*np.abs(out[TORQUES])))
        if j is None:
            return
        state = dict(zip(STATE_NAMES, joined(robot, ref)))
        torque = dict(zip(("tau_R", "tau_L"), applied))
        for name, array in self.data.items():
            if name in state:
                array[:, j] = state[name]
            elif name in torque:
                array[:, j] = torque[name]
            elif name == "phi_e":   # modulo 2 pi, as ddmr.simulation's (a whole turn is no error)
                array[:, j] = wrap_angle(out[STAGE[name]])
            else:
                array[:, j] = out[STAGE[name]]

    def finish(self, t_out, diverged, t_diverged, too_coarse):
        """The recorded arrays, NaN after each diverged run's divergence and throughout a run too
        coarse for its step, read-only."""
        if diverged.any():
            late = t_out[None, :] >= t_diverged[diverged][:, None]
            for array in self.data.values():
                block = array[diverged]
                block[late] = np.nan
                array[diverged] = block
        for array in self.data.values():
            array[too_coarse] = np.nan
            array.flags.writeable = False
        return self.data


def _kernel(engine, loop, torques):
    """(the compiled kernel, None), or (None, why the NumPy path runs instead; None if asked)."""
    if engine == "numpy":
        return None, None
    if torques.disturbance is not None:
        return None, "a torque disturbance (a Python callable at every stage) runs on the NumPy path"
    from . import kernel   # Numba is imported only for a compiled batch
    return kernel.compiled(loop)


def _integrate_compiled(kernel, robot, ref, arguments_, reference, tableau, grid, limit,
                        state_limit, recorder):
    """_integrate's work, and the signals at t_final, by the compiled kernel (ddmr.kernel): the
    reference's values at every stage's time computed first (checked, as on the NumPy path)."""
    (n_steps, k, h, t_final), (A, b, c, _) = grid, tableau
    n, m = robot.shape[1], ref.shape[1]
    _check_stage_memory(n_steps, len(b), n)
    values = np.zeros((n_steps + 1, len(b), len(REFERENCE_VALUES)))
    for i in range(n_steps):
        t = i * h
        for j in range(len(b)):
            values[i, j] = check_reference(reference, t + c[j] * h)
    values[n_steps, 0] = check_reference(reference, t_final)
    stage, nu = (np.array([np.broadcast_to(np.asarray(a, dtype=float), (n,)) for a in args])
                 for args in arguments_)
    limits = np.full(n, np.inf) if limit is None else np.array(np.broadcast_to(limit, (n,)), float)
    names = tuple(recorder.data)
    codes = np.array([KERNEL_SIGNALS.index(name) for name in names], dtype=np.int64)
    rec = np.empty((len(names), n, recorder.n_out + 1))   # the kernel writes every entry
    final, peaks = np.empty((len(STATE_NAMES), n)), np.empty((2, n))
    t_diverged = np.full(n, np.nan)
    # copies, C-ordered and writeable, so that every batch calls the one compiled signature
    robot0, ref0 = (np.array(np.broadcast_to(a, (len(a), n)), order="C") for a in (robot, ref))
    from .kernel import run
    run(kernel, n, robot0, ref0, stage, nu, values, np.array(h * A, order="C"), _nonzero(A, b),
        np.array(h * b), h, k, limits, float(state_limit), m == n, codes, rec, final, peaks, t_diverged)
    recorder.data = dict(zip(names, rec))
    recorder.peak, recorder.peak_cmd = peaks
    robot, ref = final[:len(ROBOT_STATE)], final[len(ROBOT_STATE):, :m]
    return robot, ref, np.isnan(t_diverged), t_diverged


def _nonzero(A, b):
    """The tableau's nonzero coefficients for the kernel, row j < len(b) of A and then b (row
    len(b)): (how many, their columns in increasing order, then zeros).  Skipping a zero adds
    nothing: a sum that starts at +0.0 never holds -0.0, so the finite sums are the same bits."""
    rows = [*A, b]
    table = np.zeros((len(rows), len(b) + 1), dtype=np.int64)
    for j, row in enumerate(rows):
        columns = np.flatnonzero(row)
        table[j, 0] = len(columns)
        table[j, 1:1 + len(columns)] = columns
    return table


def _integrate(rhs, robot, ref, tableau, n_steps, k, h, state_limit, recorder):
    """n_steps explicit Runge-Kutta steps of h (tableaus.step) over every run at once; a run whose
    state leaves [-state_limit, state_limit] (or is NaN) is frozen at its last good state.
    Returns the final robot and reference states, which runs are alive, and when the others
    diverged."""
    n, m = robot.shape[1], ref.shape[1]
    alive, t_diverged = np.ones(n, dtype=bool), np.full(n, np.nan)
    n_stages = len(tableau[1])
    work = (np.empty((n_stages,) + robot.shape), np.empty((n_stages,) + ref.shape))

    def rates(t, stage, out):
        signals = rhs(t, *stage, *out)
        if stage is start:  # the first stage: the signals at (t, state), recorded; peak torques
            recorder.keep(i // k if i % k == 0 else None, robot, ref, *signals)

    with np.errstate(all="ignore"):  # diverging runs are detected below, not warned about
        for i in range(n_steps):
            t = i * h
            start = (robot, ref)
            new_robot, ref = tableaus.step(rates, t, start, h, tableau, work)
            ok = np.abs(new_robot).max(axis=0) <= state_limit  # False for NaN too
            if m == n:
                ok &= np.abs(ref).max(axis=0) <= state_limit
            if not ok.all():
                t_diverged[alive & ~ok] = t + h
                alive &= ok
                new_robot[:, ~alive] = robot[:, ~alive]  # frozen at the last good state
            robot = new_robot
    return robot, ref, alive, t_diverged
