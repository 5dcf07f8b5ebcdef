"""The comparison of what a test run writes with figures/ (tools/outputs.py, used by the root
conftest.py): a last-bit change of the data passes, a moved curve, a changed label or a changed
number fails, and the files that `make test` writes never land in the tree."""
import importlib.util
import json
import os
import pathlib
import shutil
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


# --- what each notebook must write, and a folder that is not there ---------------------------------

def _outputs(*args):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "outputs.py"), *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=60)


@pytest.mark.parametrize("case", ["missing", "a file", "figures missing", "figures a file"])
def test_the_command_refuses_a_folder_that_is_not_there(tmp_path, case):
    written, figures = tmp_path / "written", tmp_path / "figures"
    written.mkdir()
    (written / "key_numbers.json").write_text("{}")
    figures.mkdir()
    bad = written if case in ("missing", "a file") else figures
    shutil.rmtree(bad)
    if case.endswith("a file"):
        bad.write_text("{}")
    result = _outputs(written, figures)
    assert result.returncode == 2 and result.stdout == "", result
    kind = "no such folder" if "missing" in case else "not a folder"
    assert result.stderr.startswith(f"outputs: {bad}: {kind}") and result.stderr.count("\n") == 1


def test_the_command_on_an_empty_folder_says_nothing_was_written(tmp_path):
    result = _outputs(tmp_path)
    assert result.returncode == 1 and "every written file stands" not in result.stdout
    assert result.stderr == f"outputs: {tmp_path}: no file was written there, so nothing stands for figures/\n"


@pytest.mark.parametrize("args", [[], ["a", "b", "c"], ["-x", "a"], ["a", "--notebook"]])
def test_the_command_refuses_odd_arguments(args):
    result = _outputs(*args)
    assert result.returncode == 2 and "Traceback" not in result.stderr and "Usage:" in result.stderr


def test_the_command_refuses_before_it_imports_numpy(tmp_path):
    # numpy is 0.16 s of the command's 0.2 s of CPU: it is imported where files are compared
    result = subprocess.run([sys.executable, "-X", "importtime", str(ROOT / "tools" / "outputs.py"),
                             str(tmp_path / "missing")], capture_output=True, text=True, cwd=ROOT,
                            timeout=60)
    imported = {line.split("|")[-1].strip() for line in result.stderr.splitlines()
                if line.startswith("import time:")}
    assert result.returncode == 2 and f"outputs: {tmp_path / 'missing'}: no such folder" in result.stderr
    assert "numpy" not in imported


def test_a_notebook_that_wrote_nothing_or_something_else_is_named(tmp_path):
    expected = outputs.expected_files("derivations/01_kinematics_and_constraints.ipynb")
    assert expected == ("robot_schematic.png", "robot_schematic.svg")
    assert outputs.differences(tmp_path, ROOT / "figures", expected) == [
        "figures/robot_schematic.png: not written (tools/outputs.py's WRITTEN expects it)",
        "figures/robot_schematic.svg: not written (tools/outputs.py's WRITTEN expects it)"]
    for name in expected:
        shutil.copy(ROOT / "figures" / name, tmp_path)
    assert outputs.differences(tmp_path, ROOT / "figures", expected) == []
    shutil.copy(ROOT / "figures" / "key_numbers.json", tmp_path)
    (tmp_path / ".robot_schematic.svg.k2j3.tmp.svg").write_text("<svg")   # a killed write's
    assert outputs.differences(tmp_path, ROOT / "figures", expected) == [
        "figures/.robot_schematic.svg.k2j3.tmp.svg: a temporary file left by a write that was killed",
        "figures/key_numbers.json: written, but not one of the files tools/outputs.py's WRITTEN "
        "declares for it"]
    # a notebook of the tree that WRITTEN does not name writes nothing; elsewhere, no demand
    assert outputs.expected_files("derivations/05_error_dynamics.ipynb") == ()
    assert outputs.expected_files("exercises/01_kinematics_and_constraints.ipynb") is None


def test_each_file_of_figures_is_written_by_one_notebook():
    declared = [name for names in outputs.WRITTEN.values() for name in names]
    assert len(declared) == len(set(declared)), "a file declared for two notebooks"
    in_figures = sorted(p.name for p in (ROOT / "figures").iterdir() if not p.name.startswith("."))
    assert sorted(declared) == in_figures, "figures/ and tools/outputs.py's WRITTEN disagree"
    assert all((ROOT / notebook).is_file() for notebook in outputs.WRITTEN)


def _tree(tmp_path, code):
    """A checkout of one notebook (at derivations/01's place, running `code`), the root
    conftest.py, tools/outputs.py and figures/'s robot schematic."""
    import nbformat
    shutil.copy(ROOT / "conftest.py", tmp_path)
    (tmp_path / "tools").mkdir()
    shutil.copy(ROOT / "tools" / "outputs.py", tmp_path / "tools")
    (tmp_path / "figures").mkdir()
    for name in ("robot_schematic.png", "robot_schematic.svg"):
        shutil.copy(ROOT / "figures" / name, tmp_path / "figures")
    (tmp_path / "pytest.ini").write_text("[pytest]\naddopts = -p no:cacheprovider\n")
    (tmp_path / "derivations").mkdir()
    notebook = tmp_path / "derivations" / "01_kinematics_and_constraints.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(code)]), notebook)
    env = {k: v for k, v in os.environ.items() if k != plotting.OUTPUT_VARIABLE}
    return subprocess.run([sys.executable, "-m", "pytest", "--nbval", "-p", "no:xdist", "-q",
                           str(notebook)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)


COPY = ("import os, shutil\nfor name in {names}:\n"
        "    shutil.copy('{figures}/' + name, os.environ['DDMR_FIGURES_DIR'])")


@pytest.mark.slow
@pytest.mark.parametrize("names, failing", [
    ((), ["robot_schematic.png: not written", "robot_schematic.svg: not written"]),
    (("robot_schematic.png", "robot_schematic.svg"), []),
    (("robot_schematic.svg",), ["robot_schematic.png: not written"]),
], ids=["nothing written", "both", "one missing"])
def test_the_written_files_item_fails_a_notebook_that_did_not_write_its_files(tmp_path, names, failing):
    result = _tree(tmp_path, COPY.format(names=names, figures=tmp_path / "figures"))
    assert (result.returncode == 0) == (not failing), result.stdout[-3000:]
    assert "written files" in result.stdout or not failing
    for line in failing:
        assert f"figures/{line}" in result.stdout, result.stdout[-3000:]


@pytest.mark.parametrize("name, written, published", [
    ("figure.png", b"\x89PNG broken", None), ("figure.png", None, b"not a png"),
    ("figure.svg", b"\xff\xfe\x00<svg", None), ("table.md", b"\xff\xfe\x00", None),
    ("robot_animation.gif", b"GIF89a", None)])
def test_a_file_that_cannot_be_read_is_a_named_difference(tmp_path, name, written, published):
    (tmp_path / "written").mkdir()
    (tmp_path / "figures").mkdir()
    good = b"| a |\n" if name.endswith(".md") else None
    for folder, content in (("written", written), ("figures", published)):
        if content is None:
            content = good or (ROOT / "figures" / ("robot_animation.gif" if name.endswith(".gif")
                                                   else f"robot_schematic{pathlib.Path(name).suffix}")).read_bytes()
        (tmp_path / folder / name).write_bytes(content)
    (line,) = outputs.differences(tmp_path / "written", tmp_path / "figures")
    which = "written" if published is None else "figures/'s"
    assert line.startswith(f"figures/{name}: the {which} file cannot be read as ."), line
