"""ddmr.numeric: the generated functions of every configuration, bound to a robot; the parameters
the model cannot be computed with refused; numeric.function_of, the route from any other
expression to numbers.  (Where the generated functions come from: tests/test_codegen.py.)
"""
import math

import numpy as np
import pytest

from ddmr import TABLE_I, codegen, control, generated, kinematics, numeric
from ddmr.codegen import LoopConfig
from ddmr.symbols import GAINS


def test_each_configuration_gets_its_own_functions_once():
    corrected, printed = (numeric.loop_functions(LoopConfig(law=law), "math")
                          for law in ("corrected", "printed"))
    assert numeric.loop_functions(LoopConfig(law="corrected"), "math") is corrected
    assert corrected.stage is not printed.stage and corrected.nu_dot is printed.nu_dot  # shared
    assert corrected.config == LoopConfig() and printed.field is not None
    point_A = numeric.loop_functions(LoopConfig(law="point_A"), "math")
    assert point_A.field is None and point_A.fd_law is None    # the laws (27) only
    assert numeric.loop_functions(backend="numpy").field is None


@pytest.mark.parametrize("call, error, message", [
    (lambda: numeric.loop_functions(("corrected", "corrected", "C")), TypeError, "^loop must be a LoopConfig"),
    (lambda: numeric.loop_functions(backend="jax"), ValueError, "^backend must be one of"),
    (lambda: LoopConfig(law="foo"), ValueError, "^law must be"),
])
def test_a_bad_configuration_is_named(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_the_committed_module_holds_every_configuration_and_nothing_else():
    # 2 laws (27) x 2 error poses x 2 plant points, and the point-A law at both points
    assert len(codegen.configurations()) == 10
    expected = {"linearised_loop_numpy"}
    for config in codegen.configurations():
        for backend in ("math", "numpy"):
            roles = ["stage", "rates", "torques", "nu_dot", "reference_rates", "torque_coefficients",
                     "dynamics_coefficients", "multipliers"]
            if backend == "math" and config.law != "point_A":   # the scalar loop of the laws (27)
                roles += ["field", "fd_law"]
            expected |= {codegen.function_name(role, config, backend) for role in roles}
        # the compiled batch's kernel (ddmr.kernel compiles it with Numba) and the stage it calls
        # (cos and sin of phi_r given): one each per configuration
        expected.add(codegen.function_name("kernel", config, codegen.KERNEL_BACKEND))
        expected.add(codegen.function_name("kernel_stage", config, "math"))
    assert set(generated.__all__) - {"SOURCE_HASH", "SOURCES"} == expected
    assert all(callable(getattr(generated, name)) for name in expected)


# --- numeric.function_of ---------------------------------------------------------------------

def test_function_of_takes_functions_of_time_and_substitutes_the_robot():
    x, y, phi = kinematics.x, kinematics.y, kinematics.phi
    function = numeric.function_of((x, y, phi), kinematics.point_positions("C")["P_L"], TABLE_I,
                                   backend="math")
    assert function(1.0, 2.0, math.pi / 2) == pytest.approx((1.0 - TABLE_I.L, 2.0), abs=1e-15)
    phis = np.array([0.0, math.pi / 2])   # numpy: arrays in, a tuple of arrays out
    left = numeric.function_of((x, y, phi), kinematics.point_positions("C")["P_L"], TABLE_I)
    assert np.allclose(np.array(left(0.0, 0.0, phis), dtype=float),
                       [[0.0, -TABLE_I.L], [TABLE_I.L, 0.0]], atol=1e-15)


def test_function_of_names_what_is_neither_an_argument_nor_a_parameter():
    V1 = control.lyapunov_V1()
    with pytest.raises(ValueError, match=r"depend on x_e and the parameters only, got phi_e, y_e$"):
        numeric.function_of([control.x_e], V1)
    with pytest.raises(ValueError, match=r"got k1 \(pass params=\.\.\.\?\)$"):   # a gain, not given
        numeric.function_of([control.x_e], GAINS[0] * control.x_e)
    with pytest.raises(ValueError, match=r"got omega\(t\)$"):   # a function of time, too
        numeric.function_of([kinematics.phi], kinematics.phi + kinematics.omega, TABLE_I)
    with pytest.raises(TypeError, match="params must be a RobotParameters"):
        numeric.function_of([control.x_e], V1, params={"L": 0.1})
    with pytest.raises(ValueError, match="backend"):
        numeric.function_of(control.ERROR_STATE[:3], V1, backend="jax")
    assert numeric.function_of(control.ERROR_STATE[:3], V1)(0.0, 2.0, math.pi) == 4.0
    assert numeric.function_of([], 3 * GAINS[0], TABLE_I)() == 3 * TABLE_I.k1
    assert numeric.function_of([], GAINS[0], TABLE_I)() == TABLE_I.k1   # a parameter alone


@pytest.mark.slow   # the multipliers solved from the symbolic model: about 2 s
@pytest.mark.parametrize("point", ["A", "C"])
def test_the_generated_multipliers_are_the_symbolic_ones(point):
    """NumericModel.multipliers (from ddmr/generated.py, the parameters as arguments) against
    ddmr.dynamics.multipliers with the robot substituted first (numeric.function_of), on both
    backends and at random states."""
    from ddmr import TABLE_I, dynamics
    from ddmr.symbols import omega, phi, tau_L, tau_R, v

    rng = np.random.default_rng(5)
    state = rng.uniform(-3, 3, size=(5, 50))
    symbolic = numeric.function_of((phi, v, omega, tau_R, tau_L), dynamics.multipliers(point),
                                   TABLE_I)
    for backend in ("math", "numpy"):
        model = numeric.numeric_model(TABLE_I, backend=backend, point=point)
        for i in range(state.shape[1]):
            got, want = model.multipliers(*state[:, i]), symbolic(*state[:, i])
            assert np.allclose(got, want, rtol=1e-12, atol=1e-12), (backend, i, got, want)
