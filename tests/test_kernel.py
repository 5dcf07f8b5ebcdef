"""ddmr.kernel and FixedStep(engine="compiled"): the compiled batch computes the NumPy path's runs
to 1e-12 of each signal's scale, is a Numba dispatcher with one signature, runs the same bits
whatever the split over threads, and falls back to the NumPy path, saying why, where it cannot
run.  The expected values come from the NumPy path (tests/test_batch.py checks that one against
solve_ivp and a scalar loop), never from the kernel.
"""
import dataclasses
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ddmr import TABLE_I, batch, codegen, kernel
from ddmr.batch import FixedStep, Torques
from ddmr.codegen import LoopConfig
from ddmr.scenario import Start

numba = pytest.importorskip("numba")

ROOT = pathlib.Path(__file__).resolve().parent.parent
COMPILED = FixedStep(engine="compiled")
#: Every value of every LoopConfig field, in three configurations (each compiles in 2-3 s).
CONFIGS = [LoopConfig(), LoopConfig(law="printed", error_pose="printed", plant_point="A"),
           LoopConfig(law="point_A", plant_point="A")]
#: Five runs: the plant's mass and the controller's k1 varied, one run starting off the path.
PLANTS = batch.parameter_arrays(TABLE_I, m_a=[8.0, 9.0, 10.0, 11.0, 12.0])
CONTROLLERS = batch.parameter_arrays(TABLE_I, k1=[2.0, 3.0, 5.0, 4.0, 1.0])
START = Start(pose=([0.0, 0.0, 0.3, 0.0, 0.0], 0.0, 0.0))


def scale(run, name):
    """A signal's scale: its largest magnitude over the batch.  An applied torque is the commanded
    one clipped (1-Lipschitz), so its rounding is that of the commanded torque, whose scale it
    takes (under a limit of 1 N m the point-A law commands 39 N m: 2e-12 N m apart)."""
    source = f"{name}_cmd" if name in ("tau_R", "tau_L") else name
    return np.nanmax(np.abs(run[source]))


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
@pytest.mark.parametrize("limit", [None, [1.0, 2.0, 1.5, np.inf, 3.0]], ids=["free", "limited"])
@pytest.mark.parametrize("loop", CONFIGS, ids=lambda c: f"{c.law}-{c.error_pose}-{c.plant_point}")
def test_the_compiled_batch_agrees_with_the_numpy_path_to_1e_12_of_each_signals_scale(loop, limit):
    kwargs = dict(loop=loop, torques=Torques(limit=limit), start=START, t_final=2.0)
    expected = batch.simulate_batch(PLANTS, CONTROLLERS, **kwargs)
    run = batch.simulate_batch(PLANTS, CONTROLLERS, solver=COMPILED, **kwargs)
    assert run.engine == run.settings["engine"] == "compiled" and run.settings["fallback"] is None
    for name in batch.RECORDABLE:
        assert np.array_equal(np.isnan(run[name]), np.isnan(expected[name])), name
        error = np.nanmax(np.abs(run[name] - expected[name]))
        assert error <= 1e-12 * scale(expected, name), (name, error)
    for name, value in expected.final.items():
        np.testing.assert_allclose(run.final[name], value, rtol=0,
                                   atol=1e-12 * np.max(np.abs(value)))
    for peak in ("peak_abs_tau", "peak_abs_tau_cmd"):
        np.testing.assert_allclose(getattr(run, peak), getattr(expected, peak), rtol=1e-12)
    assert np.array_equal(run.diverged, expected.diverged)


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_a_diverging_run_and_a_reference_started_per_run_agree_too():
    light = dataclasses.replace(TABLE_I, **{f: getattr(TABLE_I, f) / 30
                                            for f in ("m_a", "m_w", "I_a", "I_m", "I_w")})
    kwargs = dict(start=Start(reference_pose=([0.0, 0.5, 0.0], 0.0, -1.0)), t_final=1.0,
                  solver=FixedStep(tableau="RK4", step=0.01))
    expected = batch.simulate_batch([TABLE_I, light, TABLE_I], TABLE_I, **kwargs)
    run = batch.simulate_batch([TABLE_I, light, TABLE_I], TABLE_I,
                               **{**kwargs, "solver": dataclasses.replace(kwargs["solver"],
                                                                          engine="compiled")})
    assert run.diverged.tolist() == expected.diverged.tolist() == [False, True, False]
    np.testing.assert_array_equal(run.t_diverged, expected.t_diverged)
    for name in batch.RECORDABLE:
        assert np.array_equal(np.isnan(run[name]), np.isnan(expected[name])), name
        assert np.nanmax(np.abs(run[name] - expected[name])) <= 1e-12 * scale(expected, name)


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_the_kernel_is_a_numba_dispatcher_compiled_once_for_every_batch():
    # inputs broadcast or read-only, shared or per run, any recording: all copied to one layout,
    # so the kernel has one signature, none of its arrays read-only
    for kwargs in (dict(record=()), dict(record=("x", "tau_R")),
                   dict(start=Start(pose=(np.broadcast_to(0.0, (3,)), 0.0, 0.0))),
                   dict(torques=Torques(limit=np.broadcast_to(2.0, (3,))))):
        batch.simulate_batch(t_final=0.1, solver=COMPILED, **kwargs)
    compiled, why = kernel.compiled(LoopConfig())
    assert why is None
    assert isinstance(compiled, numba.core.registry.CPUDispatcher)
    assert compiled.py_func.__name__ == codegen.function_name("kernel", LoopConfig(), "numba")
    assert len(compiled.signatures) == 1
    arrays = [t for t in compiled.signatures[0] if isinstance(t, numba.types.Array)]
    assert arrays and all(t.mutable for t in arrays)
    assert compiled.targetoptions.get("nogil") is True
    # no test before each division, which kept the loops over a block of runs from vectorising
    assert compiled.targetoptions.get("error_model") == "numpy"


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_the_split_over_threads_changes_no_bit(monkeypatch):
    plants = batch.parameter_arrays(TABLE_I, m_a=np.linspace(8.0, 12.0, 7))
    runs = []
    for count in (1, 3, 7):
        monkeypatch.setattr(kernel, "threads", lambda n, count=count: count)
        runs.append(batch.simulate_batch(plants, TABLE_I, t_final=0.5, solver=COMPILED))
    for run in runs[1:]:
        for name in batch.RECORDABLE:
            np.testing.assert_array_equal(run[name], runs[0][name])


@pytest.fixture
def fresh_kernels():
    kernel.compiled.cache_clear()
    yield
    kernel.compiled.cache_clear()


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_sources_not_those_generated_from_fall_back_to_numpy_saying_why(monkeypatch,
                                                                         fresh_kernels):
    monkeypatch.setattr(codegen, "current", lambda: False)
    run = batch.simulate_batch(t_final=0.2, solver=COMPILED)
    assert run.engine == run.settings["engine"] == "numpy"
    assert "make generate" in run.settings["fallback"]
    expected = batch.simulate_batch(t_final=0.2)
    np.testing.assert_array_equal(run["x"], expected["x"])


def test_numba_missing_falls_back_to_numpy_saying_why(monkeypatch, fresh_kernels):
    monkeypatch.setitem(sys.modules, "numba", None)   # import numba raises ImportError
    run = batch.simulate_batch(t_final=0.2, solver=COMPILED)
    assert run.engine == "numpy" and "Numba is not installed" in run.settings["fallback"]


def test_a_disturbance_runs_on_the_numpy_path_saying_why():
    run = batch.simulate_batch(t_final=0.2, solver=COMPILED,
                               torques=Torques(disturbance=lambda t: (0.1, 0.0)))
    assert run.engine == "numpy" and "disturbance" in run.settings["fallback"]


def test_a_long_compiled_batch_is_refused_before_its_stage_arrays_are_made(monkeypatch):
    # 5e6 steps of 12 stages: the reference's values (1.8 GiB) and a table per thread (2.2 GiB
    # each) grow with the steps, not the runs; the recorded signals' check does not see them
    calls, check_reference = [], batch.check_reference

    def counted(*args):   # were the check missing, fail once the stage arrays are being filled
        calls.append(1)
        if len(calls) > 10**4:   # (the step limit reads the reference at the 1001 output times)
            raise AssertionError("the compiled batch began to fill its stage arrays")
        return check_reference(*args)
    monkeypatch.setattr(batch, "check_reference", counted)
    monkeypatch.setattr(batch, "memory_limit", lambda: 2**30)
    with pytest.raises(ValueError, match=r"^5000000 steps of 12 stages \(the reference's values and "
                                         r"the compiled kernel's tables\) need about 4\.\d+ GiB, more"):
        batch.simulate_batch(t_final=1e5, solver=FixedStep(output_step=100.0, engine="compiled"))


def test_the_numpy_engine_says_so_with_no_fallback():
    run = batch.simulate_batch(t_final=0.1)
    assert run.engine == "numpy" and run.settings["fallback"] is None


def test_an_unknown_engine_is_refused_naming_it():
    with pytest.raises(ValueError, match="engine"):
        FixedStep(engine="fortran")


#: Compiles the main configuration's kernel in a fresh process and prints the seconds it took.
_COMPILE = """
    import time
    import numpy
    from ddmr import kernel
    from ddmr.batch import FixedStep, simulate_batch
    from ddmr.codegen import LoopConfig
    simulate_batch(t_final=0.1)            # ddmr's own first-call costs, outside the timing
    cpu, wall = time.process_time(), time.perf_counter()
    compiled, why = kernel.compiled(LoopConfig())   # imports Numba, compiles or loads
    run = simulate_batch(t_final=0.1, solver=FixedStep(engine="compiled"))
    assert why is None and run.engine == "compiled"
    print(time.process_time() - cpu, time.perf_counter() - wall)
"""


@pytest.mark.slow
def test_compilation_is_bounded_cold_and_cached_by_numba_warm(tmp_path):
    # the CPU seconds of the process (the compiler is single-threaded): what a quiet machine takes
    # in wall time, where a machine shared with other jobs (as the test suite's) stretches it
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    seconds = []
    for _ in range(2):   # cold: an empty cache directory; warm: the same one, filled
        result = subprocess.run([sys.executable, "-c", textwrap.dedent(_COMPILE)], cwd=ROOT,
                                env=env, capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stderr[-3000:]
        seconds.append([float(word) for word in result.stdout.split()[-2:]])
    (cold, _), (warm, _) = seconds
    assert cold <= 20.0 and warm < 1.0, seconds
    assert any((tmp_path / "numba").rglob("*.nbi")), "Numba's cache index was not written"


# --- the reference pose integrated apart, the tableau's zeros skipped ------------------------------

def test_the_kernels_sparse_tableau_holds_every_nonzero_coefficient_and_only_those():
    for name, make in batch.tableaus.TABLEAUS.items():
        A, b, _, _ = make()
        table = batch._nonzero(A, b)
        rebuilt = np.zeros((len(b) + 1, len(b)))
        for j, row in enumerate([*A, b]):
            count, columns = table[j, 0], table[j, 1:1 + table[j, 0]]
            assert list(columns) == sorted(columns) and not table[j, 1 + count:].any(), (name, j)
            rebuilt[j, columns] = row[columns]
            assert np.all(row[columns] != 0), (name, j)
        np.testing.assert_array_equal(rebuilt, np.vstack([A, b]), err_msg=name)


def _plain_reference(start, reference, tableau, n_steps, h):
    """The reference pose at the start of every step by plain Python: reference_rates (the "math"
    backend, in Python's math) summed over the stages term by term, zeros included, in the order
    of the stages: the kernel's table must be these bits."""
    rates = codegen.functions(LoopConfig(), "math", ("reference_rates",))["reference_rates"]
    A, b, c, _ = tableau
    s, poses = list(start), [tuple(start)]
    for step in range(n_steps):
        K = []
        for j in range(len(b)):
            z = [s[r] + sum((h * A[j, l] * K[l][r] for l in range(j)), 0.0) for r in range(3)]
            v_r, omega_r, _, _ = reference(step * h + c[j] * h)
            K.append(rates(z[2], v_r, omega_r))
        s = [s[r] + sum((h * b[l] * K[l][r] for l in range(len(b))), 0.0) for r in range(3)]
        poses.append(tuple(s))
    return np.array(poses).T


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_the_kernels_reference_pose_is_the_stage_sums_in_order_bit_for_bit():
    from ddmr.scenario import paper_reference
    solver = FixedStep(step=0.05, output_step=0.05, engine="compiled")   # DOP853
    start = Start(reference_pose=(0.1, -0.2, 0.3))
    run = batch.simulate_batch(t_final=1.0, start=start, solver=solver)
    assert run.engine == "compiled", run.settings["fallback"]
    expected = _plain_reference((0.1, -0.2, 0.3), paper_reference, batch.tableaus.dop853(), 20, 0.05)
    for r, name in enumerate(("x_r", "y_r", "phi_r")):
        np.testing.assert_array_equal(run[name][0], expected[r], err_msg=name)
        assert run.final[name][0] == expected[r][-1], name


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_runs_with_different_reference_starts_get_what_each_gets_alone(monkeypatch):
    # the starts alternate (the table is recomputed at every run) and differ in one entry each
    poses = [(0.0, 0.0, 0.0), (0.0, 0.4, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, -0.5), (0.3, 0.0, -0.5)]
    plants = [TABLE_I, dataclasses.replace(TABLE_I, m_a=12.0)] * 2 + [TABLE_I]
    kwargs = dict(t_final=1.0, solver=COMPILED)
    alone = [batch.simulate_batch(plant, start=Start(reference_pose=pose), **kwargs)
             for plant, pose in zip(plants, poses)]
    for count in (1, 2):
        monkeypatch.setattr(kernel, "threads", lambda n, count=count: count)
        run = batch.simulate_batch(plants, start=Start(reference_pose=tuple(zip(*poses))), **kwargs)
        for i, single in enumerate(alone):
            for name in batch.RECORDABLE:
                np.testing.assert_array_equal(run[name][i], single[name][0], err_msg=(count, i, name))
            for name in single.final:
                assert run.final[name][i] == single.final[name][0], (count, i, name)


def _straight(t):
    return 2.0, 0.0, 0.0, 0.0


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_a_reference_that_leaves_the_state_limit_marks_its_run_diverged_as_on_the_numpy_path():
    # the reference of run 1 runs out through x = 200 at t = 0.5 s; its robot, behind, does not
    kwargs = dict(reference=_straight, t_final=1.0,
                  start=Start(pose=([0.0, 198.0], 0.0, 0.0), reference_pose=([0.0, 199.0], 0.0, 0.0)))
    solver = FixedStep(tableau="RK4", step=0.01, state_limit=200.0)
    expected = batch.simulate_batch(solver=solver, **kwargs)
    run = batch.simulate_batch(solver=dataclasses.replace(solver, engine="compiled"), **kwargs)
    assert expected.diverged.tolist() == run.diverged.tolist() == [False, True]
    assert np.nanmax(np.abs(run["x"][1])) < 200.0
    np.testing.assert_array_equal(run.t_diverged, expected.t_diverged)
    for name in batch.RECORDABLE:
        assert np.array_equal(np.isnan(run[name]), np.isnan(expected[name])), name


@pytest.mark.slow   # compiles the kernel, or builds the loop in memory: seconds
def test_a_run_gets_the_same_bits_in_any_block_of_runs(monkeypatch):
    # more runs than a block (codegen.KERNEL_BLOCK), split over 1 and 3 threads: each run's lane
    # in its block and the block's length change, its bits do not; one run diverges mid-block
    n = 2 * codegen.KERNEL_BLOCK + 3
    light = dataclasses.replace(TABLE_I, **{f: getattr(TABLE_I, f) / 30
                                            for f in ("m_a", "m_w", "I_a", "I_m", "I_w")})
    plants = [dataclasses.replace(TABLE_I, m_a=m) for m in np.linspace(8.0, 12.0, n)]
    plants[codegen.KERNEL_BLOCK + 1] = light
    controllers = [dataclasses.replace(TABLE_I, k1=k) for k in np.linspace(2.0, 4.0, n)]
    poses = np.linspace(-0.2, 0.2, n)
    kwargs = dict(t_final=1.0, solver=dataclasses.replace(COMPILED, tableau="RK4", step=0.01))
    runs = []
    for count in (1, 3):
        monkeypatch.setattr(kernel, "threads", lambda n, count=count: count)
        runs.append(batch.simulate_batch(plants, controllers, start=Start(pose=(poses, 0.0, 0.0)),
                                         **kwargs))
    assert runs[0].diverged.tolist() == [i == codegen.KERNEL_BLOCK + 1 for i in range(n)]
    for i in (0, codegen.KERNEL_BLOCK - 1, codegen.KERNEL_BLOCK + 1, n - 1):
        alone = batch.simulate_batch(plants[i], controllers[i],
                                     start=Start(pose=(float(poses[i]), 0.0, 0.0)), **kwargs)
        for run in runs:
            for name in batch.RECORDABLE:
                np.testing.assert_array_equal(run[name][i], alone[name][0], err_msg=(i, name))
            np.testing.assert_array_equal(run.t_diverged[i], alone.t_diverged[0])
            for name in alone.final:
                np.testing.assert_array_equal(run.final[name][i], alone.final[name][0])
            assert run.peak_abs_tau[i] == alone.peak_abs_tau[0]
            assert run.peak_abs_tau_cmd[i] == alone.peak_abs_tau_cmd[0]
