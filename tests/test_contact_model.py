"""ddmr.contact_model: the MJCF model compiled from the parameters, reading MuJoCo's state, the
first-order convergence to the no-slip model, the tip-over limit, the regularized Coulomb
friction in MuJoCo (against MuJoCo's own friction, which hops while it slides), bad input, and
the import without MuJoCo.  The parts without MuJoCo: tests/test_mjcf.py, tests/test_coulomb.py."""
import dataclasses
import math
import pathlib
import re
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from ddmr import TABLE_I, mjcf
from ddmr import contact_model as cm
from ddmr.layout import SimulationError
from ddmr.scenario import Start
from ddmr.simulation import Sampling, simulate, simulate_sampled

pytestmark = pytest.mark.slow  # MuJoCo

#: A robot unlike Table I, so that a number typed into the MJCF instead of taken from the
#: parameters shows up.
OTHER = dataclasses.replace(TABLE_I, m_a=7.0, m_w=0.3, I_a=0.25, I_m=0.002, I_w=0.003, L=0.15,
                            d=0.05, R=0.04)


@pytest.fixture(scope="module")
def short_run():
    """The first 0.5 s of the paper's scenario, ddmr's sampled loop (its defaults)."""
    return simulate_sampled(t_final=0.5, sampling=Sampling(derivative="exact"))


def test_open_loop_converges_at_first_order(short_run):
    """The same torques in MuJoCo and in the reduced model: with the step tied to the contact
    time constant (tau = 2 dt), the deviation from the no-slip model is first order in tau, so
    halving tau must halve it.  The tolerance comes from that law: the deviation at tau is
    predicted from the one at 2 tau as half of it, to 10 %.  (Measured: 2.002.)"""
    deviation = {}
    for tau in (2e-4, 4e-4):
        states = cm.open_loop(short_run, mjcf.ContactSettings(time_constant=tau, timestep=tau / 2))
        deviation[tau] = np.hypot(states["x"] - short_run.x, states["y"] - short_run.y).max()
    predicted = deviation[4e-4] / 2
    assert abs(deviation[2e-4] - predicted) < 0.1 * predicted, deviation
    travelled = np.hypot(np.diff(short_run.x), np.diff(short_run.y)).sum()
    assert travelled > 0.5 and deviation[2e-4] < 1e-3 * travelled  # it moved; the deviation is small


def test_mjcf_takes_every_number_from_the_parameters():
    """The compiled model's masses, inertias and geometry are the RobotParameters' (read back
    from MuJoCo, for a robot unlike Table I)."""
    p = OTHER
    model = cm.build_model(p, mjcf.ContactSettings(height_A=0.01, caster_ahead=0.3))
    base, right, left = (model.body(n) for n in ("base", "wheel_R", "wheel_L"))
    assert base.mass[0] == p.m_a and right.mass[0] == left.mass[0] == p.m_w
    assert np.allclose(base.inertia, [p.I_a / 2, p.I_a / 2, p.I_a])
    assert np.allclose(right.inertia, [p.I_m, p.I_w, p.I_m]) and np.allclose(left.inertia, right.inertia)
    assert np.allclose(base.ipos, [p.d, 0.0, 0.01 - p.R])        # A: d ahead of C, 1 cm up
    assert np.allclose(right.pos, [0.0, -p.L, 0.0]) and np.allclose(left.pos, [0.0, p.L, 0.0])
    assert model.geom("wheel_R").size[0] == p.R and model.body("base").pos[2] == p.R
    assert math.isclose(sum(model.body_mass), p.m)
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_state_reading_matches_the_motion():
    """v and omega read from MuJoCo agree with the finite differences of x, y, phi over one
    step (semi-implicit Euler: q_{k+1} = q_k + h qvel_{k+1}), with the robot heading 3 rad, so
    that reading the world-frame linear velocity in the body frame would fail; phi is continued
    across +-pi."""
    settings = mjcf.ContactSettings()
    robot = cm.Robot(TABLE_I, settings, Start(pose=(0.5, -0.2, 3.0), velocity=(1.0, 2.0)))
    start = robot.state()
    assert (start["x"], start["y"]) == (0.5, -0.2) and abs(start["phi"] - 3.0) < 1e-6
    assert abs(start["v"] - 1.0) < 1e-9 and abs(start["omega"] - 2.0) < 1e-6
    for _ in range(1000):  # 0.1 s at 2 rad/s: phi passes pi
        before = robot.state()
        robot.step(0.1, -0.05, settings.timestep)
        after = robot.state()
        h = settings.timestep
        v_fd = ((after["x"] - before["x"]) * math.cos(after["phi"])
                + (after["y"] - before["y"]) * math.sin(after["phi"])) / h
        assert abs(v_fd - after["v"]) < 1e-3
        assert abs((after["phi"] - before["phi"]) / h - after["omega"]) < 1e-3
    assert after["phi"] > math.pi
    (ground_R, surface_R, lateral_R), (ground_L, surface_L, lateral_L) = robot.wheel_speeds()
    assert abs(ground_R - surface_R) < 1e-3 and abs(ground_L - surface_L) < 1e-3  # rolling
    assert abs(lateral_R) < 1e-3 and abs(lateral_L) < 1e-3
    assert abs(ground_R - ground_L - 2 * TABLE_I.L * after["omega"]) < 1e-3  # the right wheel outside


@pytest.mark.parametrize("height_A", [0.0, TABLE_I.R])
def test_tip_acceleration(height_A):
    """Driving straight at 0.9 of tip_acceleration keeps the base level; at 1.1 the caster
    lifts and the base tilts back (MuJoCo against the angular-momentum bound)."""
    tilts = []
    for fraction in (0.9, 1.1):
        a = fraction * mjcf.tip_acceleration(TABLE_I, height_A)
        tau = a * (TABLE_I.m * TABLE_I.R**2 + 2 * TABLE_I.I_w) / (2 * TABLE_I.R)  # (10), straight
        robot = cm.Robot(TABLE_I, mjcf.ContactSettings(height_A=height_A))
        robot.step(tau, tau, 0.05)
        tilts.append(robot.tilt())
    assert tilts[0] < 1e-5 and tilts[1] > 1e-3, tilts


def test_mujoco_carries_the_static_loads():
    """At rest, MuJoCo's wheel loads are wheel_loads' (tests/test_mjcf.py holds the formula)."""
    wheel, _ = mjcf.wheel_loads(TABLE_I, mjcf.ContactSettings(caster_ahead=0.2))
    robot = cm.Robot(TABLE_I, mjcf.ContactSettings(caster_ahead=0.2))
    loads = [n for n, _ in robot.wheel_forces()]
    assert np.allclose(loads, wheel, rtol=1e-4, atol=0), loads


def test_bad_input():
    with pytest.raises(ValueError, match="like"):
        cm.closed_loop_run(simulate(t_final=0.01))  # a continuous run, not a sampled one
    with pytest.raises(ValueError, match="duration"):
        cm.Robot(TABLE_I).step(0.0, 0.0, 1.5e-4)


def test_unstable_simulation_is_an_error(tmp_path, monkeypatch):
    """MuJoCo resets a diverging simulation and goes on; here that is an error."""
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warning to MUJOCO_LOG.TXT in the working folder
    robot = cm.Robot(TABLE_I)
    with pytest.raises(SimulationError, match="unstable"):
        robot.step(1e30, -1e30, 0.01)


def test_only_contact_model_imports_mujoco():
    """Every other module of ddmr imports without MuJoCo."""
    code = ("import pkgutil, importlib, sys, ddmr\n"
            "names = [m.name for m in pkgutil.iter_modules(ddmr.__path__) if m.name != 'contact_model']\n"
            "for n in names: importlib.import_module('ddmr.' + n)\n"
            "assert 'mujoco' not in sys.modules, 'mujoco imported'\n"
            "print(len(names))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert int(out.stdout) >= 10


def test_coulomb_friction_rolls_below_the_limit_and_slides_at_mu_N():
    """Driving straight with Coulomb friction mu = 0.8: below the traction limit of the wheels'
    static load the wheels roll (contact speed far below SLIP_SPEED); above it they slide with a
    friction force mu N and normal loads near the static ones.  MuJoCo's own friction, pushed the
    same way, makes normal loads of many times the weight (the sliding wheel hops): the reason
    for the Coulomb model."""
    settings = mjcf.ContactSettings(friction=0.8, time_constant=5e-4, timestep=2.5e-4)
    coulomb = settings.replace(coulomb_speed=1e-3)
    wheel, _ = mjcf.wheel_loads(TABLE_I, coulomb)
    limit = 0.8 * wheel * TABLE_I.R
    robot = cm.Robot(TABLE_I, coulomb)
    robot.step(0.5 * limit, 0.5 * limit, 0.1)
    assert max(abs(s - g) + abs(lat) for g, s, lat in robot.wheel_speeds()) < cm.SLIP_SPEED / 10
    largest = {}
    for name, s in (("coulomb", coulomb), ("mujoco", settings)):
        robot = cm.Robot(TABLE_I, s)
        loads = []
        for _ in range(100):
            robot.step(1.5 * limit, 1.5 * limit, 1e-3)
            loads += [n for n, _ in robot.wheel_forces()]
        largest[name] = max(loads)
        if name == "coulomb":
            (n_R, f_R), (n_L, f_L) = robot.wheel_forces()
            assert math.isclose(f_R, 0.8 * n_R, rel_tol=1e-4) and math.isclose(f_L, 0.8 * n_L, rel_tol=1e-4)
            assert min(s - g for g, s, _ in robot.wheel_speeds()) > 10 * cm.SLIP_SPEED  # sliding
    assert largest["coulomb"] < 1.1 * wheel < 10 * wheel < largest["mujoco"], largest


def test_coulomb_friction_acts_on_the_slip_the_step_ends_with():
    """Turning at 1.5 m/s and 1.75 rad/s with a coarse step (1 ms) and high friction: the wheels
    creep no faster than the law allows (v_s F / (mu N), about 1e-5 m/s here).  Forces taken
    against the slip at the step's start configuration would leave a creep of h v omega
    (3 mm/s): the floor point moves along the wheel as the base turns."""
    settings = mjcf.ContactSettings(friction=20.0, time_constant=2e-3, timestep=1e-3, coulomb_speed=1e-3)
    robot = cm.Robot(TABLE_I, settings)
    creep = []
    for _ in range(1500):
        robot.step(0.3, 0.05, 1e-3)
        creep.append(max(abs(s - g) + abs(lat) for g, s, lat in robot.wheel_speeds()))
    v, omega = robot.state()["v"], robot.state()["omega"]
    assert v > 1.4 and omega > 1.6 and max(creep[100:]) < 2e-4, (v, omega, max(creep[100:]))


def test_without_mujoco_the_import_says_how_to_install():
    """ddmr installs without MuJoCo; importing contact_model then names the two ways to get it,
    the second with the version environment.txt pins."""
    pin = re.search(r"^mujoco==(\S+)$", (pathlib.Path(__file__).parent.parent / "environment.txt")
                    .read_text(), re.MULTILINE).group(1)
    code = ("import sys\nsys.modules['mujoco'] = None  # as if it were not installed\n"
            "try:\n    import ddmr.contact_model\nexcept ImportError as error:\n    print(error)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert 'pip install "ddmr[contact]"' in out and f"pip install mujoco=={pin}" in out, out


def test_closed_loop_run_from_another_start(short_run):
    """start moves the MuJoCo robot's start, nothing else; a bad one is named."""
    moved = cm.closed_loop_run(short_run, t_final=0.01, start=dataclasses.replace(
        short_run.start, pose=np.add(short_run.start.pose, (0.01, 0.0, 0.0))))
    plain = cm.closed_loop_run(short_run, t_final=0.01)
    assert math.isclose(moved.sim.x[0] - plain.sim.x[0], 0.01, rel_tol=1e-9) and moved.sim.y[0] == plain.sim.y[0]
    assert np.array_equal(moved.sim.x_r, plain.sim.x_r)  # the same reference
    assert moved.sim.start.pose[0] == plain.sim.start.pose[0] + 0.01 and plain.sim.start == short_run.start
    with pytest.raises(TypeError, match="start must be a Start"):
        cm.closed_loop_run(short_run, t_final=0.01, start=((0.0, 0.0), (0.0, 0.0)))
    with pytest.raises(ValueError, match="start.reference_pose must be like's"):
        cm.closed_loop_run(short_run, t_final=0.01, start=Start(reference_pose=(0.0, 0.0, 0.0)))


def test_a_run_until_a_time_is_the_run_stopped_there(short_run):
    """ContactRun.until(t) holds what a run with t_final = t holds: the same arrays, the same
    settling time and slip measures."""
    settings = mjcf.ContactSettings(friction=0.8, time_constant=1e-3, timestep=5e-4, coulomb_speed=2e-3)
    limit = mjcf.traction_limit(TABLE_I, 0.8)
    whole = cm.closed_loop_run(short_run, settings, torque_limit=limit)
    stopped = cm.closed_loop_run(short_run, settings, torque_limit=limit, t_final=0.3)
    cut = whole.until(0.3)
    assert len(cut.sim.t) == len(stopped.sim.t) == 301 and cut.sim.settings["t_final"] == stopped.sim.settings["t_final"]
    for name in ("x", "y_e", "tau_L"):
        assert np.array_equal(getattr(cut.sim, name), getattr(stopped.sim, name))
    for name in ("ground_speed", "normal_load", "tilt"):
        assert np.array_equal(getattr(cut, name), getattr(stopped, name))
    assert cut.slip_duration() == stopped.slip_duration() and len(whole.sim.t) == 501
    use = whole.friction_use()   # 1 on the friction cone's edge, where a wheel slips (this run
    # slips): at most a hair over it, the soft contact's regularisation (1.0003 here)
    assert use.shape == (501, 2) and 0.99 < np.nanmax(use) <= 1.001
    assert np.array_equal(cut.friction_use(), use[:301], equal_nan=True)


def test_closed_loop_run_records_the_robots_public_readings(short_run):
    """closed_loop_run reads a sample in one pass (one rotation matrix, rows of a table); its
    record must be, bit for bit, what Robot's public readings and the controller give sample by
    sample.  Coulomb friction with a torque limit that clips, so that every column differs."""
    from ddmr import numeric
    from ddmr.layout import (LAW_OUTPUTS, SIGNAL_NAMES, STATE_NAMES, TORQUE_OUTPUTS, arguments,
                             check_reference)

    settings = mjcf.ContactSettings(friction=0.8, time_constant=1e-3, timestep=5e-4, coulomb_speed=2e-3)
    run = cm.closed_loop_run(short_run, settings, torque_limit=0.3, t_final=0.05)
    robot, control = cm.Robot(TABLE_I, settings), numeric.controller(TABLE_I, short_run.loop)
    rows = []
    for k in range(len(run.sim.t)):
        state = {**robot.state(), **robot.wheel_angles(),
                 **{name: getattr(short_run, name)[k] for name in ("x_r", "y_r", "phi_r")}}
        values = check_reference(short_run.reference, short_run.t[k])
        out = dict(zip(LAW_OUTPUTS + TORQUE_OUTPUTS,
                       control(*arguments([state[name] for name in STATE_NAMES], values))))
        command = [out[name] for name in TORQUE_OUTPUTS]
        tau = [min(max(c, -0.3), 0.3) for c in command]
        row = {**state, **out, "tau_R": tau[0], "tau_L": tau[1], "v_r": values.v_r,
               "omega_r": values.omega_r, "tau_command": command, "tilt": robot.tilt()}
        row.update(zip(("ground_speed", "surface_speed", "lateral_speed"), zip(*robot.wheel_speeds())))
        row.update(zip(("normal_load", "friction_force"), zip(*robot.wheel_forces())))
        rows.append(row)
        robot.step(*tau, 1e-3)
    assert any(abs(c) > 0.3 for row in rows for c in row["tau_command"])  # it clips
    for name in STATE_NAMES + SIGNAL_NAMES:
        assert getattr(run.sim, name).tobytes() == np.array([row[name] for row in rows]).tobytes(), name
    for name in ("tau_command", "ground_speed", "surface_speed", "lateral_speed", "normal_load",
                 "friction_force", "tilt"):
        assert getattr(run, name).tobytes() == np.array([row[name] for row in rows]).tobytes(), name


def test_wheel_speeds_give_the_bits_of_the_vector_formulas():
    """Robot.wheel_speeds does its 3-vector sums and cross products in floats, for speed: the
    same operations as the NumPy vector formulas (the dot products NumPy's in both), the same
    bits, on a robot turning and sliding (Coulomb friction 0.2, torques over its limit)."""
    settings = mjcf.ContactSettings(friction=0.2, time_constant=1e-3, timestep=5e-4, coulomb_speed=2e-3)
    robot, p = cm.Robot(TABLE_I, settings, Start(pose=(0.0, 0.0, 2.0), velocity=(0.5, 1.0))), TABLE_I
    for _ in range(20):
        robot.step(1.0, -0.5, 5e-3)
        rot, d = robot._frame(), robot.data
        omega = rot @ d.qvel[3:6]
        heading = np.array([rot[0, 0], rot[1, 0], 0.0]) / math.hypot(rot[0, 0], rot[1, 0])
        side = np.array([-heading[1], heading[0], 0.0])
        expected = []
        for sign, dof in zip((-1.0, 1.0), robot._dof):
            centre = d.qvel[0:3] + np.cross(omega, rot[:, 1] * sign * p.L)
            spin = omega + rot[:, 1] * d.qvel[dof]
            contact = centre + np.cross(spin, (0.0, 0.0, -p.R))
            expected.append((heading @ centre, p.R * (spin @ rot[:, 1]), side @ contact))
        assert np.array(robot.wheel_speeds()).tobytes() == np.array(expected).tobytes()
    assert max(abs(s - g) for g, s, _ in robot.wheel_speeds()) > 10 * cm.SLIP_SPEED  # sliding
