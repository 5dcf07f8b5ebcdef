"""A stand-in for another CPU: the printed text of a notebook survives a 1e-12 change of every
initial state.

CPUs differ in the last bits of their floating point (SIMD kernels of NumPy and MuJoCo), and a
chaotic or ill-conditioned computation grows those bits into printed digits, so nbval passes on
one machine and fails on the other.  ddmr.layout.perturb_starts(size) moves every integrator's
initial state by a relative size, far more than a last bit; the test run sets it in each
notebook's kernel with `--perturb 1e-12` (conftest.py installs an IPython start-up file that calls
it), and a notebook whose printed text stays the same under it prints only what is stable.  This
file checks that the perturbation reaches every integrator, that nothing else turns it on (no
environment variable), and runs nbval under it on the notebooks whose numbers come from chaotic
runs (found by running every notebook so once: see SENSITIVE).
"""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import conftest
from ddmr import layout

ROOT = pathlib.Path(__file__).resolve().parent.parent
SIZE = 1e-12

#: The notebooks whose printed numbers come from a chaotic or ill-conditioned computation: a
#: perturbation sweep over every notebook (CONTRIBUTING.md, "Results on every machine") found
#: these to be the ones where it could change a printed digit.
SENSITIVE = ["extensions/07_contact_physics.ipynb"]


@pytest.fixture
def perturbed_starts():
    layout.perturb_starts(SIZE)
    yield
    layout.perturb_starts(0)


def test_perturbed_moves_every_component_and_is_off_by_default(perturbed_starts):
    moved = np.array(layout.perturbed((0.0, 2.0, -1.0)))
    assert np.allclose(moved - (0.0, 2.0, -1.0), [1e-12, -2.2e-12, 1.2e-12], rtol=1e-3, atol=0)
    columns = layout.perturbed([np.zeros(3), np.full(3, 5.0)])
    assert np.allclose(columns[1] - 5.0, -5.5e-12, rtol=1e-3, atol=0)
    layout.perturb_starts(0)
    assert layout.perturbed((0.0, 2.0, -1.0)) == (0.0, 2.0, -1.0)


@pytest.mark.parametrize("value", ["big", 1e-3, -1e-12, float("nan"), True])
def test_a_bad_size_is_named(value):
    with pytest.raises(ValueError, match="size must be"):
        layout.perturb_starts(value)


def _runs():
    from ddmr.batch import simulate_batch
    from ddmr.simulation import simulate, simulate_sampled

    return {"simulate": lambda: simulate(t_final=0.5).x[-1],
            "simulate_sampled": lambda: simulate_sampled(t_final=0.5).x[-1],
            "simulate_batch": lambda: float(simulate_batch(t_final=0.5).final["x"][0])}


@pytest.mark.parametrize("name", list(_runs()))
def test_the_perturbation_reaches_every_integrator(name):
    plain = _runs()[name]()
    layout.perturb_starts(SIZE)
    try:
        moved = _runs()[name]()
    finally:
        layout.perturb_starts(0)
    assert plain != moved and abs(plain - moved) < 1e-9, (plain, moved)


def test_the_perturbation_reaches_mujoco():
    cm = pytest.importorskip("ddmr.contact_model")
    from ddmr import TABLE_I

    def start():
        return np.array(list(cm.Robot(TABLE_I).state().values()))

    plain = start()
    layout.perturb_starts(SIZE)
    try:
        moved = start()
    finally:
        layout.perturb_starts(0)
    assert np.any(plain != moved) and np.max(np.abs(plain - moved)) < 1e-9


def test_a_leftover_environment_variable_changes_nothing():
    # before: DDMR_PERTURB_INITIAL_STATE, the old switch of the sweep, left set in a shell moved
    # every run's start and changed published key numbers at 6 figures, while the run's recorded
    # start still said (0, 0, 0)
    code = "from ddmr import simulate; print(repr(float(simulate(t_final=0.5).x[-1])))"
    env = dict(os.environ, DDMR_PERTURB_INITIAL_STATE="1e-9")
    leftover = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                              check=True, cwd=ROOT).stdout.strip()
    assert float(leftover) == _runs()["simulate"]()


@pytest.mark.slow   # two kernels
def test_the_start_up_file_of_the_test_run_perturbs_a_kernel_and_only_it(tmp_path, monkeypatch):
    import nbformat
    from nbclient import NotebookClient

    def probe():
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
            "from ddmr import layout\nprint(layout.perturbed((0.0,)) != (0.0,))")])
        NotebookClient(nb, timeout=300, kernel_name="python3").execute()
        return nb.cells[0].outputs[0]["text"].strip()

    monkeypatch.setenv("IPYTHONDIR", str(conftest.perturbing_ipython_dir(tmp_path, SIZE)))
    assert probe() == "True"
    monkeypatch.setenv("IPYTHONDIR", str(tmp_path / "plain"))
    assert probe() == "False"


@pytest.mark.slow
@pytest.mark.parametrize("notebook", SENSITIVE)
def test_printed_text_survives_a_perturbed_start(notebook, tmp_path):
    env = dict(os.environ, DDMR_FIGURES_DIR=str(tmp_path))
    result = subprocess.run([sys.executable, "-m", "pytest", "--nbval", "-q", "-p", "no:xdist",
                             "-p", "no:cacheprovider", "--perturb", str(SIZE), notebook], cwd=ROOT,
                            env=env, capture_output=True, text=True)
    assert result.returncode == 0, (
        f"{notebook} prints other text when every initial state moves by {SIZE}; print it at the "
        f"precision it holds to, or as a statistic over perturbed runs:\n{result.stdout[-6000:]}")
