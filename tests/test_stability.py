"""ddmr.stability and the closed loop of ddmr.control in the error coordinates: the linearised
loop, its monodromy matrix two ways, and the refusals (derivations/07 holds the proof)."""
import math

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from ddmr import TABLE_I, control, layout, numeric, stability
from ddmr.scenario import Start
from ddmr.simulation import simulate
from ddmr.summary import FLOQUET_DEFINITIONS, floquet_key_numbers
from ddmr.symbols import k1, k2, k3, k4

GAINS = (TABLE_I.k1, TABLE_I.k2, TABLE_I.k3, TABLE_I.k4)


def constant(v_r, omega_r):
    return lambda time: (v_r, omega_r, 0.0, 0.0)


def test_closed_loop_has_the_designed_velocity_errors_and_rests_at_the_origin():
    f = control.closed_loop()
    e4, e5 = control.e4, control.e5
    assert sp.expand(f[3] - (-control.x_e - k3 * e4)) == 0
    assert sp.expand(f[4] - (-sp.sin(control.phi_e) - k4 * e5)) == 0
    assert f.xreplace(dict.fromkeys(control.ERROR_STATE, 0)) == sp.zeros(5, 1)
    assert not f.has(control.v_r_dot, control.omega_r_dot)


def test_linearised_loop_is_a_skew_part_minus_the_gains():
    A = sp.Matrix(control.linearised_loop())
    D = sp.diag(k1, 0, k2, k3, k4)
    S = A + D
    assert S + S.T == sp.zeros(5, 5)
    assert S[0, 1] == control.omega_r and S[1, 2] == control.v_r and S[0, 3] == 1 and S[2, 4] == 1


def test_the_numeric_linearised_loop_is_the_symbolic_one():
    values = {control.v_r: 1.5, control.omega_r: -0.7, k1: 2.0, k2: 3.0, k3: 4.0, k4: 5.0}
    expected = np.array(control.linearised_loop().xreplace(values), dtype=float)
    assert np.array_equal(numeric.linearised_loop_function()(1.5, -0.7, 2.0, 3.0, 4.0, 5.0), expected)
    assert np.array_equal(stability.linearised_matrix(0.0, TABLE_I, constant(1.5, -0.7))[1],
                          [0.7, 0.0, 1.5, 0.0, 0.0])


def test_error_state_function_refuses_anything_but_the_errors():
    V1 = numeric.error_state_function(control.lyapunov_V1())
    assert V1(0.0, 2.0, math.pi, 9.0, 9.0) == pytest.approx(4.0)
    with pytest.raises(ValueError, match=r"depend on x_e, y_e, phi_e, e_4, e_5 and the parameters only, "
                                         r"got k1, k2, omega\(t\), omega_r\(t\), v\(t\), v_r\(t\) "):
        numeric.error_state_function(control.lyapunov_V2())   # holds v, omega and the reference
    V2 = numeric.error_state_function(control.lyapunov_V2_errors())   # (24): V1 + e4^2/2 + e5^2/2
    assert V2(0.0, 0.0, 0.0, 3.0, 4.0) == pytest.approx(12.5)
    assert V2(0.0, 2.0, math.pi, 0.0, 0.0) == pytest.approx(4.0)


def test_the_period_of_the_paper_reference_is_two_pi():
    assert stability.REFERENCE_PERIOD == pytest.approx(2 * math.pi, rel=1e-15)


def test_monodromy_of_a_constant_reference_is_the_matrix_exponential():
    reference, period = constant(2.0, 2.0), 1.3
    A = stability.linearised_matrix(0.0, TABLE_I, reference)
    found = stability.monodromy(TABLE_I, reference, period, atol=1e-20).matrix
    assert np.allclose(found, scipy.linalg.expm(A * period), rtol=1e-9, atol=1e-18)


def test_monodromy_of_a_varying_reference_obeys_liouville():
    # det Phi(T) = exp(integral of tr A) = exp(-T (k1 + k2 + k3 + k4)), over a period short
    # enough that every multiplier is resolved
    period = 0.5

    def reference(time):
        return (2.0 + math.cos(4 * math.pi * time), 2.0 + math.sin(4 * math.pi * time), 0.0, 0.0)
    floquet = stability.monodromy(TABLE_I, reference, period)
    assert np.linalg.det(floquet.matrix) == pytest.approx(math.exp(-period * sum(GAINS)), rel=1e-8)


def test_the_paper_reference_multipliers_do_not_depend_on_the_start_of_the_period():
    one, other = stability.monodromy(), stability.monodromy(t0=2.0)
    assert np.allclose(one.multipliers[:2], other.multipliers[:2], rtol=1e-7, atol=0)
    assert one.spectral_radius < 1e-4 and one.slowest_exponent == pytest.approx(
        math.log(one.spectral_radius) / (2 * math.pi))


@pytest.mark.slow
def test_the_nonlinear_flow_gives_the_same_largest_multiplier():
    variational, differences = stability.monodromy(), stability.monodromy_by_differences()
    assert differences.method == "differences" and variational.method == "variational"
    assert differences.spectral_radius == pytest.approx(variational.spectral_radius, rel=1e-5)


def test_a_perturbed_start_changes_the_radius_by_no_more_than_its_size():
    plain = stability.monodromy().spectral_radius
    layout.perturb_starts(1e-12)
    try:
        assert stability.monodromy().spectral_radius == pytest.approx(plain, rel=1e-10)
    finally:
        layout.perturb_starts(0)


def test_error_start_gives_the_errors_asked_for():
    errors = (0.1, -0.2, 0.3, 0.05, -0.04)
    pose0, velocity0 = stability.error_start(errors)
    run = simulate(start=Start(pose0, velocity0), t_final=0.01)
    found = [run.x_e[0], run.y_e[0], run.phi_e[0], run.e4[0], run.e5[0]]
    assert np.allclose(found, errors, atol=1e-12)


@pytest.mark.parametrize("call, message", [
    (lambda: stability.monodromy(period=3.0), "must have the period 3 s"),
    (lambda: stability.monodromy(period=-1.0), "period must be > 0, got -1.0"),
    (lambda: stability.monodromy(rtol=1e-20), "rtol must lie in"),
    (lambda: stability.monodromy(t0=math.nan), "t0 must be finite, got nan"),
    (lambda: stability.monodromy(t0=True), "t0 must be a real number, got True"),
    (lambda: stability.monodromy(reference=lambda time: (1.0, 2.0)), "reference must return 4"),
    (lambda: stability.monodromy_by_differences(step=0.0), "step must be > 0, got 0.0"),
    (lambda: stability.error_start((0.0, 0.0, 0.0)), "errors must be a sequence of 5"),
])
def test_bad_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_robot_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        stability.monodromy(params="Table I")


def test_floquet_key_numbers_have_the_form_of_the_key_numbers():
    numbers = floquet_key_numbers()
    assert list(numbers) == list(FLOQUET_DEFINITIONS)
    radius, exponent = (numbers[k]["value"] for k in FLOQUET_DEFINITIONS)
    assert 0 < radius < 1 and exponent == pytest.approx(math.log(radius) / (2 * math.pi))
    assert {e["unit"] for e in numbers.values()} == {"1", "1/s"}
    assert all(e["paper_value"] is None and e["definition"] for e in numbers.values())
