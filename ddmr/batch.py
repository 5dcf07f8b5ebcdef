"""Many closed loops at once: a fixed-step explicit Runge-Kutta method (ddmr.tableaus) over numpy
arrays of runs, one evaluation of the right-hand side advancing every run.

The loop is ddmr.simulation's, from the same generated functions (ddmr.numeric), with the robot
parameters and gains as arguments, so that each run can have its own plant, controller, torque
limit, torque disturbance and initial conditions (ddmr.batch_inputs checks them).  A torque
disturbance tau_d of (7) enters the reduced model (10) as S^T tau_d, which the plant sees as the
wheel torques tau - B_nu^-1 S^T tau_d (extensions/04_disturbances.ipynb derives this).  A run whose
state becomes non-finite or exceeds state_limit is frozen and reported; the others go on.
ddmr.metrics.settle_time(result) gives each run's settling time.
"""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from . import numeric, tableaus
from .batch_inputs import (BATCH_SIGNAL_NAMES, FIELDS, RECORDABLE, checked_inputs,
                           parameter_arrays)
from .checks import check_reference, perturbed
from .control import wrap_angle
from .parameters import TABLE_I
from .scenario import POSE0, REFERENCE_POSE0, T_FINAL, VELOCITY0, paper_reference
from .simulation import MAX_OUTPUT_POINTS, STATE_LIMIT, STATE_NAMES

__all__ = ["FIELDS", "BATCH_SIGNAL_NAMES", "RECORDABLE", "METHOD", "STEP", "OUTPUT_STEP", "METHODS",
           "parameter_arrays", "BatchResult", "simulate_batch", "WORK_BYTES_PER_RUN",
           "memory_limit"]


#: Default method, integration step (s) and output grid step (s).  A batch costs its number of
#: right-hand-side evaluations, so the default is a high-order formula at a large step: DOP853's
#: 12-stage tableau at 0.02 s (6000 stages for 10 s).  On the main scenario it agrees with
#: ddmr.simulation.simulate to better than 1e-7 in every state (tests/test_batch.py).
METHOD = "DOP853"
STEP = 0.02
OUTPUT_STEP = 0.02

#: Explicit Runge-Kutta tableaus (A, b, c, order) by name: "DOP853", the 12-stage, 8th-order
#: Dormand-Prince formula, and "RK4", the classical 4-stage formula (ddmr.tableaus, with sources).
METHODS = {"DOP853": tableaus.dop853, "RK4": tableaus.rk4}


# --- result -------------------------------------------------------------------------------------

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
        bool (n_runs,): the state became non-finite or exceeded state_limit.
    t_diverged : numpy.ndarray
        When it was detected (NaN for the runs that did not diverge).
    settings : dict
        The arguments that made the batch (step, law, plant_point, ...).

    Examples
    --------
    >>> result = simulate_batch(torque_limit=[2.0, np.inf], t_final=0.1)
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
    settings: dict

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


# --- the integrator -------------------------------------------------------------------------------

def simulate_batch(plant_params=TABLE_I, controller_params=None, *, reference=paper_reference,
                   t_final=T_FINAL, step=STEP, output_step=OUTPUT_STEP, method=METHOD,
                   pose0=POSE0, velocity0=VELOCITY0, reference_pose0=REFERENCE_POSE0,
                   plant_point="C", law="corrected", error_pose="corrected", torque_limit=None,
                   disturbance=None, n_runs=None, record=RECORDABLE, state_limit=STATE_LIMIT):
    """Integrate many closed loops at once, from t = 0 to t_final, at a fixed step.

    Every input given as an array over runs gives each run its own value; the others are shared.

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
    step, output_step : float, optional
        The integration step and the output grid step (s); both are shortened so that t_final
        is a whole number of output steps and an output step a whole number of steps.
    method : {"DOP853", "RK4"}, optional
        A key of METHODS.
    pose0, velocity0, reference_pose0 : sequence, optional
        (x, y, phi), (v, omega), (x_r, y_r, phi_r) at t = 0, each entry a number or an array over
        runs.  The wheel angles start at 0.
    plant_point : {"C", "A"}, optional
        The point the plant's (x, y) is (as in ddmr.simulation.simulate).
    law : {"corrected", "printed", "point_A"}, optional
        (27) as derived or as printed, or ddmr.point_a_control's law.
    error_pose : {"corrected", "printed"}, optional
        (14) as derived or as printed.
    torque_limit : None, float or array, optional
        Applied torques are clipped to [-limit, limit] (a limit > 0; inf allowed).
    disturbance : None or callable, optional
        t -> (tau_dR, tau_dL), numbers or arrays over runs: the plant gets tau - tau_d (a
        disturbance of (7) on the wheels).
    n_runs : int, optional
        The number of runs, needed only when no other input is an array.
    record : sequence of str, optional
        Which of RECORDABLE to keep on the output grid (n_runs x n_out floats each).
    state_limit : float, optional
        A run whose state becomes non-finite or exceeds this magnitude is frozen and flagged in
        BatchResult.diverged; the others go on.

    Returns
    -------
    BatchResult
        The runs.

    Raises
    ------
    ValueError
        Naming a bad input: an unknown name, a non-finite or non-positive parameter, parameters
        the model cannot be computed with (ddmr.numeric.LoopFunctions.arguments), arrays of
        different numbers of runs, an empty batch, a run that starts beyond state_limit, a
        reference that is not 4 finite numbers at some stage, or a batch that would need more
        than memory_limit().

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
    inputs = checked_inputs(plant_params, controller_params, reference, t_final, step, output_step,
                            method, tuple(METHODS), pose0, velocity0, reference_pose0, plant_point,
                            law, error_pose, torque_limit, disturbance, n_runs, record, state_limit)
    t_final = float(t_final)
    n_out, k, n_steps, h = _grid(t_final, step, output_step)
    _check_memory(inputs.n, n_out, inputs.record)
    t_out = np.linspace(0.0, t_final, n_out + 1)
    functions = numeric.loop_functions(law, error_pose, plant_point, "numpy")
    arguments = functions.arguments(inputs.controller, inputs.plant)
    args, plant_args = arguments.stage, arguments.nu
    rhs = _right_hand_side(functions, args, plant_args, reference, inputs.limit, inputs.disturbance_at)

    # The robot's state (7, n): x, y, phi, v, omega, theta_R, theta_L.  The reference pose (3, m)
    # is one column when every run starts it at the same pose (then it costs nothing per run).
    n = inputs.n
    m = n if any(np.ndim(c) for c in inputs.ref_pose) else 1
    robot = np.empty((7, n))
    for i, c in enumerate((*perturbed("pose0", inputs.pose), *perturbed("velocity0", inputs.velocity),
                           0.0, 0.0)):
        robot[i] = c
    ref = np.empty((3, m))
    for i, c in enumerate(perturbed("reference_pose0", inputs.ref_pose)):
        ref[i] = c
    _check_start(robot, ref, state_limit)

    recorder = _Recorder(inputs.record, n, n_out)
    robot, ref, alive, t_diverged = _integrate(rhs, robot, ref, METHODS[method](), n_steps, k, h,
                                               state_limit, recorder)
    with np.errstate(all="ignore"):  # a diverged (frozen) run may hold inf
        out, tau_R_, tau_L_ = rhs(t_final, robot, ref, np.empty((7, n)), np.empty((3, m)))
    recorder.keep(n_out, robot, ref, out, tau_R_, tau_L_)
    diverged = ~alive
    data = recorder.finish(t_out, diverged, t_diverged)
    final = {name: np.broadcast_to(row, (n,)).copy()
             for name, row in zip(STATE_NAMES, list(robot) + list(ref))}
    settings = dict(plant_point=plant_point, law=law, error_pose=error_pose, method=method,
                    t_final=t_final, step=h, output_step=t_final / n_out, n_runs=n,
                    state_limit=float(state_limit), torque_limit=inputs.limit,
                    disturbance=disturbance is not None)
    return BatchResult(t=t_out, data=data, final=final, peak_abs_tau=recorder.peak,
                       peak_abs_tau_cmd=recorder.peak_cmd, diverged=diverged, t_diverged=t_diverged,
                       settings=settings)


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
    need = n * (8 * len(record) * (n_out + 1) + WORK_BYTES_PER_RUN)
    limit = memory_limit()
    if limit is not None and need > limit:
        raise ValueError(f"{n} runs recording {len(record)} signals at {n_out + 1} output times need "
                         f"about {need / 2**30:.3g} GiB, more than the limit of {limit / 2**30:.3g} GiB "
                         f"(half this machine's memory); record fewer signals (record=), coarsen "
                         f"output_step, or split the runs over several calls")


def _check_start(robot, ref, state_limit):
    """Refuse runs that start beyond state_limit (they would be flagged diverged at the first
    step), naming the first and its largest state."""
    states = np.vstack([robot, np.broadcast_to(ref, (3, robot.shape[1]))])
    beyond = np.abs(states).max(axis=0) > state_limit
    if beyond.any():
        i = int(np.flatnonzero(beyond)[0])
        j = int(np.argmax(np.abs(states[:, i])))
        raise ValueError(f"run {i} starts beyond state_limit = {state_limit:g}: {STATE_NAMES[j]} = "
                         f"{states[j, i]:g} (raise state_limit, or start nearer the origin)")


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
    and d_ref (3, m); return the stage outputs and the applied torques."""
    before, nu_dot, ref_rates = functions.stage, functions.nu_dot, functions.reference_rates

    def rhs(t, robot, ref, d_robot, d_ref):
        xx, yy, ph, vv, om = robot[:5]
        x_r_, y_r_, phi_r_ = ref
        # checked at every call: a NaN would otherwise mark every run diverged, naming nothing
        v_r, om_r, v_r_dot, om_r_dot = check_reference(reference, t)
        out = before(xx, yy, ph, vv, om, x_r_, y_r_, phi_r_, v_r, om_r, v_r_dot, om_r_dot, *args)
        tau_R_, tau_L_ = out[numeric.TORQUES]
        if limit is not None:
            tau_R_, tau_L_ = np.clip(tau_R_, -limit, limit), np.clip(tau_L_, -limit, limit)
        plant_R, plant_L = tau_R_, tau_L_
        if disturbance_at is not None:
            d_R, d_L = disturbance_at(t)
            plant_R, plant_L = tau_R_ - d_R, tau_L_ - d_L
        v_dot, om_dot = nu_dot(vv, om, plant_R, plant_L, *plant_args)
        x_dot, y_dot, phi_dot, theta_R_dot, theta_L_dot = out[numeric.RATES]
        for i, row in enumerate((x_dot, y_dot, phi_dot, v_dot, om_dot, theta_R_dot, theta_L_dot)):
            d_robot[i] = row
        for i, row in enumerate(ref_rates(phi_r_, v_r, om_r)):
            d_ref[i] = row
        return out, tau_R_, tau_L_
    return rhs


class _Recorder:
    """The recorded signals on the output grid, and the peak torques over every stage start."""

    def __init__(self, record, n, n_out):
        self.data = {name: np.full((n, n_out + 1), np.nan) for name in record}
        self.robot_index = {name: i for i, name in enumerate(STATE_NAMES[:7])}
        self.ref_index = {name: i for i, name in enumerate(STATE_NAMES[7:])}
        self.out_index = {name: i for i, name in enumerate(numeric.STAGE_OUTPUTS)}
        self.peak, self.peak_cmd = np.zeros(n), np.zeros(n)

    def keep(self, j, robot, ref, out, tau_R_, tau_L_):
        self.peak = np.fmax(self.peak, np.fmax(np.abs(tau_R_), np.abs(tau_L_)))
        tau_R_cmd, tau_L_cmd = out[numeric.TORQUES]
        self.peak_cmd = np.fmax(self.peak_cmd, np.fmax(np.abs(tau_R_cmd), np.abs(tau_L_cmd)))
        if j is None:
            return
        for name, array in self.data.items():
            if name in self.robot_index:
                array[:, j] = robot[self.robot_index[name]]
            elif name in self.ref_index:
                array[:, j] = ref[self.ref_index[name]]
            elif name == "tau_R":
                array[:, j] = tau_R_
            elif name == "tau_L":
                array[:, j] = tau_L_
            elif name == "phi_e":   # modulo 2 pi, as ddmr.simulation's (a whole turn is no error)
                array[:, j] = wrap_angle(out[self.out_index[name]])
            else:
                array[:, j] = out[self.out_index[name]]

    def finish(self, t_out, diverged, t_diverged):
        """The recorded arrays, NaN after each diverged run's divergence, read-only."""
        if diverged.any():
            late = t_out[None, :] >= t_diverged[diverged][:, None]
            for array in self.data.values():
                block = array[diverged]
                block[late] = np.nan
                array[diverged] = block
        for array in self.data.values():
            array.flags.writeable = False
        return self.data


def _integrate(rhs, robot, ref, tableau, n_steps, k, h, state_limit, recorder):
    """n_steps explicit Runge-Kutta steps of h (tableaus.step) over every run at once; a run whose
    state leaves [-state_limit, state_limit] (or is NaN) is frozen at its last good state.
    Returns the final robot and reference states, which runs are alive, and when the others
    diverged."""
    n, m = robot.shape[1], ref.shape[1]
    alive, t_diverged = np.ones(n, dtype=bool), np.full(n, np.nan)
    n_stages = len(tableau[1])
    work = (np.empty((n_stages, 7, n)), np.empty((n_stages, 3, m)))

    def rates(t, state, out):
        signals = rhs(t, state[0], state[1], out[0], out[1])
        if state is start:  # the first stage: the signals at (t, state), recorded; peak torques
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
