"""The robot in MuJoCo: the compiled model, read and driven in ddmr's terms, run open and
closed loop.

The derived model (ddmr.dynamics) assumes that the wheels roll without slipping.  Here the same
robot is a free body on a floor with real (soft) contacts, in the MuJoCo physics engine, so that
the assumption itself can be tested and a finite floor friction tried.  This is the only ddmr
module that imports mujoco, and nothing else in ddmr imports it; the model's description
(ContactSettings, build_mjcf) is ddmr.mjcf, the regularised Coulomb friction ddmr.coulomb.

Friction of the wheel contacts, ContactSettings.friction = mu, one of two models:

  MuJoCo's own (coulomb_speed None, the default): an elliptic cone in MuJoCo's soft, convex
          contact model.  While a wheel rolls this converges to the no-slip model at first order
          in the time constant.  It cannot slide: where the friction a wheel needs leaves the
          cone, the convex model pushes the two surfaces apart at a speed that grows with the
          slip speed, so a sliding wheel hops off the floor and lands with impulsive normal
          loads, in a chaotic run (extensions/07 shows both).
  Coulomb's (coulomb_speed = v_s): MuJoCo's wheel contacts are frictionless (normal loads
          only), and ddmr applies ddmr.coulomb's forces to each wheel at its floor point,
          solved implicitly in each MuJoCo step (at the velocities and configuration the step
          ends with).

State (Robot.state): the free joint's qpos[0:3] is the position of C and qvel[0:3] its velocity,
both in the world frame; qvel[3:6] is the angular velocity in the *body* frame, turned into the
world frame here before its vertical component is taken as omega.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

try:
    import mujoco
except ImportError as error:  # the one ddmr module with an optional dependency
    raise ImportError("ddmr.contact_model needs MuJoCo, which is not installed: "
                      'pip install "ddmr[contact]", or pip install mujoco==4.0.0 (the version '
                      "environment.txt pins)") from error

from . import checks, numeric
from .coulomb import coulomb_forces, unchecked_forces  # noqa: F401 (extensions/07 cites cm.coulomb_forces)
from .layout import (KINEMATIC, LAW_OUTPUTS, POSE, REFERENCE_POSE, SIGNAL_NAMES, STATE_NAMES,
                     TORQUE_OUTPUTS, VELOCITY, WHEEL_ANGLES, SimulationError, arguments,
                     check_reference, perturbed, picker)
from .mjcf import WHEELS, ContactSettings, build_mjcf
from .scenario import Start
from .simulation import Simulation

__all__ = ["build_model", "Robot", "SLIP_SPEED", "MAX_MUJOCO_STEPS", "ContactRun", "open_loop",
           "closed_loop_run"]

#: The most MuJoCo steps a Robot takes in one call (its settling, one step(), one run of
#: open_loop or closed_loop_run, settling included), checked before it starts: about ten times the
#: paper's 10 s run at 1 ms samples and the default timestep of 0.1 ms (a step costs about 10 us
#: with MuJoCo's friction, 0.03-0.2 ms with ddmr's Coulomb friction, compiled or not: minutes,
#: not a hang; a tiny timestep would otherwise make the settling alone take hours).
MAX_MUJOCO_STEPS = 10**6
#: MuJoCo's warnings of an unstable simulation: (name, index into MjData.warning).
_UNSTABLE = tuple((name, int(getattr(mujoco.mjtWarning, f"mjWARN_{name}")))
                  for name in ("BADCTRL", "BADQACC", "BADQVEL", "BADQPOS"))


def _mujoco_steps(duration, settings, what):
    """The MuJoCo steps of `duration` seconds (rounded), if they are at most MAX_MUJOCO_STEPS;
    else ValueError naming `what` (the settling, a step, a run) and the timestep."""
    steps = duration / settings.timestep
    if steps > MAX_MUJOCO_STEPS:
        raise ValueError(f"{what} of {duration:g} s at timestep = {settings.timestep:g} s makes "
                         f"{steps:.3g} MuJoCo steps, more than MAX_MUJOCO_STEPS = {MAX_MUJOCO_STEPS}; "
                         f"shorten it or raise the timestep")
    return int(round(steps))


def _cross(a, b):
    """a x b of two 3-vectors of floats, as a tuple (numpy.cross costs more than the arithmetic
    at this size)."""
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


def build_model(params, settings=ContactSettings()):
    """The compiled mujoco.MjModel of build_mjcf(params, settings)."""
    return mujoco.MjModel.from_xml_string(build_mjcf(params, settings))


class _CoulombFriction:
    """The wheel-floor friction of ContactSettings.coulomb_speed, one MuJoCo step at a time.

    Each step: MuJoCo's first stage (positions, velocities, contacts, the factorized mass
    matrix M); the velocity u at the end of the step without friction (the actuators, the bias
    forces and last step's contact forces, semi-implicit Euler); the configuration that u
    reaches, where the floor points' Jacobian J (horizontal rows) is taken, so that the forces
    act on the slip the step ends with; coulomb_forces; the forces as qfrc_applied (J^T F); and
    MuJoCo's second stage.  The normal loads are those of the last step.

    A run takes 10^4-10^5 steps, so the step reads MuJoCo's arrays through views taken once and
    solves with coulomb_forces' unchecked core (its arguments are built here, right by
    construction).
    """

    def __init__(self, robot):
        m, d = self._model, self._data = robot.model, robot.data
        self.robot = robot
        self.bodies = [int(m.body(f"wheel_{w}").id) for w in WHEELS]
        self.ahead = mujoco.MjData(m)
        self.force = np.zeros(4)       # (F_x, F_y) on each wheel, world frame (N)
        self.load = [0.0, 0.0]         # normal load of each wheel (N)
        self.constraint = np.zeros((1, m.nv))
        # mj_jac writes a wheel's 3 rows at rows 2j..2j+2: the right wheel's vertical row is
        # overwritten by the left's, so that the first 4 rows are J (x, y of each) uncopied
        self._jacs = np.zeros((5, m.nv))
        self._J = self._jacs[:4]
        self._MJ, self._x = np.zeros((4, m.nv)), np.zeros((1, m.nv))
        self._MJT, self._x0 = self._MJ.T, self._x[0]
        self._down = np.array([0.0, 0.0, -robot.params.R])  # from a wheel's centre to its floor point
        self._point = np.zeros(3)
        self._rows = [(body, self._jacs[2 * j:2 * j + 3]) for j, body in enumerate(self.bodies)]
        settings = robot.settings
        self._h, self._mu = settings.timestep, settings.friction
        self._v2 = float(settings.coulomb_speed) ** 2
        self._applied, self._qvel, self._qacc_smooth = d.qfrc_applied, d.qvel, d.qacc_smooth
        self._qpos, self._qfrc_constraint = d.qpos, d.qfrc_constraint
        self._ahead_qpos, self._ahead_xpos = self.ahead.qpos, self.ahead.xpos

    def step(self):
        m, d, h = self._model, self._data, self._h
        self._applied[:] = 0.0
        mujoco.mj_step1(m, d)
        mujoco.mj_fwdActuation(m, d)
        mujoco.mj_fwdAcceleration(m, d)
        mujoco.mj_solveM(m, d, self._x, self.constraint)
        u = self._qvel + h * (self._qacc_smooth + self._x0)
        ahead, point, xpos = self.ahead, self._point, self._ahead_xpos
        self._ahead_qpos[:] = self._qpos
        mujoco.mj_integratePos(m, self._ahead_qpos, u, h)
        mujoco.mj_kinematics(m, ahead)
        mujoco.mj_comPos(m, ahead)
        for body, jac in self._rows:
            np.add(xpos[body], self._down, out=point)
            mujoco.mj_jac(m, ahead, jac, None, point, body)
        mujoco.mj_solveM(m, d, self._MJ, self._J)
        mu, load = self._mu, self.load
        self.force = np.array(unchecked_forces(self._J @ u, h * (self._J @ self._MJT),
                                               mu * max(load[0], 0.0), mu * max(load[1], 0.0),
                                               self._v2, self.force))
        self._applied[:] = self.force @ self._J
        mujoco.mj_step2(m, d)
        self.constraint[0] = self._qfrc_constraint
        (n_R, _), (n_L, _) = self.robot._contact_forces()
        self.load = [n_R, n_L]


class Robot:
    """A MuJoCo model of the robot and its data, read and driven in ddmr's terms.

    Placed at start.pose = (x, y, phi) of C (a ddmr.scenario.Start; its reference pose plays no
    part), it first stands for settings.settle seconds with zero torque (the contacts take up its
    weight), is put back at (x, y) and given start.velocity = (v, omega), with the wheel rates of
    ddmr's kinematics (rolling), and the clock starts at 0.  Both pass through
    ddmr.layout.perturbed, as every integrator's start.
    """

    def __init__(self, params, settings=ContactSettings(), start=Start()):
        self.params, self.settings = params, settings
        settle = _mujoco_steps(settings.settle, settings, "the settling (settings.settle)")
        self.model = build_model(params, settings)
        self.data = mujoco.MjData(self.model)
        m, d = self.model, self.data
        self._dof = [int(m.joint(f"theta_{w}").dofadr[0]) for w in WHEELS]
        self._qpos = [int(m.joint(f"theta_{w}").qposadr[0]) for w in WHEELS]
        self._geom = [int(m.geom(f"wheel_{w}").id) for w in WHEELS]
        self._coulomb = None if settings.coulomb_speed is None else _CoulombFriction(self)
        self._warnings = d.warning.number  # MuJoCo's counts of each warning (a view)
        self._unstable = [index for _, index in _UNSTABLE]
        self._force = np.empty(6)
        checks.of_type("start", start, Start, "such as Start(pose=(0.5, -0.2, 3.0))")
        at = {**dict(zip(POSE, perturbed(start.pose))), **dict(zip(VELOCITY, perturbed(start.velocity)))}
        position, phi = (at["x"], at["y"]), at["phi"]
        d.qpos[0:2] = position
        d.qpos[3:7] = math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2)
        self._advance(settle)
        d.qpos[0:2] = position  # the floor is the same everywhere: settling only sinks and tilts
        d.qvel[:] = 0.0
        d.qvel[0:2] = at["v"] * math.cos(phi), at["v"] * math.sin(phi)
        d.qvel[5] = at["omega"]  # body frame; the base is level to within the settling tilt
        rates = dict(zip(KINEMATIC, numeric.plant_rates(params)(phi, at["v"], at["omega"])))
        d.qvel[self._dof] = [rates[name] for name in WHEEL_ANGLES]
        d.time = 0.0
        self._phi = phi

    def _advance(self, n):
        start = self.data.time  # MuJoCo resets the clock with the state if it diverges
        if self._coulomb is not None:
            step = self._coulomb.step
            for _ in range(n):
                step()
        elif n > 0:
            mujoco.mj_step(self.model, self.data, n)
        if np.count_nonzero(self._warnings[self._unstable]):  # MuJoCo would reset and carry on
            bad = [name for name, index in _UNSTABLE if self._warnings[index]]
            raise SimulationError(f"MuJoCo reported an unstable simulation ({', '.join(bad)}) "
                                  f"in the {n} steps from t = {start:.6g} s")

    def _frame(self):
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.data.qpos[3:7])
        return rot.reshape(3, 3)

    def state(self):
        """{name: value} over x, y, phi, v, omega of C (ddmr.layout's POSE and VELOCITY): the
        quantities of ddmr's reduced model.

        phi is the heading of the base's forward axis, continued across +-pi from the last
        call; v the forward component of C's world velocity; omega the vertical component of
        the angular velocity, turned from the body frame (MuJoCo's qvel[3:6]) into the world's.
        """
        return dict(zip(POSE + VELOCITY, self._state(self._frame())))

    def _state(self, rot):
        """state()'s values in its order, from the base's rotation matrix rot (_frame()): the
        runs read every quantity of a sample from one rot."""
        d = self.data
        phi = math.atan2(rot[1, 0], rot[0, 0])
        phi = self._phi + math.remainder(phi - self._phi, 2 * math.pi)
        self._phi = phi
        v = d.qvel[0] * math.cos(phi) + d.qvel[1] * math.sin(phi)
        omega = float(rot[2] @ d.qvel[3:6])
        return float(d.qpos[0]), float(d.qpos[1]), phi, float(v), omega

    def wheel_angles(self):
        """{theta_R, theta_L}: the wheel angles relative to the base (rad)."""
        return dict(zip(WHEEL_ANGLES, self._wheel_angles()))

    def _wheel_angles(self):
        qpos = self.data.qpos
        return float(qpos[self._qpos[0]]), float(qpos[self._qpos[1]])

    def wheel_speeds(self):
        """Per wheel (right, left): (ground speed, surface speed, lateral speed), m/s.

        Ground speed: the forward speed of the wheel's centre over the floor; surface speed: R
        times the wheel's absolute spin about its axle (equal to the ground speed when the wheel
        rolls); lateral: the sideways speed of its contact point (zero when it does not skid).
        """
        return self._wheel_speeds(self._frame())

    def _wheel_speeds(self, rot):
        """wheel_speeds() from rot (_frame()).  The sums and cross products of 3-vectors in
        floats (NumPy's call costs more than the arithmetic at this size); the six dot products
        NumPy's, in one call: a stack of (1, 3) @ (3, 1) runs the dot loop of `a @ b` on each
        (a BLAS dot may fuse its multiply-adds: the same bits as six `@`)."""
        p, qvel = self.params, self.data.qvel
        omega = rot @ qvel[3:6]
        heading = np.array([rot[0, 0], rot[1, 0], 0.0]) / math.hypot(rot[0, 0], rot[1, 0])
        h0, h1, h2 = heading.tolist()
        axle, w, (b0, b1, b2) = rot[:, 1].tolist(), omega.tolist(), qvel[0:3].tolist()
        a0, a1, a2 = axle
        down = (0.0, 0.0, -p.R)
        vectors = []   # per wheel: its centre's velocity, its spin, its floor point's velocity
        for sign, dof in zip((-1.0, 1.0), self._dof):
            t0, t1, t2 = _cross(w, (a0 * sign * p.L, a1 * sign * p.L, a2 * sign * p.L))
            centre = (b0 + t0, b1 + t1, b2 + t2)
            rate = float(qvel[dof])
            spin = (w[0] + a0 * rate, w[1] + a1 * rate, w[2] + a2 * rate)
            r0, r1, r2 = _cross(spin, down)
            vectors += (centre, spin, (centre[0] + r0, centre[1] + r1, centre[2] + r2))
        onto = ((h0, h1, h2), axle, (-h1, h0, 0.0)) * 2   # heading, axle, side, each wheel
        dots = np.array(vectors)[:, None, :] @ np.array(onto)[:, :, None]
        g_R, s_R, l_R, g_L, s_L, l_L = dots.ravel().tolist()
        return (g_R, p.R * s_R, l_R), (g_L, p.R * s_L, l_L)

    def wheel_forces(self):
        """Per wheel (right, left): (normal load, friction force magnitude), N, of the last step
        (MuJoCo's contact forces, or with coulomb_speed the friction ddmr applied); (0, 0) for a
        wheel off the floor."""
        if self._coulomb is None:
            return self._contact_forces()
        load, force = self._coulomb.load, self._coulomb.force.tolist()
        return ((float(load[0]), math.hypot(force[0], force[1])),
                (float(load[1]), math.hypot(force[2], force[3])))

    def _contact_forces(self):
        d, force = self.data, self._force
        out = [(0.0, 0.0), (0.0, 0.0)]
        if d.ncon:
            for i, pair in enumerate(d.contact.geom.tolist()):
                for j, wheel in enumerate(self._geom):
                    if wheel in pair:
                        mujoco.mj_contactForce(self.model, d, i, force)
                        out[j] = (float(force[0]), math.hypot(force[1], force[2]))
        return tuple(out)

    def tilt(self):
        """Angle (rad) between the base's vertical axis and the world's (0: level)."""
        return _tilt(self._frame())

    def step(self, tau_R, tau_L, duration):
        """Apply the wheel torques (N m), held, for `duration` (a whole number of steps).

        Raises SimulationError if MuJoCo reports an unstable simulation.
        """
        self._drive(tau_R, tau_L, self._steps(duration))

    def _steps(self, duration):
        """The MuJoCo steps of step(duration), or ValueError if it is not a whole number."""
        n = _mujoco_steps(duration, self.settings, "a step")
        if n < 1 or not math.isclose(n * self.settings.timestep, duration, rel_tol=1e-9):
            raise ValueError(f"duration must be a whole number of timesteps "
                             f"({self.settings.timestep:g} s), got {duration!r}")
        return n

    def _drive(self, tau_R, tau_L, n):
        self.data.ctrl[:] = tau_R, tau_L
        self._advance(n)


def _tilt(rot):
    return math.acos(min(1.0, float(rot[2, 2])))


#: A wheel slips when its contact point moves over the floor faster than this (m/s).  Under
#: the no-slip settings the contacts creep far slower (extensions/07 asserts so).
SLIP_SPEED = 0.01


@dataclasses.dataclass(frozen=True, eq=False)
class ContactRun:
    """A closed loop run in MuJoCo: what closed_loop_run returns.

    Attributes
    ----------
    sim : ddmr.simulation.Simulation
        The states read from MuJoCo and the signals the controller computed, on the grid of the
        run it was sampled as; ``tau_R`` and ``tau_L`` are the torques applied (after any
        clipping).  ``sim.settings["kind"]`` is ``"mujoco"``.
    tau_command : numpy.ndarray
        The torques the controller asked for, (n, 2): right, left (N m).
    ground_speed, surface_speed, lateral_speed : numpy.ndarray
        Robot.wheel_speeds() per sample, (n, 2) each (m/s).
    normal_load, friction_force : numpy.ndarray
        Robot.wheel_forces() per sample, (n, 2) each (N).
    tilt : numpy.ndarray
        Robot.tilt() per sample, (n,) (rad).
    friction : float
        The wheel-floor friction coefficient of the run.
    """

    sim: Simulation
    tau_command: np.ndarray
    ground_speed: np.ndarray
    surface_speed: np.ndarray
    lateral_speed: np.ndarray
    normal_load: np.ndarray
    friction_force: np.ndarray
    tilt: np.ndarray
    friction: float

    def slip_speed(self):
        """Speed of each wheel's contact point over the floor (n, 2), m/s."""
        return np.hypot(self.surface_speed - self.ground_speed, self.lateral_speed)

    def slipping(self, threshold=SLIP_SPEED):
        """Per sample: True where a wheel's slip speed exceeds threshold (m/s)."""
        return np.any(self.slip_speed() > checks.real("threshold", threshold, arrays=False), axis=1)

    def slip_duration(self, threshold=SLIP_SPEED):
        """Time (s) during which a wheel slips: the number of slipping samples times the step."""
        return float(np.count_nonzero(self.slipping(threshold)) * (self.sim.t[1] - self.sim.t[0]))

    def until(self, t_end):
        """The run up to t_end (s), as if it had stopped there (every array cut at t_end, as
        Simulation.until cuts its record)."""
        sim = self.sim.until(t_end)
        n = len(sim.t)
        return dataclasses.replace(self, sim=sim, **{f.name: getattr(self, f.name)[:n]
                                                     for f in dataclasses.fields(self)
                                                     if isinstance(getattr(self, f.name), np.ndarray)})

    def friction_use(self):
        """|friction force| / (friction x normal load) per wheel (n, 2): 1 on the cone's edge."""
        with np.errstate(divide="ignore", invalid="ignore"):
            use = self.friction_force / (self.friction * self.normal_load)
        return np.where(self.normal_load > 0, use, np.nan)


def _check_sampled(like):
    if not isinstance(like, Simulation) or like.settings.get("kind") != "sampled" \
            or like.settings.get("derivative") != "exact" or like.loop.plant_point != "C":
        raise ValueError("like must be a ddmr Simulation from simulate_sampled with "
                         "Sampling(derivative='exact') and plant_point 'C', got "
                         f"{like!r}")


def _samples(like, t_final, settings):
    """How many of like's samples a MuJoCo run keeps (up to t_final), its work checked first."""
    n = len(like.t) if t_final is None else like.samples_until(t_final, name="t_final")
    _mujoco_steps(settings.settle + (n - 1) * like.settings["step"], settings,
                  "the run (its settling and its samples)")
    return n


def open_loop(like, settings=ContactSettings(), t_final=None):
    """The torques of the sampled ddmr run `like`, replayed open loop in MuJoCo.

    Each torque pair is held for one sample, as in `like`, whose states are therefore the
    reduced model's answer to the same torques.  Returns MuJoCo's states on like's grid (up to
    t_final, default all): {name: array (n,)} over x, y, phi, v, omega of C.
    """
    _check_sampled(like)
    n = _samples(like, t_final, settings)
    robot = Robot(like.params, settings, like.start)
    steps = robot._steps(like.settings["step"]) if n > 1 else 0
    out = []
    for k in range(n):
        out.append(robot._state(robot._frame()))
        if k < n - 1:
            robot._drive(like.tau_R[k], like.tau_L[k], steps)
    return {name: np.array(column) for name, column in zip(POSE + VELOCITY, zip(*out))}


#: What a MuJoCo run reads at a sample, in order: Robot._state's, Robot._wheel_angles', like's.
_READ = POSE + VELOCITY + WHEEL_ANGLES + REFERENCE_POSE
#: ContactRun's pairs from Robot.wheel_speeds() and Robot.wheel_forces(), in their order per wheel.
_SPEEDS = ("ground_speed", "surface_speed", "lateral_speed")
_FORCES = ("normal_load", "friction_force")


def _read_only(column):
    column = np.ascontiguousarray(column, dtype=float)
    column.flags.writeable = False
    return column


def closed_loop_run(like, settings=ContactSettings(), torque_limit=None, t_final=None,
                    start=None):
    """ddmr's controller driving the MuJoCo robot, sampled as the ddmr run `like`.

    At each sample t_k of `like` (up to t_final) the controller of like's configuration
    (ddmr.numeric.controller: the law (27) and the torque law (11)) reads C's state from MuJoCo
    and the reference pose of `like` (the reference does not depend on the plant); the torques,
    clipped to +-torque_limit if given, are held until t_{k+1}.

    Parameters
    ----------
    like : ddmr.simulation.Simulation
        A run of ``simulate_sampled(derivative="exact")`` with plant_point ``"C"``: its grid,
        step, parameters, law, reference and start are the MuJoCo run's.
    settings : ContactSettings, optional
        The floor, contacts and MuJoCo step (default: ``ContactSettings()``, the no-slip floor).
    torque_limit : float, optional
        Clip each torque to +-torque_limit (N m), > 0; default: no clipping.
    t_final : float, optional
        Stop at the last sample of `like` at or before t_final (s); default: like's end.
    start : ddmr.scenario.Start, optional
        Start the robot at start.pose and start.velocity instead of where `like` starts (a
        perturbed start); its reference pose must be like's (the reference is like's).

    Returns
    -------
    ContactRun
        The run: its Simulation, the commanded torques, the wheels' speeds, loads and friction
        forces, and the base's tilt, per sample.

    Raises
    ------
    ValueError
        If `like` is not such a run, or torque_limit, t_final or start is not valid (the message
        names it).
    ddmr.simulation.SimulationError
        If MuJoCo reports an unstable simulation, or the Coulomb friction of a step does not
        converge.

    Examples
    --------
    Not run by the doctests (MuJoCo is optional and slow; tests/test_contact_model.py and
    extensions/07 run it).  The first 0.5 s of the paper's scenario on the no-slip floor:

    >>> from ddmr.simulation import simulate_sampled
    >>> from ddmr.simulation import Sampling
    >>> like = simulate_sampled(t_final=0.5, sampling=Sampling(derivative="exact"))  # doctest: +SKIP
    >>> run = closed_loop_run(like)  # doctest: +SKIP
    >>> len(run.sim.t), run.slip_duration()  # doctest: +SKIP
    (501, 0.0)
    """
    _check_sampled(like)
    if torque_limit is not None:
        torque_limit = checks.real("torque_limit", torque_limit, arrays=False)
    n = _samples(like, t_final, settings)
    start = like.start if start is None else checks.of_type(
        "start", start, Start, "such as dataclasses.replace(like.start, pose=(0.01, 0.0, 0.0))")
    if start.reference_pose != like.start.reference_pose:
        raise ValueError(f"start.reference_pose must be like's, {like.start.reference_pose}: the "
                         f"MuJoCo run follows like's reference, got {start.reference_pose}")
    control = numeric.controller(like.params, like.loop)
    robot = Robot(like.params, settings, start)
    steps = robot._steps(like.settings["step"]) if n > 1 else 0
    pick_state = picker(STATE_NAMES, _READ)
    outputs = LAW_OUTPUTS + TORQUE_OUTPUTS
    right, left = (outputs.index(name) for name in TORQUE_OUTPUTS)
    reference_pose = [getattr(like, name) for name in REFERENCE_POSE]
    rows = []   # a tuple per sample, in the order of `names` below
    for k in range(n):
        rot = robot._frame()
        read = robot._state(rot) + robot._wheel_angles() + tuple(c[k] for c in reference_pose)
        state = pick_state(read)
        values = check_reference(like.reference, like.t[k])
        out = control(*arguments(state, values))
        command = out[right], out[left]
        tau = command if torque_limit is None else \
            tuple(min(max(c, -torque_limit), torque_limit) for c in command)
        (speeds_R, speeds_L), (forces_R, forces_L) = robot._wheel_speeds(rot), robot.wheel_forces()
        rows.append(state + tuple(out) + tuple(tau) + (values.v_r, values.omega_r) + speeds_R
                    + speeds_L + forces_R + forces_L + (_tilt(rot),))
        if k < n - 1:
            robot._drive(*tau, steps)
    names = (STATE_NAMES + outputs + ("tau_R", "tau_L", "v_r", "omega_r")
             + tuple((name, j) for j in (0, 1) for name in _SPEEDS)
             + tuple((name, j) for j in (0, 1) for name in _FORCES) + ("tilt",))
    table = np.array(rows, dtype=float)
    pairs = {"tau_command": list(TORQUE_OUTPUTS),
             **{name: [(name, 0), (name, 1)] for name in _SPEEDS + _FORCES}}
    arrays = {name: _read_only(table[:, names.index(name)]) for name in STATE_NAMES + SIGNAL_NAMES}
    sim = Simulation(t=_read_only(like.t[:n]), params=like.params, reference=like.reference,
                     start=start, loop=like.loop,
                     settings=dict(like.settings, kind="mujoco", t_final=float(like.t[n - 1]),
                                   contact=dataclasses.asdict(settings), torque_limit=torque_limit),
                     **arrays)
    return ContactRun(sim, **{name: _read_only(table[:, [names.index(c) for c in columns]])
                              for name, columns in pairs.items()},
                      tilt=_read_only(table[:, names.index("tilt")]), friction=settings.friction)
