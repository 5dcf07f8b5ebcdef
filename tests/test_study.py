"""ddmr.study.batch_metrics: the numbers it keeps are those of the runs (checked against solve_ivp's
run and ddmr.verdicts.friction_need, and against one simulate_batch of the same runs), the
chunking changes nothing, its working memory does not grow with the number of runs, bad input is
named.
"""
import dataclasses
import gc
import weakref

import numpy as np
import pytest

from ddmr import TABLE_I, batch, metrics, simulation, study, verdicts
from ddmr.batch import FixedStep, Torques
from ddmr.scenario import Start
from ddmr.study import Keep

GRID = np.linspace(0.0, 10.0, 501)   # the batch's default output grid


@pytest.fixture(scope="module")
def main_scenario():
    return study.batch_metrics(), simulation.simulate(t_eval=GRID)


@pytest.mark.slow
def test_the_main_scenarios_numbers_are_those_of_its_solve_ivp_run(main_scenario):
    kept, sim = main_scenario
    assert kept.n_runs == 1 and not kept.diverged[0] and not kept.too_coarse[0]
    # linear interpolation of the margin between output times 0.02 s apart, against Brent's
    # method on solve_ivp's dense output: 1e-4 s apart
    assert kept["settle_time"][0] == pytest.approx(metrics.settle_time(sim), abs=2e-4)
    assert kept["friction_needed"][0] == pytest.approx(verdicts.friction_need(sim).largest,
                                                       rel=1e-6, abs=0)
    assert kept["max_position_error"][0] == pytest.approx(
        np.max(np.hypot(sim.x_e, sim.y_e)), rel=1e-6, abs=0)
    assert kept["max_heading_error"][0] == pytest.approx(np.max(np.abs(sim.phi_e)), rel=1e-6, abs=0)


def _inputs(n):
    rng = np.random.default_rng(3)
    plants = batch.parameter_arrays(TABLE_I, m_a=rng.uniform(8.0, 14.0, n))
    controllers = batch.parameter_arrays(TABLE_I, k1=rng.uniform(2.0, 6.0, n))
    options = dict(t_final=2.0, start=Start(pose=(rng.uniform(-0.2, 0.2, n), 0.0, 0.0)),
                   torques=Torques(limit=rng.uniform(1.0, 4.0, n)))
    return plants, controllers, options


@pytest.mark.slow
def test_each_runs_numbers_are_those_of_one_batch_of_all_the_runs():
    plants, controllers, options = _inputs(7)
    kept = study.batch_metrics(plants, controllers, keep=Keep(chunk=3), **options)
    whole = batch.simulate_batch(plants, controllers, **options)
    np.testing.assert_allclose(kept["settle_time"], metrics.settle_time(whole), rtol=1e-12)
    np.testing.assert_allclose(kept["peak_abs_tau"], whole.peak_abs_tau, rtol=1e-12)
    np.testing.assert_allclose(kept["max_position_error"],
                               np.max(whole.position_error(), axis=1), rtol=1e-12)
    for i in (0, 4, 6):   # the friction of each run with its own plant
        one = dataclasses.replace(TABLE_I, m_a=float(plants["m_a"][i]))
        alone = study.batch_metrics(one, dataclasses.replace(TABLE_I, k1=float(controllers["k1"][i])),
                                    keep=Keep(metrics=("friction_needed",)),
                                    **{**options, "start": Start(pose=(options["start"].pose[0][i], 0.0, 0.0)),
                                       "torques": Torques(limit=float(options["torques"].limit[i]))})
        assert kept["friction_needed"][i] == pytest.approx(alone["friction_needed"][0], rel=1e-12, abs=0)


@pytest.mark.slow
def test_the_chunking_changes_no_bit_on_the_compiled_engine():
    plants, controllers, options = _inputs(9)
    options["solver"] = FixedStep(engine="compiled")
    runs = [study.batch_metrics(plants, controllers, keep=Keep(chunk=c), **options)
            for c in (9, 4, 1)]
    assert runs[0].settings["engine"] == "compiled"
    for other in runs[1:]:
        for name in study.METRICS:
            np.testing.assert_array_equal(other[name], runs[0][name])


@pytest.mark.slow
def test_a_study_runs_in_chunks_and_keeps_no_chunk(monkeypatch):
    # what bounds its working memory (benchmarks/run.py measures the peak RSS at 1e4-1e6 runs):
    # every batch of at most Keep.chunk runs, and none alive when the next one starts
    simulate_batch, sizes, alive = batch.simulate_batch, [], []

    def spy(*args, **kwargs):
        gc.collect()
        alive.append(sum(ref() is not None for ref in refs))
        result = simulate_batch(*args, **kwargs)
        sizes.append(result.n_runs)
        refs.append(weakref.ref(result))
        return result
    refs = []
    monkeypatch.setattr(batch, "simulate_batch", spy)
    plants = batch.parameter_arrays(TABLE_I, m_a=np.linspace(9.0, 11.0, 23))
    kept = study.batch_metrics(plants, keep=Keep(chunk=10), t_final=0.2)
    assert sizes == [10, 10, 3] and alive == [0, 0, 0] and kept.n_runs == 23


def test_a_progress_bar_when_asked_and_none_off_a_terminal(capsys):
    study.batch_metrics(t_final=0.2, keep=Keep(progress=True, metrics=("peak_abs_tau",)))
    assert "run" in capsys.readouterr().err
    study.batch_metrics(t_final=0.2, keep=Keep(metrics=("peak_abs_tau",)))   # stderr not a tty
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("call, error, message", [
    (lambda: study.batch_metrics(record=("x",)), ValueError, "keep=Keep"),
    (lambda: study.batch_metrics(steps=3), TypeError, "unknown options \\['steps'\\]"),
    (lambda: study.batch_metrics(keep="all"), TypeError, "keep"),
    (lambda: Keep(metrics=("settle",)), ValueError, "metrics must name items"),
    (lambda: Keep(chunk=0), ValueError, "chunk"),
    (lambda: Keep(chunk=2.5), ValueError, "chunk"),
    (lambda: Keep(progress="yes"), ValueError, "progress"),
    (lambda: study.batch_metrics(batch.parameter_arrays(TABLE_I, m_a=[9.0, 10.0]),
                                 torques=Torques(disturbance=lambda t: ([0.0, 0.1], 0.0))),
     ValueError, "disturbance"),
    (lambda: study.batch_metrics(t_final=-1.0), ValueError, "t_final"),
])
def test_bad_input_is_named(call, error, message):
    with pytest.raises(error, match=message):
        call()


@pytest.mark.slow
def test_two_worker_processes_give_the_runs_of_one_process_bit_for_bit():
    distributed = pytest.importorskip("dask.distributed")
    # every metric, friction_needed too (the multipliers come from ddmr/generated.py)
    plants, controllers, options = _inputs(12)
    options["solver"] = FixedStep(engine="compiled")
    names = study.METRICS
    here = study.batch_metrics(plants, controllers, keep=Keep(names, chunk=5), **options)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        pids = set(client.run(lambda: __import__("os").getpid()).values())
        there = study.batch_metrics(plants, controllers, keep=Keep(names, chunk=3),
                                    cluster=client, **options)
    assert len(pids) == 2 and __import__("os").getpid() not in pids
    assert there.settings["engine"] == "compiled"
    for name in names:
        np.testing.assert_array_equal(there[name], here[name])
    np.testing.assert_array_equal(there.diverged, here.diverged)


def test_a_cluster_of_the_wrong_kind_is_named():
    with pytest.raises(TypeError, match="cluster must be"):
        study.batch_metrics(cluster=2)
