"""`make exercises` (tools/exercises.py) writes student versions of the derivation notebooks:
nbgrader's stub in place of each solution region, the checks cells kept, nothing else changed.
(That each stripped step then fails, and needs its solution, is checked per notebook in
tests/test_steps.py, which runs the steps once for both purposes.)"""
import importlib.util
import pathlib
import shutil
import sys

import nbformat
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("exercises", ROOT / "tools" / "exercises.py")
exercises = sys.modules.setdefault("exercises", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(exercises)

NOTEBOOKS = sorted((ROOT / "derivations").glob("*.ipynb"))
BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("exercises")
    before = {p: p.read_bytes() for p in NOTEBOOKS}
    paths = exercises.write(NOTEBOOKS, out)
    assert {p: p.read_bytes() for p in NOTEBOOKS} == before, "the tool changed a source notebook"
    return dict(zip(NOTEBOOKS, paths))


@pytest.mark.slow
def test_one_exercise_per_derivation_notebook(written):
    assert [p.name for p in written.values()] == [p.name for p in NOTEBOOKS]
    assert sum(len(exercises.stripped_cells(nbformat.read(src, 4), nbformat.read(dst, 4)))
               for src, dst in written.items()) >= 40  # the derivations are mostly exercises


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_solutions_replaced_checks_kept(written, path):
    source, student = nbformat.read(path, 4), nbformat.read(written[path], 4)
    nbformat.validate(student)
    assert len(source.cells) == len(student.cells)
    for full, exercise in zip(source.cells, student.cells):
        if BEGIN not in full.source:
            assert exercise.source == full.source  # a cell without a solution (a checks cell) is untouched
            continue
        assert BEGIN not in exercise.source and END not in exercise.source
        assert exercise.source.count(exercises.STUB) == full.source.count(BEGIN)
        before, rest = full.source.split(BEGIN, 1)
        solution, after = rest.split(END, 1)
        assert all(line in exercise.source for line in (before + after).splitlines()), (
            "the lines outside the solution region must stay")
        assert "assert" not in solution, "a check inside a solution region would be stripped with it"
    assert all(cell.get("outputs", []) == [] for cell in student.cells if cell.cell_type == "code")


def test_a_missing_notebook_is_named(tmp_path):
    with pytest.raises(SystemExit, match="no such notebook: nowhere.ipynb"):
        exercises.main(["--out", str(tmp_path), "nowhere.ipynb"])


def test_an_out_that_would_overwrite_an_input_is_refused(tmp_path):
    """--out DIR with DIR/nb.ipynb among the inputs would replace the solutions by stubs."""
    source = tmp_path / NOTEBOOKS[5].name
    shutil.copy(NOTEBOOKS[5], source)
    before = source.read_bytes()
    with pytest.raises(SystemExit, match="is one of the notebooks it reads"):
        exercises.main(["--out", str(tmp_path), str(source)])
    assert source.read_bytes() == before
    with pytest.raises(SystemExit, match="is one of the notebooks it reads"):  # the default inputs
        exercises.main(["--out", str(ROOT / "derivations")])


@pytest.mark.slow
def test_only_its_own_unchanged_exercises_are_rewritten(tmp_path):
    """A file the tool did not write, or one a student changed since, is kept and named."""
    path, out = NOTEBOOKS[5], tmp_path / "exercises"
    exercises.main(["--out", str(out), str(path)])
    target = out / path.name
    exercises.main(["--out", str(out), str(path)])  # its own, unchanged: written again
    nb = nbformat.read(target, 4)
    nb.cells[-1].source += "\n# the student's work"
    nbformat.write(nb, target)
    changed = target.read_bytes()
    with pytest.raises(SystemExit, match="was changed since"):
        exercises.main(["--out", str(out), str(path)])
    assert target.read_bytes() == changed
    target.write_text("my notes")
    with pytest.raises(SystemExit, match="was not written by"):
        exercises.main(["--out", str(out), str(path)])
    assert target.read_text() == "my notes"
