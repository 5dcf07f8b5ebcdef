"""Issue 34, the library's part: numbers from valid input right or refused (failures 3 and 4),
every integrator path's work bounded, scalars refused as arrays, the figures folder's variable
checked, and the atomic writer's temporaries of a killed writer removed."""
import dataclasses
import math
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from ddmr import TABLE_I, checks, files, metrics, plotting, simulation
from ddmr.layout import SIGNAL_NAMES, STATE_NAMES, SimulationError
from ddmr.parameters import RobotParameters
from ddmr.simulation import (MAX_PLANT_STEPS, Sampling, Solver, make_simulation, simulate,
                             simulate_sampled)
from ddmr.summary import key_numbers

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def main():
    return simulate()


def _values(numbers):
    return {key: entry["value"] for key, entry in numbers.items()}


# --- failure 3: key numbers on a coarse grid ------------------------------------------------------

def test_key_numbers_of_a_coarse_grid_are_the_runs(main):
    """simulate(t_eval=np.linspace(0, 10, 11)) gave tau_R_peak 0.223 N m at 0 s (the grid's
    largest value) where the run's is 2.117 N m at 0.100 s, with no warning."""
    coarse = key_numbers(simulate(t_eval=np.linspace(0.0, 10.0, 11)))
    assert round(coarse["tau_R_peak"]["value"], 3) == 2.117
    assert round(coarse["tau_R_peak_time"]["value"], 3) == 0.1
    assert _values(coarse) == pytest.approx(_values(key_numbers(main)), rel=1e-9, abs=1e-12)


def test_extremes_and_settling_of_a_coarse_grid_are_the_runs(main):
    coarse = simulate(t_eval=np.linspace(0.0, 10.0, 11))
    assert metrics.signed_extreme(coarse, "x_e") == pytest.approx(metrics.signed_extreme(main, "x_e"))
    assert metrics.settle_time(coarse) == pytest.approx(metrics.settle_time(main), abs=1e-10)


# --- failure 4: a run recorded from t = 5 s -------------------------------------------------------

def test_settling_of_a_run_recorded_from_5_s_is_the_runs(main):
    """settle_time returned 0.0 ("never left the band") for a run recorded from 5 s; it settles
    at 1.616 s."""
    late = simulate(t_eval=np.linspace(5.0, 10.0, 501))
    assert round(metrics.settle_time(late), 3) == 1.616
    assert metrics.settle_time(late, 0.005, 0.005) == pytest.approx(
        metrics.settle_time(main, 0.005, 0.005), abs=1e-10)


def test_key_numbers_of_a_run_recorded_from_5_s_are_the_runs(main):
    """key_numbers failed with a time the user never passed ("got array([0.])")."""
    late = key_numbers(simulate(t_eval=np.linspace(5.0, 10.0, 501)))
    assert _values(late) == pytest.approx(_values(key_numbers(main)), rel=1e-9, abs=1e-12)


def test_a_record_without_dense_output_not_from_0_is_refused():
    sampled = simulate_sampled(t_final=0.5)
    half = make_simulation(sampled.t[100:], [getattr(sampled, n)[100:] for n in STATE_NAMES],
                           [getattr(sampled, n)[100:] for n in SIGNAL_NAMES], sampled.params,
                           sampled.reference, sampled.start, sampled.loop, sampled.settings)
    for read in (metrics.settle_time, key_numbers, lambda s: metrics.signed_extreme(s, "x_e")):
        with pytest.raises(ValueError, match=r"recorded on \[0.1, 0.5\] s, not from t = 0"):
            read(half)


def test_a_batch_recorded_not_from_0_is_refused():
    from ddmr.batch import simulate_batch
    batch = simulate_batch(t_final=0.1)
    late = dataclasses.replace(batch, t=batch.t + 1.0)
    with pytest.raises(ValueError, match=r"the batch is recorded on \[1, 1.1\] s, not from t = 0"):
        metrics.settle_time(late)


# --- scalars refused as arrays ----------------------------------------------------------------------

ROBOT_FIELDS = [f.name for f in dataclasses.fields(RobotParameters)]


@pytest.mark.parametrize("field", ROBOT_FIELDS)
def test_every_robot_field_refuses_an_array(field):
    """One field used to be refused with a NumPy message, another stored and failing later."""
    with pytest.raises(ValueError, match=rf"^{field} must be one real number, not an array of shape \(2,\)"):
        dataclasses.replace(TABLE_I, **{field: np.array([1.0, 2.0])})
    one = dataclasses.replace(TABLE_I, **{field: np.array(getattr(TABLE_I, field))})   # 0-d: a number
    assert type(getattr(one, field)) is float


@pytest.mark.parametrize("options, field", [
    (lambda a: Solver(rtol=a), "rtol"), (lambda a: Solver(atol=a), "atol"),
    (lambda a: Solver(max_step=a), "max_step"), (lambda a: Solver(max_rhs=a), "max_rhs"),
    (lambda a: Solver(state_limit=a), "state_limit"), (lambda a: Sampling(step=a), "step"),
    (lambda a: Sampling(plant_step=a), "plant_step"), (lambda a: Sampling(state_limit=a), "state_limit"),
    (lambda a: simulate(t_final=a), "t_final"), (lambda a: simulate_sampled(t_final=a), "t_final"),
    (lambda a: metrics.settle_time(simulate(t_final=0.1), position=a), "position"),
    (lambda a: metrics.settle_time(simulate(t_final=0.1), heading=a), "heading"),
    (lambda a: simulate(t_final=0.1).until(a), "t_end"),
])
def test_options_and_thresholds_refuse_an_array(options, field):
    with pytest.raises(ValueError, match=rf"^{field} must .*(one|a) real number"):
        options(np.array([1e-3, 2e-3]))


@pytest.mark.parametrize("given", [np.array([5.0]), np.ones((2, 2)), [5.0], (5.0, 6.0)])
@pytest.mark.parametrize("field", ["k1", "R", "d"])
def test_a_robot_field_refuses_every_kind_of_sequence(field, given):
    with pytest.raises(ValueError, match=rf"^{field} must be (one|a) real number"):
        dataclasses.replace(TABLE_I, **{field: given})


@pytest.mark.parametrize("call, name", [
    (lambda sim, a: metrics.signal_at(sim, "tau_R", a), "t"),
    (lambda sim, a: metrics.signed_extreme(sim, "tau_R", t_max=a), "t_max"),
])
def test_a_time_of_a_metric_refuses_an_array(call, name):
    """signal_at said "times must be ... got array([[0.1, 0.2]])", signed_extreme failed with
    NumPy's "operands could not be broadcast"."""
    with pytest.raises(ValueError, match=rf"^{name} must be one real number"):
        call(simulate(t_final=0.5), np.array([0.1, 0.2]))


@pytest.mark.parametrize("t_max, sign, says", [(-1.0, None, "t_max must be > 0"),
                                                (1e-9, None, "t_max must cover at least two times"),
                                                (0.5, -1, "sign must be None .* or 1"),
                                                (0.5, "max", "sign must be None .* or 1")])
def test_signed_extreme_refuses_a_window_with_no_times_or_an_odd_sign(t_max, sign, says):
    """t_max before the run gave NumPy's "attempt to get argmax of an empty sequence"; sign=-1
    was read as the largest magnitude."""
    with pytest.raises(ValueError, match=rf"^{says}"):
        metrics.signed_extreme(simulate(t_final=0.5), "tau_R", t_max=t_max, sign=sign)


def test_the_perturbation_size_refuses_an_array():
    from ddmr import layout
    with pytest.raises(ValueError, match=r"^size must be one real number"):
        layout.perturb_starts(np.array([1e-12, 0.0]))


def test_a_check_that_takes_arrays_still_does():
    assert checks.real("k1", np.array([5.0, 6.0])).tolist() == [5.0, 6.0]   # a batch's fields


# --- every integrator path's work bounded -----------------------------------------------------------

@pytest.mark.parametrize("bad", [0.5, 0, 1.5, -3, math.inf, np.array([10, 20])])
def test_max_rhs_is_a_whole_number_of_at_least_1(bad):
    """max_rhs = 0.5 was stored as 0: the first call stopped the run with a division by zero."""
    with pytest.raises(ValueError, match="max_rhs must"):
        Solver(max_rhs=bad)
    assert Solver(max_rhs=np.int64(7)).max_rhs == 7 and Solver(max_rhs=7.0).max_rhs == 7


@pytest.mark.parametrize("t_eval", [None, "steps"])
def test_both_continuous_paths_stop_at_max_rhs(t_eval):
    start = time.perf_counter()
    with pytest.raises(SimulationError, match=r"more than max_rhs = 50 evaluations"):
        simulate(t_final=10.0, t_eval=t_eval, solver=Solver(max_rhs=50))
    with pytest.raises(SimulationError, match=r"more than max_rhs = 1 evaluations .* in the "
                                              r"integrator's first steps .*raise max_rhs"):
        simulate(t_final=10.0, t_eval=t_eval, solver=Solver(max_rhs=1))
    assert time.perf_counter() - start < 30


def test_a_long_run_is_not_called_stiff():
    """A run longer than max_rhs allows, at Table I's gains, was reported as "probably stiff"."""
    with pytest.raises(SimulationError) as error:
        simulate(t_final=10.0, solver=Solver(max_rhs=500))
    message = str(error.value)
    assert "stiff" not in message and "the run is long for max_rhs" in message
    assert "more than max_rhs = 500 evaluations" in message and "t_final = 10 s needs about" in message


@pytest.mark.slow   # 0.9 s
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")   # Radau's numerical Jacobian
def test_stiff_gains_are_named_for_an_explicit_method_only():
    """Gains of 2000 1/s hold DOP853's steps by stability (about 7e-5 s of run per evaluation):
    the message says so; Radau on the same loop is not called stiff."""
    stiff = dataclasses.replace(TABLE_I, k1=2000.0, k2=2000.0, k3=2000.0, k4=2000.0)
    with pytest.raises(SimulationError, match=r"the loop is stiff \(its largest gain is 2000 1/s"):
        simulate(stiff, t_final=10.0, solver=Solver(max_rhs=20_000))
    with pytest.raises(SimulationError) as error:
        simulate(stiff, t_final=10.0, solver=Solver(method="Radau", max_rhs=20_000))
    assert "stiff" not in str(error.value)


@pytest.mark.parametrize("t, calls", [(0.0, 1), (0.0, 10**6), (1e-6, 5), (-0.0, 300)])
def test_the_work_message_divides_by_no_zero_time(t, calls):
    """At t = 0 (or in the first probes) the message had "at that rate ... needs calls t_final / t"."""
    message = simulation._too_much_work(t, calls, 10.0, Solver(), 10.0)
    assert f"more than max_rhs = {calls} evaluations" in message and "first steps" in message
    assert "needs about" not in message and "stiff" not in message


def test_a_run_held_by_max_step_names_it():
    with pytest.raises(SimulationError, match=r"max_step = 0.0001 s holds the steps; raise max_step"):
        simulate(t_final=10.0, solver=Solver(max_step=1e-4, max_rhs=5000))


def test_the_sampled_path_refuses_more_plant_steps_than_its_bound_before_it_starts():
    """A tiny plant_step made each sample take hours."""
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"more than MAX_PLANT_STEPS = 1000000; shorten t_final or "
                                         r"raise plant_step"):
        simulate_sampled(t_final=10.0, sampling=Sampling(plant_step=1e-9))
    with pytest.raises(ValueError, match=r"makes 2e\+06 points, more than the limit"):
        simulate_sampled(t_final=2.0, sampling=Sampling(step=1e-6))   # samples alone
    assert time.perf_counter() - start < 5
    assert MAX_PLANT_STEPS >= 10 / 1e-3   # the default run fits: 10 s of 1 ms samples


@pytest.mark.slow   # MuJoCo
def test_mujoco_work_is_bounded_before_it_starts():
    """A tiny MuJoCo timestep made the settling alone (0.05 s of standing) take hours, and a run
    of closed_loop_run or open_loop had no bound at all."""
    contact = pytest.importorskip("ddmr.contact_model")
    from ddmr.mjcf import ContactSettings
    tiny = ContactSettings(timestep=1e-11, time_constant=2e-11)
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"^the settling \(settings.settle\) of 0.05 s at timestep = "
                                         r"1e-11 s makes 5e\+09 MuJoCo steps, more than "
                                         r"MAX_MUJOCO_STEPS = 1000000"):
        contact.Robot(TABLE_I, tiny)
    like = simulate_sampled(t_final=0.5, sampling=Sampling(derivative="exact"))
    fine = ContactSettings(timestep=1e-7, time_constant=2e-7, settle=0.0)   # 5e6 steps in 0.5 s
    for run in (contact.closed_loop_run, contact.open_loop):
        with pytest.raises(ValueError, match=r"^the run \(its settling and its samples\) of 0.5 s "
                                             r"at timestep = 1e-07 s makes 5e\+06 MuJoCo steps"):
            run(like, fine)
    robot = contact.Robot(TABLE_I, dataclasses.replace(fine, settle=1e-3))
    with pytest.raises(ValueError, match=r"^a step of 1 s at timestep = 1e-07 s makes 1e\+07"):
        robot.step(0.0, 0.0, 1.0)
    assert time.perf_counter() - start < 30
    # the paper's 10 s run at the default timestep fits, several times over
    assert contact.MAX_MUJOCO_STEPS >= 5 * (10.0 + ContactSettings().settle) / ContactSettings().timestep


def test_the_output_grid_is_bounded():
    with pytest.raises(ValueError, match="MAX_OUTPUT_POINTS|more than"):
        simulate(t_final=1e6)


# --- the figures folder's variable ------------------------------------------------------------------

@pytest.mark.parametrize("value", ["", "  ", "\t"])
def test_a_blank_figures_variable_is_refused_naming_it(value, monkeypatch, tmp_path):
    """A blank DDMR_FIGURES_DIR (DDMR_FIGURES_DIR=$UNSET) used to send every file to ./figures,
    perhaps a checkout's published figures."""
    monkeypatch.setenv(plotting.OUTPUT_VARIABLE, value)
    with pytest.raises(ValueError, match=r"^DDMR_FIGURES_DIR is set but blank"):
        plotting.figures_dir(tmp_path)


@pytest.mark.parametrize("where", ["file", "file/inside"])
def test_a_figures_variable_naming_a_file_is_refused_naming_it(where, monkeypatch, tmp_path):
    (tmp_path / "file").write_text("a user's file\n")
    monkeypatch.setenv(plotting.OUTPUT_VARIABLE, str(tmp_path / where))
    with pytest.raises(ValueError, match=rf"^DDMR_FIGURES_DIR = .*{where}.* is not a folder: "
                                         rf".*file is a file"):
        plotting.figures_dir()
    assert (tmp_path / "file").read_text() == "a user's file\n"


def test_save_figure_into_a_file_is_refused_naming_it(tmp_path):
    import matplotlib.pyplot as plt
    (tmp_path / "f").write_text("x")
    fig = plt.figure()
    try:
        with pytest.raises(ValueError, match=r"^directory .* is not a folder"):
            plotting.save_figure(fig, "a", tmp_path / "f")
    finally:
        plt.close(fig)
    assert (tmp_path / "f").read_text() == "x"


# --- the atomic writer: a killed writer, a symlink --------------------------------------------------

_KILLED = """
import os, pathlib, sys, time
from ddmr.files import atomic_path
with atomic_path(sys.argv[1]) as tmp:
    tmp.write_text("half of the new")
    print(tmp, flush=True)
    time.sleep(60)
"""


def _killed_writer(target):
    """A writer killed with SIGKILL after its temporary is created and partly written."""
    child = subprocess.Popen([sys.executable, "-c", _KILLED, str(target)], stdout=subprocess.PIPE,
                             text=True)
    try:
        tmp = pathlib.Path(child.stdout.readline().strip())
        assert tmp.read_text() == "half of the new"
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
        child.stdout.close()
    assert child.returncode == -signal.SIGKILL
    return tmp


def test_a_killed_writer_leaves_the_target_whole_and_its_temporary_is_removed(tmp_path):
    target = tmp_path / "key_numbers.json"
    target.write_text("old\n")
    tmp = _killed_writer(target)
    assert target.read_text() == "old\n" and tmp.exists()   # SIGKILL runs no cleanup
    assert tmp.name.startswith(".key_numbers.json.") and ".tmp" in tmp.name   # ignored by git
    files.write_text(target, "new\n")
    assert target.read_text() == "new\n" and sorted(p.name for p in tmp_path.iterdir()) == [
        "key_numbers.json"]


def test_a_killed_writers_temporary_is_ignored_by_git(tmp_path):
    tmp = _killed_writer(ROOT / "figures" / "hostile_probe.json")
    try:
        ignored = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "-q", str(tmp)])
        assert ignored.returncode == 0, tmp
    finally:
        tmp.unlink()


def test_a_live_writers_temporary_is_left_alone(tmp_path):
    """Another process writing the same target: its temporary is not removed under it."""
    target = tmp_path / "f.txt"
    child = subprocess.Popen([sys.executable, "-c", _KILLED, str(target)], stdout=subprocess.PIPE,
                             text=True)
    try:
        tmp = pathlib.Path(child.stdout.readline().strip())
        files.write_text(target, "mine\n")
        assert tmp.exists() and target.read_text() == "mine\n"
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
        child.stdout.close()


def test_other_files_beside_the_target_are_left_alone(tmp_path):
    """Only a regular file named exactly as atomic_path names a temporary of this target
    (mkstemp's 8 characters of [a-z0-9_]) is taken for a dead writer's."""
    kept = [".f.txt.notes", ".f.txt.1.tmp", "f.txt.tmp", ".g.txt.99999999.abc.tmp.txt",
            ".f.txt.my-notes.tmp.txt", ".f.txt.abcdefghi.tmp.txt", ".f.txt.ABCDEFGH.tmp.txt"]
    for name in kept:
        (tmp_path / name).write_text("a user's\n")
    (tmp_path / ".f.txt.folder01.tmp.txt").mkdir()                     # the pattern, a folder
    (tmp_path / ".f.txt.link0001.tmp.txt").symlink_to(tmp_path / kept[0])   # the pattern, a link
    os.mkfifo(tmp_path / ".f.txt.fifo0001.tmp.txt")                    # the pattern, a FIFO
    files.write_text(tmp_path / "f.txt", "x\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        kept + ["f.txt", ".f.txt.folder01.tmp.txt", ".f.txt.link0001.tmp.txt",
                ".f.txt.fifo0001.tmp.txt"])


def test_a_target_that_is_a_folder_or_under_a_file_is_refused_naming_it(tmp_path):
    """os.replace onto a folder, or mkdir under a file, raised a bare IsADirectoryError or
    FileExistsError ("[Errno 17] File exists: ...") naming neither the target nor the file."""
    (tmp_path / "folder").mkdir()
    (tmp_path / "notes.txt").write_text("a user's\n")
    with pytest.raises(IsADirectoryError, match=r"folder is a folder, not a file to write"):
        files.write_text(tmp_path / "folder", "x")
    for target in (tmp_path / "notes.txt" / "k.json", tmp_path / "notes.txt" / "sub" / "k.json"):
        with pytest.raises(NotADirectoryError, match=r"k.json cannot be written: .*notes.txt is a "
                                                      r"file, not a folder"):
            files.write_text(target, "x")
    assert (tmp_path / "notes.txt").read_text() == "a user's\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder", "notes.txt"]


def test_a_symlinked_file_is_written_through_its_link(tmp_path):
    """A symlinked notebook was replaced by a regular file: the rename replaced the link."""
    real = tmp_path / "real" / "nb.ipynb"
    real.parent.mkdir()
    real.write_text("old")
    link = tmp_path / "nb.ipynb"
    link.symlink_to(os.path.relpath(real, tmp_path))
    files.write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["nb.ipynb", "real"]
