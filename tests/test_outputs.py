"""The comparison of what a test run writes with figures/ (tools/outputs.py, used by the root
conftest.py): a last-bit change of the data passes, a moved curve, a changed label or a changed
number fails, and the files that `make test` writes never land in the tree."""
import importlib.util
import json
import os
import pathlib
import subprocess
import sys

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ddmr import plotting  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("outputs", ROOT / "tools" / "outputs.py")
outputs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(outputs)


def draw(folder, shift=0.0, noise=0.0, label="robot", name="figure"):
    """A figure like the paper's: a reference and a robot curve, a quoted marker, a legend."""
    t = np.linspace(0.0, 10.0, 2001)
    y = np.exp(-t) * np.sin(3 * t)
    y = y * (1 + noise * np.cos(7 * t)) + shift * np.ptp(y)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(t, np.exp(-t), "--", label="reference")
    ax.plot(t, y, label=label)
    ax.plot([1.8], [0.1], "x", label="quoted")
    ax.set_xlabel("$t$ (s)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    plotting.save_figure(fig, name, directory=folder)
    plt.close(fig)
    return folder


@pytest.fixture(scope="module")
def published(tmp_path_factory):
    return draw(tmp_path_factory.mktemp("published"))


@pytest.mark.slow
def test_last_bit_changes_pass(published, tmp_path):
    assert outputs.differences(draw(tmp_path, noise=1e-12), published) == []


@pytest.mark.parametrize("change", [{"shift": 0.01}, {"label": "robat"}],
                         ids=["curve moved by 1 % of its range", "one letter of a label"])
@pytest.mark.slow
def test_a_visible_change_fails_in_both_formats(published, tmp_path, change):
    found = outputs.differences(draw(tmp_path, **change), published)
    assert [line.split(":")[0] for line in found] == ["figures/figure.png", "figures/figure.svg"]


def test_text_must_match_exactly_and_a_new_file_is_named(published, tmp_path):
    (tmp_path / "key_numbers.json").write_text(json.dumps({"settle_time": 1.616}))
    (published / "key_numbers.json").write_text(json.dumps({"settle_time": 1.617}))
    (tmp_path / "new.md").write_text("| a |\n")
    found = outputs.differences(tmp_path, published)
    assert found == ["figures/key_numbers.json: its text differs, first at line 1",
                     "figures/new.md: it is not in figures/ (run `make reproduce` and commit what "
                     "it writes)"]


@pytest.mark.slow
def test_the_thresholds_sit_between_noise_and_a_change(published, tmp_path):
    """The counts behind PIXEL_LIMIT: the changed letter moves far more pixels than the limit."""
    draw(tmp_path, label="robat")
    a, b = (outputs._frames(folder / "figure.png")[0] for folder in (tmp_path, published))
    changed = int(np.count_nonzero(np.max(np.abs(a - b), axis=-1) > outputs.PIXEL_LEVEL))
    assert changed > 4 * outputs.PIXEL_LIMIT, changed


def test_figures_dir_follows_the_variable_then_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.setenv(plotting.OUTPUT_VARIABLE, "~/elsewhere")
    assert plotting.figures_dir() == pathlib.Path("~/elsewhere").expanduser().resolve()
    monkeypatch.setenv(plotting.OUTPUT_VARIABLE, "relative")
    assert plotting.figures_dir(cwd=tmp_path) == tmp_path / "relative"
    monkeypatch.setenv(plotting.OUTPUT_VARIABLE, "  ")
    assert plotting.figures_dir(cwd=tmp_path) == tmp_path / "figures"
    monkeypatch.delenv(plotting.OUTPUT_VARIABLE)
    assert plotting.figures_dir(cwd=tmp_path) == tmp_path / "figures"   # next to a copied notebook
    # the library looks for no checkout: its runner says where its figures/ is
    assert plotting.figures_dir(cwd=ROOT / "reproduce") == ROOT / "reproduce" / "figures"


@pytest.mark.slow
def test_a_notebook_copied_out_of_the_checkout_writes_next_to_itself(tmp_path):
    """The issue's case: a copy of reproduce/01 with another t_final, run with nbconvert, must not
    overwrite the checkout's figures (the editable install used to send it there)."""
    import nbformat

    nb = nbformat.read(ROOT / "reproduce" / "01_main_scenario.ipynb", as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    nb.cells = [code[0], nbformat.v4.new_code_cell(
        "from ddmr import figures\nfrom ddmr.files import write_text\n"
        "from ddmr.plotting import figures_dir, save_figure\nfrom ddmr.simulation import simulate\n"
        "save_figure(figures.MAIN_FIGURES['fig3_path'](simulate(t_final=3)), 'fig3_path')\n"
        "write_text(figures_dir() / 'key_numbers.json', '{}')")]
    copy = tmp_path / "copy.ipynb"
    nbformat.write(nb, copy)
    before = {p: p.stat().st_mtime_ns for p in (ROOT / "figures").iterdir()}
    env = {k: v for k, v in os.environ.items() if k != plotting.OUTPUT_VARIABLE}
    subprocess.run([sys.executable, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute",
                    "--output", "ran.ipynb", str(copy)], cwd=tmp_path, env=env, check=True,
                   capture_output=True)
    assert {p.name for p in (tmp_path / "figures").iterdir()} == {
        "fig3_path.svg", "fig3_path.png", "key_numbers.json"}
    assert {p: p.stat().st_mtime_ns for p in (ROOT / "figures").iterdir()} == before
