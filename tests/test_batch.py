"""ddmr.batch: agreement with the solve_ivp path, independence of runs, mismatch, limits,
disturbances, divergence reported by index, and bad input.

The expected trajectories come from ddmr.simulation (solve_ivp) or from a scalar closed loop
written here with scipy and the modules the batch builds on (ddmr.control, ddmr.dynamics), never
from ddmr.batch itself.
"""
import dataclasses
import math
import re

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import _symbolic
from ddmr import TABLE_I, batch, metrics, numeric, simulation
from ddmr.batch import FixedStep, Torques
from ddmr.codegen import LoopConfig
from ddmr.layout import LAW_OUTPUTS, STATE_NAMES
from ddmr.scenario import REFERENCE_POSE0, Start, paper_reference
from ddmr.simulation import Sampling

MISMATCHED = dataclasses.replace(TABLE_I, m_a=13.0, I_a=0.3, d=0.05, R=0.02)


@pytest.fixture(scope="module")
def main_runs():
    """The main scenario by the batch (its default method and step) and by solve_ivp."""
    run = batch.simulate_batch(TABLE_I, solver=FixedStep(output_step=0.01))
    return run, simulation.simulate(t_eval=run.t)


@pytest.mark.slow
def test_main_scenario_agrees_with_solve_ivp_to_1e_6_in_every_state(main_runs):
    run, reference = main_runs
    for name in STATE_NAMES:
        assert np.max(np.abs(run[name][0] - getattr(reference, name))) < 1e-6, name
    for name in ("u1", "u2", "tau_R", "tau_L", "x_e", "y_e", "phi_e", "e4", "e5"):
        np.testing.assert_allclose(run[name][0], getattr(reference, name), rtol=0, atol=1e-5)


@pytest.mark.slow
def test_point_A_plant_agrees_with_solve_ivp():
    point_A = LoopConfig(plant_point="A")
    run = batch.simulate_batch(TABLE_I, loop=point_A, t_final=4.0)
    reference = simulation.simulate(loop=point_A, t_final=4.0, t_eval=run.t)
    for name in STATE_NAMES:
        assert np.max(np.abs(run[name][0] - getattr(reference, name))) < 1e-6, name


@pytest.mark.slow
def test_rk4_agrees_too_and_the_methods_agree_with_each_other():
    rk4 = batch.simulate_batch(TABLE_I, solver=FixedStep(tableau="RK4", step=2.5e-3), t_final=1.0)
    dop = batch.simulate_batch(TABLE_I, t_final=1.0)
    for name in STATE_NAMES:
        assert np.max(np.abs(rk4[name] - dop[name])) < 1e-6, name


def scalar_closed_loop(plant, controller, t_final, torque_limit=math.inf, disturbance=(0.0, 0.0),
                       point="C"):
    """One run written out with scipy: the plant's reduced dynamics, the controller's law and (11),
    lambdified straight from the symbolic modules (tests/_symbolic.py), not by ddmr.numeric."""
    law = _symbolic.law(controller)
    torques = _symbolic.torques(controller)
    nu_dot = _symbolic.nu_dot(plant)
    d = plant.d if point == "A" else 0.0

    def rhs(t, s):
        x, y, ph, v, w, _, _, xr, yr, pr = s
        vr, wr, vrd, wrd = paper_reference(t)
        u1, u2 = law(x, y, ph, v, w, xr, yr, pr, vr, wr, vrd, wrd)[:2]
        tR, tL = (min(max(tau, -torque_limit), torque_limit) for tau in torques(v, w, u1, u2))
        vd, wd = nu_dot(v, w, tR - disturbance[0], tL - disturbance[1])
        return [v * math.cos(ph) - d * w * math.sin(ph), v * math.sin(ph) + d * w * math.cos(ph), w,
                vd, wd, (v + plant.L * w) / plant.R, (v - plant.L * w) / plant.R,
                vr * math.cos(pr), vr * math.sin(pr), wr]

    times = np.linspace(0.0, t_final, 26)
    sol = solve_ivp(rhs, (0, t_final), [0.0] * 7 + list(REFERENCE_POSE0), method="DOP853", rtol=1e-11, atol=1e-12,
                    t_eval=times)
    return times, sol.y


@pytest.mark.slow
def test_each_run_has_its_own_plant_controller_limit_and_disturbance():
    # four runs at once; each checked against its own scalar loop
    plants = [TABLE_I, MISMATCHED, TABLE_I, MISMATCHED]
    controllers = [TABLE_I, TABLE_I, dataclasses.replace(TABLE_I, k1=2.0, k3=4.0), MISMATCHED]
    limits = [np.inf, np.inf, 1.5, np.inf]
    dist = (np.array([0.0, 0.05, 0.0, -0.02]), np.array([0.0, -0.03, 0.0, 0.01]))
    run = batch.simulate_batch(plants, controllers, t_final=1.0,
                               solver=FixedStep(output_step=0.04, step=0.002),
                               torques=Torques(limit=limits, disturbance=lambda t: dist))
    for i in range(4):
        times, states = scalar_closed_loop(plants[i], controllers[i], 1.0, limits[i],
                                           (dist[0][i], dist[1][i]))
        np.testing.assert_allclose(run.t, times)
        tolerance = 1e-4 if np.isfinite(limits[i]) else 1e-7  # the clipped run is not smooth
        for j, name in enumerate(STATE_NAMES):
            assert np.max(np.abs(run[name][i] - states[j])) < tolerance, (i, name)
    assert run.peak_abs_tau[2] == pytest.approx(1.5)
    assert run.peak_abs_tau_cmd[2] > 1.5


def test_parameter_arrays_equal_a_list_of_parameters():
    masses = np.array([8.0, 10.0, 12.5])
    mapping = batch.parameter_arrays(TABLE_I, m_a=masses)
    listed = [dataclasses.replace(TABLE_I, m_a=m) for m in masses]
    a = batch.simulate_batch(mapping, TABLE_I, t_final=1.0)
    b = batch.simulate_batch(listed, TABLE_I, t_final=1.0)
    for name in STATE_NAMES:
        np.testing.assert_array_equal(a[name], b[name])


def test_runs_do_not_depend_on_the_other_runs_of_the_batch():
    one = batch.simulate_batch(MISMATCHED, TABLE_I, t_final=2.0)
    many = batch.simulate_batch([TABLE_I, MISMATCHED, TABLE_I], TABLE_I, t_final=2.0)
    for name in STATE_NAMES:
        np.testing.assert_allclose(many[name][1], one[name][0], rtol=1e-13, atol=1e-13)


def test_a_diverging_run_is_reported_by_index_and_the_others_go_on():
    # a plant 30 times lighter than the controller believes: its loop is 30 times faster than the
    # controller's gains say, beyond the step's stability limit where step_limit cannot see it
    wild = dataclasses.replace(TABLE_I, **{f: getattr(TABLE_I, f) / 30
                                           for f in ("m_a", "m_w", "I_a", "I_m", "I_w")})
    run = batch.simulate_batch([TABLE_I, wild, MISMATCHED], TABLE_I, t_final=2.0)
    assert run.diverged.tolist() == [False, True, False]
    assert np.isnan(run.t_diverged[[0, 2]]).all() and 0 < run.t_diverged[1] <= 2.0
    late = run.t >= run.t_diverged[1]
    assert np.isnan(run["x"][1][late]).all() and np.isfinite(run["x"][1][~late]).all()
    alone = batch.simulate_batch([TABLE_I, MISMATCHED], TABLE_I, t_final=2.0)
    for name in STATE_NAMES:
        np.testing.assert_allclose(run[name][[0, 2]], alone[name], rtol=1e-13, atol=1e-13)
    assert math.isnan(metrics.settle_time(run)[1])


@pytest.mark.slow
def test_settling_time_agrees_with_key_numbers(main_runs):
    run, sim = main_runs
    assert metrics.settle_time(run)[0] == pytest.approx(metrics.settle_time(sim), abs=2e-3)


@pytest.mark.slow
def test_one_settling_time_for_a_run_and_a_batch():
    """metrics.settle_time: a run that starts on the reference never leaves the band (0.0, as for
    a Simulation); a batch's time is the sampled run's linear interpolation of the same margin."""
    v_r, omega_r, _, _ = paper_reference(0.0)
    on_reference = dict(start=Start(REFERENCE_POSE0, (v_r, omega_r), REFERENCE_POSE0), t_final=2.0)
    assert metrics.settle_time(batch.simulate_batch([TABLE_I] * 2, **on_reference)).tolist() == [0.0, 0.0]
    assert metrics.settle_time(simulation.simulate(**on_reference)) == 0.0
    sampled = simulation.simulate_sampled(t_final=3.0, sampling=Sampling(step=0.02, derivative="exact"))
    margin = metrics.settle_margin({n: getattr(sampled, n) for n in ("x_e", "y_e", "phi_e")})
    last = np.flatnonzero(margin >= 0)[-1]
    assert sampled.t[last] < metrics.settle_time(sampled) < sampled.t[last + 1]
    run = batch.simulate_batch(t_final=3.0)
    assert metrics.settle_time(run)[0] == pytest.approx(metrics.settle_time(sampled), abs=0.02)


def test_point_A_law_runs_in_the_batch_like_its_scalar_version():
    loop = LoopConfig(law="point_A", plant_point="A")
    run = batch.simulate_batch(TABLE_I, loop=loop, t_final=1.0)
    law = numeric.control_law(TABLE_I, loop)
    for j in (0, 10, 50):
        vr, wr, vrd, wrd = paper_reference(run.t[j])
        state = [run[n][0][j] for n in ("x", "y", "phi", "v", "omega", "x_r", "y_r", "phi_r")]
        expected = law(*state, vr, wr, vrd, wrd)
        got = [run[n][0][j] for n in LAW_OUTPUTS]
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(plant_params=[TABLE_I] * 3, controller_params=[TABLE_I] * 2), "same number of runs"),
    (dict(plant_params=batch.parameter_arrays(TABLE_I, m_a=[10.0, 11.0]),
          torques=Torques(limit=[1, 2, 3])), "same number of runs"),
    (dict(start=Start(pose=([0.0, 0.1], 0.0, 0.0)), plant_params=[TABLE_I] * 3),
     "same number of runs"),
    (dict(plant_params=[]), "empty"),
    (dict(plant_params=batch.parameter_arrays(TABLE_I, R=[])), "empty"),
    (dict(plant_params=batch.parameter_arrays(TABLE_I, R=[0.02, math.nan])), r"\['R'\]\[1\]"),
    (dict(plant_params=batch.parameter_arrays(TABLE_I, m_a=[10.0, -1.0])), r"\['m_a'\]\[1\]"),
    (dict(controller_params=batch.parameter_arrays(TABLE_I, k1=math.inf)), "k1"),
    (dict(plant_params={"m_a": 10.0}), "missing"),
    (dict(torques=Torques(disturbance=lambda t: (0.1,))), "disturbance"),
    (dict(torques=Torques(disturbance=lambda t: (math.nan, 0.0))), "disturbance"),
    (dict(t_final=0.0), "t_final"),
    (dict(record=("x", "speed")), "record"),
    (dict(reference=lambda t: (2.0, math.nan, 0.0, 0.0)), "reference"),
    (dict(loop=LoopConfig(law="point_A"), controller_params=dataclasses.replace(TABLE_I, d=0.0)),
     r"controller's d \(the point-A law needs d > 0"),
])
def test_bad_input_raises_value_error_naming_it(kwargs, message):
    kwargs.setdefault("t_final", 0.1)
    with pytest.raises(ValueError, match=message):
        batch.simulate_batch(**kwargs)


@pytest.mark.parametrize("make, message", [
    (lambda: Start(pose=(0.0, math.nan, 0.0)), r"pose y must be finite"),
    (lambda: Start(velocity=(0.0,)), "velocity must have 2 entries"),
    (lambda: Torques(limit=-1.0), "torque limit must be > 0"),
    (lambda: Torques(limit=[1.0, math.nan]), r"torque limit\[1\] must be not NaN"),
    (lambda: Torques(disturbance=0.1), "disturbance must be None or callable"),
    (lambda: FixedStep(step=math.inf), "step must be finite"),
    (lambda: FixedStep(tableau="Euler"), "tableau must be one of"),
    (lambda: LoopConfig(law="unknown"), "law must be one of"),
    (lambda: LoopConfig(plant_point="B"), "plant_point must be one of"),
])
def test_bad_options_are_refused_by_their_records(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("kwargs, name", [
    (dict(plant_params=[TABLE_I, "robot"]), r"plant_params\[1\]"), (dict(plant_params="robot"), "plant_params"),
    (dict(start=((0.0, 0.0, 0.0), (0.0, 0.0))), "start"), (dict(loop="point_A"), "loop"),
    (dict(torques=2.0), "torques"), (dict(solver={"step": 0.01}), "solver"),
])
def test_an_input_of_the_wrong_type_is_a_type_error_naming_it(kwargs, name):
    with pytest.raises(TypeError, match=rf"^{name} must be a"):
        batch.simulate_batch(t_final=0.1, **kwargs)


def test_result_refuses_unrecorded_names():
    run = batch.simulate_batch(TABLE_I, t_final=0.1, record=("x_e",))
    with pytest.raises(KeyError, match="recorded"):
        run["tau_R"]

# --- bad input, interruptions, odd installs -----------------------------------------------------

@pytest.mark.slow
def test_the_batch_settles_with_a_two_pi_offset():
    run = batch.simulate_batch(start=Start(pose=([0.0, 0.0], [0.0, 0.0], [0.0, 2 * math.pi])))
    times = metrics.settle_time(run)
    assert np.all(np.isfinite(times)) and times[0] == pytest.approx(times[1], abs=1e-6)
    assert np.all(np.abs(run["phi_e"]) <= math.pi)


def test_a_disturbance_that_changes_shape_names_the_time():
    def disturbance(t):
        return (0.0, 0.0) if t < 1.0 else (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"disturbance.*t = 1"):
        batch.simulate_batch(t_final=2.0, torques=Torques(disturbance=disturbance))


# --- hostile input -------------------------------------------------------------------------------

def test_a_reference_nan_is_named_with_its_time_not_taken_for_divergence():
    def nan_from_half(t):
        return (math.nan if 0.5 <= t < 0.52 else 2.0, 2.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"reference must return 4 finite numbers .*\(nan, 2\.0, "
                                         r"0\.0, 0\.0\), with a value that is not a finite number, "
                                         r"at t = 0\.5\b"):
        batch.simulate_batch([TABLE_I] * 3, reference=nan_from_half, t_final=1.0)


def test_a_run_whose_parameters_cannot_be_computed_with_is_named():
    with pytest.raises(ValueError, match=r"the parameters \(run 1\) .*MAX_WHEEL_CONDITION.*L = 1e-12"):
        batch.simulate_batch(batch.parameter_arrays(TABLE_I, L=[0.1, 1e-12, 0.2]), t_final=0.1)
    with pytest.raises(ValueError, match=r"the controller's parameters .*L = 1e-30"):
        batch.simulate_batch(TABLE_I, dataclasses.replace(TABLE_I, L=1e-30), t_final=0.1)


def test_a_run_that_starts_beyond_the_state_limit_is_named():
    with pytest.raises(ValueError, match=r"run 1 starts beyond state_limit = 1e\+06: x = 2e\+06"):
        batch.simulate_batch(start=Start(pose=([0.0, 2e6], [0.0, 0.0], [0.0, 0.0])), t_final=0.1)


def test_a_batch_too_large_for_memory_is_refused_before_allocating(monkeypatch):
    # the case of the issue: 21 arrays of 3.7 GiB each, which met the OOM killer
    if batch.memory_limit() is None or batch.memory_limit() > 100 * 2**30:
        pytest.skip("a machine with more than 200 GiB of memory, or one that does not say")

    def allocating(*args):   # were the check missing, fail here instead of meeting the OOM killer
        raise AssertionError("simulate_batch began to allocate the recorded signals")
    monkeypatch.setattr(batch, "_Recorder", allocating)
    with pytest.raises(ValueError, match=r"1000000 runs .*need about 79\.9 GiB, more than the limit"):
        batch.simulate_batch(batch.parameter_arrays(m_a=np.full(10**6, 10.0)))


@pytest.mark.slow
def test_the_memory_estimate_bounds_what_a_batch_allocates(monkeypatch):
    import tracemalloc
    masses = np.linspace(9.0, 11.0, 1000)
    estimates = []
    original = batch._check_memory

    def recording(n, n_out, record):
        estimates.append(n * (8 * len(record) * (n_out + 1) + batch.WORK_BYTES_PER_RUN))
        return original(n, n_out, record)
    monkeypatch.setattr(batch, "_check_memory", recording)
    batch.simulate_batch([TABLE_I] * 2, t_final=0.1)    # the generated functions, outside the count
    for record in (batch.RECORDABLE, ("x",)):
        tracemalloc.start()
        batch.simulate_batch(batch.parameter_arrays(m_a=masses), t_final=0.5, record=record)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert peak <= estimates[-1] <= 1.5 * peak, record
    monkeypatch.setattr(batch, "memory_limit", lambda: estimates[-1] - 1)
    with pytest.raises(ValueError, match=r"1000 runs recording 1 signals at 26 output times need about "
                                         r".* GiB, more than the limit of .* GiB"):
        batch.simulate_batch(batch.parameter_arrays(m_a=masses), t_final=0.5, record=("x",))


# --- the step against the explicit method's stability limit (issue 34, failure 5) -------------------

STIFF = dataclasses.replace(TABLE_I, k1=250.0, k2=250.0, k3=250.0, k4=250.0)


@pytest.mark.parametrize("engine", ["numpy", pytest.param("compiled", marks=pytest.mark.slow)])
def test_gains_beyond_what_the_step_resolves_are_flagged_with_no_numbers(engine):
    # at 0.02 s these gains gave diverged=False, x off by 0.078 m and a peak torque of 3565 N m
    # against 3076 (a step of 0.002 s): a plausible wrong run
    solver = FixedStep(engine=engine)
    run = batch.simulate_batch([TABLE_I, STIFF, MISMATCHED], t_final=0.5, solver=solver)
    assert run.too_coarse.tolist() == [False, True, False] and not run.diverged.any()
    assert re.fullmatch(r"step 0\.02 s is too large for run 1's gains \(k1 = 250, k2 = 250, "
                        r"k3 = 250, k4 = 250\) with DOP853: .* allows steps up to 0\.01\d+ s .*",
                        run.settings["too_coarse"])
    for name in batch.RECORDABLE:
        assert np.isnan(run[name][1]).all(), name
    assert np.isnan([run.final["x"][1], run.peak_abs_tau[1], run.peak_abs_tau_cmd[1]]).all()
    assert math.isnan(metrics.settle_time(run)[1])
    others = batch.simulate_batch([TABLE_I, MISMATCHED], t_final=0.5, solver=solver)
    assert not others.too_coarse.any() and others.settings["too_coarse"] is None
    for name in batch.RECORDABLE:
        np.testing.assert_allclose(run[name][[0, 2]], others[name], rtol=1e-13, atol=1e-13)


@pytest.mark.slow
def test_gains_within_the_limit_run_and_agree_with_a_fine_step():
    gains = dataclasses.replace(TABLE_I, k1=150.0, k2=150.0, k3=150.0, k4=150.0)
    coarse = batch.simulate_batch(gains, t_final=2.0, record=("x", "y"))
    fine = batch.simulate_batch(gains, t_final=2.0, record=("x", "y"),
                                solver=FixedStep(step=0.001, output_step=0.02))
    for name in ("x", "y"):
        assert np.max(np.abs(coarse[name] - fine[name])) < 1e-3, name


@pytest.mark.parametrize("tableau", ["RK4", "DOP853"])
def test_the_step_limit_is_where_the_method_stops_damping_the_fastest_linear_mode(tableau):
    # independent of the stability polynomial: one step of tableaus.step on y' = lambda y for the
    # fastest mode of the linearised loop, just inside and just outside twice the limit
    gains = dict(k1=40.0, k2=60.0, k3=30.0, k4=80.0)
    limit, eigenvalues = batch.step_limit(gains, paper_reference, [0.0, 1.0, 2.0], tableau)
    method = batch.tableaus.TABLEAUS[tableau]()

    def growth(h):
        def rates(t, state, out):
            out[0][:] = eigenvalues[0] * state[0]
        y0 = np.ones(eigenvalues.shape[1], complex)
        work = (np.empty((len(method[1]),) + y0.shape, complex),)
        (y,) = batch.tableaus.step(rates, 0.0, (y0,), h, method, work)
        return np.abs(y).max()
    boundary = limit[0] / batch.STEP_FRACTION
    assert growth(boundary * 0.999) <= 1.0 < growth(boundary * 1.001)
