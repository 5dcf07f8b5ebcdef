"""ddmr.simulation: input validation, blow-up errors, the closed-loop identities, determinism."""
import dataclasses
import math
import re
import time

import numpy as np
import pytest
import sympy as sp

from ddmr import TABLE_I, batch
from ddmr import simulation as sim_module
from ddmr import control as ctl
from ddmr.control import PHIE_DOT, XE_DOT, YE_DOT, finite_difference_law
from ddmr.formatting import round_significant
from ddmr.metrics import signed_extreme
from ddmr.paper import PAPER_QUOTES
from ddmr.reproduction import key_numbers
from ddmr.codegen import LoopConfig
from ddmr.layout import SIGNAL_NAMES, STATE_NAMES, SimulationError
from ddmr.scenario import Start, paper_reference
from ddmr.simulation import Sampling, Solver, evaluate, simulate, simulate_sampled


@pytest.fixture(scope="module")
def main():
    return simulate()


@pytest.fixture(scope="module")
def short():
    return simulate(t_final=1.0)


# --- validation ------------------------------------------------------------------------------

@pytest.mark.parametrize("t_final", [0.0, -1.0, math.inf, math.nan, "10"])
def test_bad_horizon(t_final):
    with pytest.raises(ValueError, match="t_final"):
        simulate(t_final=t_final)


@pytest.mark.parametrize("argument, value", [
    ("pose", (0.0, math.nan, 0.0)), ("pose", (0.0, 0.0)), ("pose", (0.0, 0.0, math.inf)),
    ("velocity", (math.inf, 0.0)), ("velocity", (1.0, 2.0, 3.0)), ("velocity", None),
    ("reference_pose", (math.nan, 0.0, 0.0)), ("velocity", ("1", 0.0)),
])
def test_bad_start_is_refused_naming_its_field(argument, value):
    with pytest.raises(ValueError, match=rf"^{argument}\b"):
        Start(**{argument: value})


@pytest.mark.parametrize("run", [simulate, simulate_sampled])
def test_one_run_refuses_a_start_over_many_runs(run):
    with pytest.raises(ValueError, match=r"start must hold one run's numbers, got arrays over 2"):
        run(t_final=0.1, start=Start(pose=([0.0, 0.1], 0.0, 0.0)))


@pytest.mark.parametrize("reference", [
    None, 2.0,                                    # not callable
    lambda t: (2.0, 2.0, 0.0),                    # three values
    lambda t: 2.0,                                # not a sequence
    lambda t: (2.0, math.nan, 0.0, 1.0),          # not finite
    lambda t: ("2", 2.0, 0.0, 1.0),               # not numbers
])
def test_bad_reference(reference):
    with pytest.raises(ValueError, match="reference"):
        simulate(t_final=0.1, reference=reference)


@pytest.mark.parametrize("make, argument", [
    (lambda: LoopConfig(plant_point="B"), "plant_point"), (lambda: LoopConfig(law="typo"), "law"),
    (lambda: LoopConfig(error_pose="rotated"), "error_pose"),
    (lambda: LoopConfig(law="point_A", error_pose="printed"), "error_pose"),
    (lambda: Solver(rtol=0.0), "rtol"), (lambda: Solver(atol=-1.0), "atol"),
    (lambda: Solver(max_step=0.0), "max_step"), (lambda: Solver(method="Euler"), "method"),
    (lambda: Solver(max_rhs=0), "max_rhs"), (lambda: Solver(state_limit=math.nan), "state_limit"),
    (lambda: simulate(t_final=1.0, t_eval=[0.0, 2.0, 1.0]), "t_eval"),
])
def test_bad_options(make, argument):
    with pytest.raises(ValueError, match=rf"^{argument} must"):
        make()


@pytest.mark.parametrize("argument, value", [
    ("params", {"k1": 5}), ("start", ((0.0, 0.0, 0.0), (0.0, 0.0))), ("loop", "printed"),
    ("solver", {"rtol": 1e-8}),
])
def test_an_option_of_the_wrong_type_is_a_type_error_naming_it(argument, value):
    kwargs = {"params": value} if argument == "params" else {argument: value}
    with pytest.raises(TypeError, match=rf"^{argument} must be a "):
        simulate(t_final=1.0, **kwargs)


@pytest.mark.parametrize("make, argument", [
    (lambda: Sampling(step=0.0), "step"), (lambda: Sampling(derivative="forward"), "derivative"),
    (lambda: simulate_sampled(t_final=1.0, sampling=Sampling(step=0.3)), "step"),
    (lambda: Sampling(plant_step=-1.0), "plant_step"),
])
def test_bad_sampled_options(make, argument):
    with pytest.raises(ValueError, match=rf"^{argument} must"):
        make()


def test_simulate_takes_a_handful_of_named_parameters_and_the_common_calls_work():
    import inspect
    for run in (simulate, simulate_sampled, batch.simulate_batch):
        parameters = inspect.signature(run).parameters.values()
        assert len(parameters) <= 9 and all(p.kind is not p.VAR_KEYWORD for p in parameters)
    assert simulate(TABLE_I, t_final=0.1).tau_L[0] == simulate(t_final=0.1).tau_L[0]


# --- blow-up -----------------------------------------------------------------------------------

def test_blow_up_names_time_and_state():
    # A reference whose speed explodes at t = 1: the law commands ever larger accelerations,
    # and the robot's speed v leaves every sensible range before the integrator gives up.
    exploding = lambda t: (2.0 / (1.0 - t), 2.0, 2.0 / (1.0 - t) ** 2, 0.0)  # noqa: E731
    with pytest.raises(SimulationError, match=r"t = 0\.9\d* s") as error:
        simulate(reference=exploding, t_final=2.0)
    message = str(error.value)
    assert "state_limit" in message and "largest state v =" in message


def test_reference_turning_non_finite_mid_run():
    late_nan = lambda t: (2.0, 2.0 if t < 0.5 else math.nan, 0.0, 0.0)  # noqa: E731
    with pytest.raises(SimulationError, match=r"at t = 0\.5.*reference returned"):
        simulate(reference=late_nan, t_final=1.0)


def test_sampled_reference_turning_non_finite():
    late_nan = lambda t: (2.0, 2.0 if t < 0.5 else math.nan, 0.0, 0.0)  # noqa: E731
    with pytest.raises(SimulationError, match=r"at t = 0\.5 s: .*(reference returned|phi_r = nan)"):
        simulate_sampled(reference=late_nan, t_final=1.0, sampling=Sampling(step=1e-2))


def test_sampled_blow_up_names_time_and_state():
    exploding = lambda t: (2.0 * math.exp(20 * t), 2.0, 40.0 * math.exp(20 * t), 0.0)  # noqa: E731
    with pytest.raises(SimulationError, match=r"at t = \d.*largest state"):
        simulate_sampled(reference=exploding, t_final=2.0, sampling=Sampling(step=1e-2))


# --- the closed loop ---------------------------------------------------------------------------

def test_start_at_rest_matches_hand_evaluation():
    """Started on the reference (the equal-headings reading), at t = 0: q_e = 0, nu = 0, so (27)
    gives u = ((k1 + k3) v_r, (k2 + k4) omega_r + omega_r'), and (10) at rest gives
    tau_R + tau_L = R (m + 2 I_w / R^2) u1, tau_R - tau_L = (R / L) (I_C + 2 I_w L^2 / R^2) u2
    (evaluated here by hand, not by ddmr)."""
    main = simulate(t_final=0.01, start=Start(reference_pose=(0.0, 0.0, 0.0)))
    p = TABLE_I
    v_r, omega_r, _, omega_r_dot = paper_reference(0.0)
    u1, u2 = (p.k1 + p.k3) * v_r, (p.k2 + p.k4) * omega_r + omega_r_dot
    assert (main.u1[0], main.u2[0]) == pytest.approx((u1, u2), rel=1e-12, abs=0)
    m = p.m_a + 2 * p.m_w
    I_C = p.I_a + p.m_a * p.d**2 + 2 * p.m_w * p.L**2 + 2 * p.I_m
    total = p.R * (m + 2 * p.I_w / p.R**2) * u1
    difference = p.R / p.L * (I_C + 2 * p.I_w * p.L**2 / p.R**2) * u2
    assert main.tau_R[0] == pytest.approx((total + difference) / 2, rel=1e-12, abs=0)
    assert main.tau_L[0] == pytest.approx((total - difference) / 2, rel=1e-12, abs=0)


def test_lyapunov_V2_never_increases(main):
    """(28): V2' = -k1 x_e^2 - k2 sin^2 phi_e - k3 e4^2 - k4 e5^2 <= 0 along the corrected run."""
    V2 = (main.x_e**2 + main.y_e**2) / 2 + 1 - np.cos(main.phi_e) + (main.e4**2 + main.e5**2) / 2
    # at t = 0: q_e = (0, 0, -1), e4 = v_r cos(-1), e5 = k2 sin(-1) + omega_r(0) (by hand)
    e4, e5 = 2 * math.cos(1.0), -TABLE_I.k2 * math.sin(1.0) + 2.0
    assert V2[0] == pytest.approx(1 - math.cos(1.0) + (e4**2 + e5**2) / 2, rel=1e-12, abs=0)
    assert np.all(np.diff(V2) <= 1e-10)
    # and V2' matches (28) (central differences on the 1 ms grid)
    p = TABLE_I
    rate = -p.k1 * main.x_e**2 - p.k2 * np.sin(main.phi_e)**2 - p.k3 * main.e4**2 - p.k4 * main.e5**2
    numeric = np.gradient(V2, main.t, edge_order=2)
    assert np.max(np.abs(numeric - rate)[5:-5]) < 1e-3 * np.max(np.abs(rate))


def test_a_run_until_a_time_is_cut_there(short):
    sampled = simulate_sampled(t_final=1.0)   # t = k * step: 0.25 is reached
    assert sampled.samples_until(0.25) == 251 and short.samples_until(0.25) == 251
    cut = short.until(0.25)
    assert cut.t[-1] == 0.25 and cut.settings["t_final"] == 0.25 and short.settings["t_final"] == 1.0
    assert all(len(getattr(cut, name)) == 251 for name in STATE_NAMES + SIGNAL_NAMES)
    assert np.array_equal(cut.tau_R, short.tau_R[:251]) and cut.params is short.params
    assert short.until(5.0).t.size == short.t.size   # beyond the end: the whole run
    with pytest.raises(ValueError, match="t_end must cover at least two times"):
        short.until(1e-4)
    with pytest.raises(ValueError, match="t_final must be"):   # named as the caller's argument
        short.samples_until(math.nan, name="t_final")


def test_acceleration_equals_u(main):
    """(12): the torque law (11) makes nu' = u."""
    v_dot = np.gradient(main.v, main.t, edge_order=2)
    omega_dot = np.gradient(main.omega, main.t, edge_order=2)
    assert np.max(np.abs(v_dot - main.u1)[5:-5]) < 0.01
    assert np.max(np.abs(omega_dot - main.u2)[5:-5]) < 0.01


def test_unicycle_kinematics_and_reference(short):
    """Point C plant: x' = v cos phi, y' = v sin phi; the reference integrates (v_r, omega_r)."""
    x_dot = np.gradient(short.x, short.t, edge_order=2)
    y_dot = np.gradient(short.y, short.t, edge_order=2)
    assert np.max(np.abs(x_dot - short.v * np.cos(short.phi))[2:-2]) < 1e-4
    assert np.max(np.abs(y_dot - short.v * np.sin(short.phi))[2:-2]) < 1e-4
    assert short.phi_r[-1] == pytest.approx(2.0 - math.cos(1.0), rel=1e-9, abs=0)  # 2 t - cos t at t = 1
    assert short.theta_R[-1] - short.theta_L[-1] == pytest.approx(
        2 * TABLE_I.L / TABLE_I.R * short.phi[-1], rel=1e-9, abs=0)


def test_point_A_plant_moves_A(short):
    a = simulate(t_final=1.0, loop=LoopConfig(plant_point="A"))
    x_dot = np.gradient(a.x, a.t, edge_order=2)
    expected = a.v * np.cos(a.phi) - TABLE_I.d * a.omega * np.sin(a.phi)   # the paper's (6)
    assert np.max(np.abs(x_dot - expected)[2:-2]) < 1e-4
    assert np.max(np.abs(a.x - short.x)) > 1e-3


def test_errors_converge(main):
    assert max(abs(main.x_e[-1]), abs(main.y_e[-1]), abs(main.phi_e[-1])) < 1e-8


def test_deterministic():
    first, second = simulate(t_final=2.0), simulate(t_final=2.0)
    for name in ("x", "y", "phi", "v", "omega", "tau_R", "tau_L", "x_e"):
        assert np.array_equal(getattr(first, name), getattr(second, name))
    assert key_numbers(first) == key_numbers(second)


def test_arrays_are_read_only(short):
    with pytest.raises(ValueError):
        short.x[0] = 1.0


# --- the finite-difference law ----------------------------------------------------------------

@pytest.mark.parametrize("variant", ["corrected", "printed"])
def test_finite_difference_law_gives_27_with_exact_rates(variant):
    rates = ctl.error_dynamics("C")
    law = finite_difference_law(variant)
    exact = [sp.expand(u.xreplace({XE_DOT: rates[0], YE_DOT: rates[1], PHIE_DOT: rates[2]})) for u in law]
    assert all(sp.expand(a - b) == 0 for a, b in zip(exact, ctl.acceleration_law(variant)))
    assert all(u.has(s) for u, s in zip(law, (XE_DOT, YE_DOT)))   # it does use the measured rates


def test_sampled_exact_approaches_continuous(main):
    sampled = simulate_sampled(t_final=2.0, sampling=Sampling(step=1e-3, derivative="exact"))
    on_grid = np.searchsorted(main.t, sampled.t)
    assert np.allclose(main.t[on_grid], sampled.t)
    assert np.max(np.abs(sampled.x_e - main.x_e[on_grid])) < 2e-3


# --- key numbers and the table ------------------------------------------------------------------

def test_key_numbers_have_the_issue_keys(main):
    numbers = key_numbers(main)
    for key in ("tau_R_0", "tau_L_0", "tau_R_0p1", "tau_L_0p1", "u1_0", "u2_0", "max_abs_x_e",
                "max_abs_y_e", "max_abs_phi_e", "settle_time", "final_abs_x_e", "final_abs_y_e",
                "final_abs_phi_e", "extreme_x_e", "extreme_x_e_time", "extreme_y_e_time",
                "extreme_phi_e_time", "settle_time_1cm", "settle_time_5mm", "tau_R_peak",
                "tau_R_peak_time"):
        assert set(numbers[key]) == {"value", "unit", "definition", "paper_value"}
    assert numbers["max_abs_x_e"]["value"] >= np.max(np.abs(main.x_e))
    assert numbers["max_abs_x_e"]["value"] == pytest.approx(np.max(np.abs(main.x_e)), rel=1e-5, abs=0)
    assert numbers["tau_L_0"]["paper_value"] == PAPER_QUOTES["tau_L_start"]["value"]
    assert numbers["max_abs_y_e"]["paper_value"] == abs(PAPER_QUOTES["max_y_error"]["value"])
    assert numbers["u1_0"]["paper_value"] is None
    # the extremes' times are where the grid has them (within a grid step)
    for name in ("x_e", "y_e", "phi_e"):
        i = int(np.argmax(np.abs(getattr(main, name))))
        assert abs(numbers[f"extreme_{name}_time"]["value"] - main.t[i]) <= 1e-3
        assert numbers[f"extreme_{name}"]["value"] * getattr(main, name)[i] > 0    # the same sign
    # tighter bands are entered later
    assert (numbers["settle_time"]["value"] < numbers["settle_time_1cm"]["value"]
            < numbers["settle_time_5mm"]["value"])


def test_signed_extreme_window_and_sign():
    run = simulate(t_final=1.0)
    early = run.t <= 0.5
    t_peak, peak = signed_extreme(run, "tau_R", t_max=0.5, sign=1)
    assert peak >= np.max(run.tau_R[early]) and t_peak <= 0.5
    assert peak == pytest.approx(np.max(run.tau_R[early]), rel=1e-6, abs=0)
    t_big, big = signed_extreme(run, "tau_L")              # largest magnitude: the start
    assert t_big == 0.0 and big == run.tau_L[0]


@pytest.mark.slow
def test_simulate_other_methods_and_solver_steps():
    ref = simulate(t_final=1.0)
    radau = simulate(t_final=1.0, solver=Solver(method="Radau"))
    assert np.max(np.abs(radau.x_e - ref.x_e)) < 1e-8
    steps = simulate(t_final=1.0, t_eval="steps",
                     solver=Solver(method="RK45", rtol=1e-3, atol=1e-6, max_step=0.2))
    assert steps.solution is None and steps.settings["kind"] == "steps"
    assert 3 < len(steps.t) < 100 and steps.t[-1] == 1.0


def test_virtual_controls_follow_20(short):
    # (20): e4 = v_d - v, e5 = omega_d - omega; v_d of (18) by hand at t = 0 (x_e = 0, phi_e = -1)
    assert short.v_d[0] == pytest.approx(2.0 * math.cos(-1.0), rel=1e-12, abs=0)
    assert short.omega_d[0] == pytest.approx(TABLE_I.k2 * math.sin(-1.0) + 2.0, rel=1e-12, abs=0)


def test_settle_time_is_the_last_exit(main):
    t_settle = key_numbers(main)["settle_time"]["value"]
    after = main.t > t_settle
    before = (main.t < t_settle) & (main.t > t_settle - 0.01)
    position = np.hypot(main.x_e, main.y_e)
    assert np.all((position[after] < 0.02) & (np.abs(main.phi_e[after]) < 0.02))
    assert np.any((position[before] >= 0.02) | (np.abs(main.phi_e[before]) >= 0.02))


def test_round_significant():
    assert round_significant(0.0997625, 4) == 0.09976
    assert round_significant(4.7e-10, 6) == 0.0
    assert round_significant([1.23456, None], 3) == [1.23, None]


def test_the_numeric_layer_equals_the_symbolic_modules():
    # simulate() integrates numeric's generated `field`; it must equal the chain lambdified
    # straight from the symbolic modules (tests/_symbolic.py): ddmr.control's law -> ddmr.dynamics'
    # torque law (11) -> its reduced model (10), and q' = S nu of ddmr.kinematics, at random
    # states, for both plant points, both laws and a robot unlike Table I.
    import dataclasses
    import random

    import _symbolic
    from ddmr import kinematics, numeric
    from ddmr.symbols import substitutions
    rng = random.Random(3)
    other = dataclasses.replace(TABLE_I, m_a=13.0, I_a=0.3, d=0.05, R=0.02, k2=7.0)
    for params in (TABLE_I, other):
        for plant_point in ("C", "A"):
            S = sp.lambdify(kinematics.phi, sp.Matrix(kinematics.velocity_map(plant_point))
                            .xreplace(substitutions(params)), "numpy")
            for law in ("corrected", "printed"):
                functions = numeric.loop_functions(LoopConfig(law, "corrected", plant_point), "math")
                arguments = functions.arguments(params)
                symbolic_law = _symbolic.law(params, variant=law)
                for _ in range(10):
                    state = [rng.uniform(-2, 2) for _ in range(8)]
                    ref = [rng.uniform(-3, 3) for _ in range(4)]
                    u1, u2 = symbolic_law(*state, *ref)[:2]
                    tau = _symbolic.torques(params)(state[3], state[4], u1, u2)
                    nu_dot = _symbolic.nu_dot(params)(state[3], state[4], *tau)
                    q_dot = list(np.array(S(state[2]), dtype=float) @ np.array(state[3:5]))
                    ref_rates = (ref[0] * math.cos(state[7]), ref[0] * math.sin(state[7]), ref[1])
                    expected = (*q_dot[:3], *nu_dot, *q_dot[3:], *ref_rates)
                    got = functions.field(*state, *ref, *arguments.stage, *arguments.nu)
                    assert got == pytest.approx(expected, rel=1e-10, abs=1e-10), (plant_point, law)


def test_main_scenario_gives_the_torques_sec_v_quotes(main):
    """With the reference heading starting at phi_r(0) = -1 (2t - cos t) and the robot at rest at
    [0, 0, 0], the torques are Sec. V's: the left one 6.726 N m at t = 0, the right one 2.116 N m
    at 0.1 s, where it peaks; with both headings at 0 they are not."""
    tau_L0, tau_R01 = PAPER_QUOTES["tau_L_start"]["value"], PAPER_QUOTES["tau_R_after_0p1"]["value"]
    assert main.tau_L[0] == pytest.approx(tau_L0, rel=1e-3, abs=0)
    i = int(np.argmax(main.tau_R[main.t <= 0.5]))
    assert main.t[i] == pytest.approx(0.1, abs=2e-3) and main.tau_R[i] == pytest.approx(tau_R01, rel=1e-3, abs=0)
    old = simulate(t_final=0.2, start=Start(reference_pose=(0.0, 0.0, 0.0)))
    assert abs(old.tau_L[0] - tau_L0) > 1.0

# --- bad input, interruptions, odd installs -----------------------------------------------------

def test_a_heading_offset_of_two_pi_changes_no_metric(main):
    turned = simulate(start=Start(pose=(0.0, 0.0, 2 * math.pi)))
    assert np.max(np.abs(turned.x - main.x)) < 1e-8             # the same motion
    ours, base = key_numbers(turned), key_numbers(main)
    for key in ("settle_time", "max_abs_phi_e", "extreme_phi_e", "settle_time_5mm"):
        assert ours[key]["value"] == pytest.approx(base[key]["value"], abs=1e-6), key
    assert np.all(np.abs(turned.phi_e) <= math.pi)


def test_a_reverse_reference_that_ends_two_pi_off_settles():
    reverse = lambda t: (-2.0, 2.0 + math.sin(t), 0.0, math.cos(t))  # noqa: E731
    run = simulate(reference=reverse, start=Start(reference_pose=(0.0, 0.0, math.pi)))  # ends 2 pi off
    assert key_numbers(run)["settle_time"]["value"] is not None
    assert abs(math.remainder(run.phi_r[-1] - run.phi[-1], 2 * math.pi)) < 1e-6


@pytest.mark.slow
def test_the_finite_difference_law_is_not_fooled_by_the_wrap():
    turned = sim_module.simulate_sampled(t_final=2.0, start=Start(pose=(0.0, 0.0, 2 * math.pi)))
    base = sim_module.simulate_sampled(t_final=2.0)
    assert np.max(np.abs(turned.tau_L - base.tau_L)) < 1e-6


@pytest.mark.parametrize("rtol, atol", [(10.0, 1e-12), (1e-2, 1e-12), (1e-10, 1e-3), (1e-16, 1e-12)])
def test_tolerances_outside_the_supported_range_are_refused(rtol, atol):
    with pytest.raises(ValueError, match="rtol|atol"):
        Solver(rtol=rtol, atol=atol)


def test_evaluate_builds_a_runs_functions_once(short, monkeypatch):
    """settle_time's root finding calls evaluate thousands of times on one run: the run's
    functions and checked arguments are built at the first call only, and give the same values."""
    built = []
    functions = sim_module._functions
    monkeypatch.setattr(sim_module, "_functions", lambda *a: built.append(a) or functions(*a))
    run = dataclasses.replace(short)   # a run evaluate() has not seen
    first = evaluate(run, [0.25, 0.5])
    again = [evaluate(run, [t]) for t in (0.25, 0.5)]
    assert len(built) == 1
    for name in STATE_NAMES + SIGNAL_NAMES:
        assert first[name].tolist() == [a[name][0] for a in again]


@pytest.mark.parametrize("times", [[20.0], [-0.1], [0.5, math.nan]])
def test_evaluate_refuses_times_outside_the_run(main, times):
    with pytest.raises(ValueError, match="times"):
        evaluate(main, times)


@pytest.mark.slow
def test_stiff_gains_stop_with_a_bound_on_the_work():
    stiff = dataclasses.replace(TABLE_I, k1=1e6, k2=1e6, k3=1e6, k4=1e6)
    assert sim_module.MAX_RHS <= 10**6        # the default bound: a few seconds of work
    start = time.perf_counter()
    with pytest.raises(SimulationError, match="max_rhs = 20000 .*right-hand side.*stiff"):
        simulate(stiff, t_final=10.0, solver=Solver(max_rhs=20_000))
    assert time.perf_counter() - start < 30   # a bound on the work, not a hang (loaded CI: generous)


@pytest.mark.parametrize("run", [simulate, sim_module.simulate_sampled,
                                 lambda t_final: batch.simulate_batch(t_final=t_final)])
def test_a_huge_horizon_is_refused_before_allocating(run):
    with pytest.raises(ValueError, match="points"):
        run(t_final=1e9)


def test_a_reference_that_changes_shape_names_the_time():
    def reference(t):
        return (2.0, 2.0, 0.0, 0.0) if t < 1.0 else (2.0, 2.0, 0.0)
    with pytest.raises(SimulationError, match=r"t = 1(\.\d+)? s.*3 values"):
        simulate(reference=reference, t_final=2.0)
    with pytest.raises(SimulationError, match=r"t = 1(\.\d+)? s.*3 values"):
        sim_module.simulate_sampled(reference=reference, t_final=2.0, sampling=Sampling(step=1e-2))


def test_a_tiny_horizon_still_ends_at_t_final():
    run = simulate(t_final=1e-5)
    assert len(run.t) >= 2 and run.t[-1] == 1e-5


# --- hostile input -------------------------------------------------------------------------------

def _nan_at_half(t):
    """A reference that is NaN at one output time only, t = 0.5 s, which the integrator skips."""
    return (math.nan if t == 0.5 else 2.0, 2.0, 0.0, 0.0)


def test_a_reference_nan_at_an_output_time_is_named():
    with pytest.raises(SimulationError, match=r"at t = 0\.5 s: the reference returned \(nan, 2\.0"):
        simulate(reference=_nan_at_half, t_final=1.0)


def test_evaluate_names_a_reference_nan_at_the_time_asked(short):
    run = simulate(reference=lambda t: tuple(short.reference(t)), t_final=1.0)
    broken = dataclasses.replace(run, reference=lambda t: (math.nan, *run.reference(t)[1:]) if t == 0.25
                                 else run.reference(t))
    with pytest.raises(SimulationError, match=r"at t = 0\.25 s: the reference returned \(nan, "):
        evaluate(broken, [0.1, 0.25])


@pytest.mark.parametrize("changes", [{"L": 1e-30}, {"L": 1e-12}, {"L": 1e-15}, {"L": 1e-18},
                                     {"I_a": 1e10}, {"m_a": 1e12, "d": 0.0}])
def test_parameters_the_model_cannot_be_computed_with_are_refused(changes):
    # before: L = 1e-30 tracked with x_e(1) = 0.73 (-0.087 for any sane L), and 1e-12..1e-18, large
    # I_a and m_a ended in the MAX_RHS error that blames the gains
    params = dataclasses.replace(TABLE_I, **changes)
    name, value = next(iter(changes.items()))
    for run in (simulate, simulate_sampled):
        with pytest.raises(ValueError, match=r"inertia for (turning|driving) is .* times its inertia"
                                             r".*MAX_WHEEL_CONDITION.*" + re.escape(f"{name} = {value:g}")):
            run(params, t_final=1.0)


@pytest.mark.parametrize("changes", [{"L": 1e-4}, {"I_a": 1e7}, {"m_a": 4e8, "d": 0.0}])
def test_parameters_inside_the_bound_track_as_table_I(short, changes):
    # with a perfect model the closed loop is nu' = u whatever the robot: the same path
    run = simulate(dataclasses.replace(TABLE_I, **changes), t_final=1.0)
    for name in ("x", "y", "phi"):
        assert np.max(np.abs(getattr(run, name) - getattr(short, name))) < 1e-8, name


def test_the_wheel_condition_is_the_ratio_of_the_inertias_at_the_wheels():
    # inertia for driving m + 2 I_w / R^2, for turning (I_C + 2 I_w L^2 / R^2) / L^2 (the
    # denominators of (10)), here typed from the model, not from ddmr.numeric
    from ddmr import numeric
    functions = numeric.loop_functions(LoopConfig(), "math")
    for p in (TABLE_I, dataclasses.replace(TABLE_I, L=0.5, d=0.0, I_a=0.01)):
        nu = functions.arguments(p).nu
        turning = (p.I_C + 2 * p.I_w * p.L**2 / p.R**2) / p.L**2
        driving = p.m + 2 * p.I_w / p.R**2
        expected = max(turning / driving, driving / turning)
        assert functions.wheel_condition(numeric.parameter_values(p), nu) == pytest.approx(expected, rel=1e-12, abs=0)
    assert round(float(functions.wheel_condition(numeric.parameter_values(TABLE_I),
                                                 functions.arguments(TABLE_I).nu)), 1) == 3.2


def test_parameters_whose_model_coefficients_overflow_are_refused():
    # m, I and I_C are finite, but I_w / R^2 in (10) and (11) is not
    params = dataclasses.replace(TABLE_I, I_w=1e300, R=1e-10)
    with pytest.raises(ValueError, match=r"coefficient of the torque law \(11\) overflow.*R = 1e-10"):
        simulate(params, t_final=1.0)


@pytest.mark.parametrize("state_limit, start", [(1e-300, Start()), (1e6, Start(pose=(2e6, 0.0, 0.0)))])
@pytest.mark.parametrize("run, options", [(simulate, "solver"), (simulate_sampled, "sampling")])
def test_a_start_beyond_the_state_limit_is_refused(run, options, state_limit, start):
    # before: simulate() returned normally (its event fires only on crossing the limit), or ended
    # after 36 s in the MAX_RHS error blaming the gains
    record = {"solver": Solver, "sampling": Sampling}[options](state_limit=state_limit)
    with pytest.raises(ValueError, match=r"initial state exceeds state_limit = .*: (phi_r = -1|x = 2e\+06)"):
        run(t_final=1.0, start=start, **{options: record})


@pytest.mark.slow
def test_too_much_work_from_the_state_does_not_blame_the_gains():
    with pytest.raises(SimulationError, match=r"max_rhs = 20000 .*not the gains but the state") as error:
        simulate(start=Start(pose=(2e6, 0.0, 0.0)), solver=Solver(state_limit=1e12, max_rhs=20_000))
    assert "largest state v = " in str(error.value) and "smaller gains" not in str(error.value)


@pytest.mark.parametrize("t_eval", [[0.5], [], 0.5, [[0.0, 0.5]]])
def test_t_eval_needs_two_times(t_eval):
    with pytest.raises(ValueError, match="t_eval must be a sequence of at least two times"):
        simulate(t_final=1.0, t_eval=t_eval)
