"""Every step of a derivation notebook can be lifted, and its exercise version asks for work.

Per notebook, one test (so that the steps run once): every step runs with only the import cell
and the steps its first line names, in a fresh namespace; and every step with a solution region,
as `make exercises` writes it (nbgrader's stub in place of the region), fails there, while with
the region simply deleted its checks fail.  Layout: tools/cells.py; the exercise tool itself is
tested in tests/test_exercises.py.  (issue 16)"""
import importlib.util
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("cells", ROOT / "tools" / "cells.py")
cells = sys.modules.setdefault("cells", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(cells)
_spec = importlib.util.spec_from_file_location("exercises", ROOT / "tools" / "exercises.py")
exercises = sys.modules.setdefault("exercises", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(exercises)

NOTEBOOKS = sorted((ROOT / "derivations").glob("*.ipynb"))


@pytest.fixture(autouse=True)
def figures_elsewhere(tmp_path, monkeypatch):
    """Steps that save a figure write it to a temporary folder, not to figures/."""
    import matplotlib

    matplotlib.use("Agg")
    import ddmr.plotting

    monkeypatch.setattr(ddmr.plotting, "FIGURES_DIR", tmp_path)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_steps_lift_and_exercises_need_their_solutions(path):
    notebook = cells.parse(path)  # raises StructureError naming the cell on a bad layout
    assert notebook.steps, f"{path.name} has no step cells"
    runner = cells.StepRunner(notebook)
    failures = []
    for step in notebook.steps:
        outcome = runner.run(step)
        if not outcome.ok:
            failures.append(f"step {step.name!r} (cell {step.index}) failed with only "
                            f"{list(runner.prerequisites(step)) or 'the import cell'}:\n{outcome.text}")
    assert not failures, "\n\n".join(failures)

    # The exercise version: each stripped step stops at nbgrader's stub, and needs its solution.
    import nbformat

    source = nbformat.read(path, as_version=4)
    student = exercises.student_version(source)
    by_index = {step.index: step for step in notebook.steps}
    stripped = exercises.stripped_cells(source, student)
    assert sorted(stripped) == sorted(s.index for s in notebook.steps if s.has_solution)
    for index in stripped:
        step, exercise = by_index[index], student.cells[index].source
        assert exercises.STUB in exercise and cells.BEGIN not in exercise
        outcome = runner.run(step, exercise)
        assert isinstance(outcome.error, NotImplementedError), (
            f"{path.name}, step {step.name!r}: the exercise did not stop at the stub:\n{outcome.text}")
        empty = runner.run(step, exercise.replace(exercises.STUB, "pass"))
        assert not empty.ok, f"{path.name}, step {step.name!r}: its checks pass without the solution"


def test_layout_errors_name_the_cell(tmp_path):
    """The parser refuses what a course author could not lift, and says which cell."""
    import nbformat

    def notebook(*sources, tags=("step",)):
        nb = nbformat.v4.new_notebook()
        nb.cells = [nbformat.v4.new_code_cell(s) for s in sources]
        for cell in nb.cells[1:]:
            cell.metadata["tags"] = list(tags)
        path = tmp_path / f"nb{len(list(tmp_path.iterdir()))}.ipynb"
        nbformat.write(nb, path)
        return path

    ok = notebook("import math", "# step: a\nx = 1", "# step: b | needs: a\nassert x == 1")
    assert [s.name for s in cells.parse(ok).steps] == ["a", "b"]
    bad = {
        "more than imports": notebook("import math\nx = 1", "# step: a\npass"),
        "carry the tag": notebook("import math", "# step: a\npass", tags=()),
        "first line must be": notebook("import math", "x = 1"),
        "not earlier steps": notebook("import math", "# step: a | needs: b\npass", "# step: b\npass"),
        "used twice": notebook("import math", "# step: a\npass", "# step: a\npass"),
        "without": notebook("import math", "# step: a\n### BEGIN SOLUTION\nx = 1"),
    }
    for message, path in bad.items():
        with pytest.raises(cells.StructureError, match=message):
            cells.parse(path)


def test_a_step_that_needs_an_unnamed_step_fails(tmp_path):
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(s) for s in
                ("import math", "# step: a\nx = 1", "# step: b\nassert x == 1")]
    for cell in nb.cells[1:]:
        cell.metadata["tags"] = ["step"]
    path = tmp_path / "nb.ipynb"
    nbformat.write(nb, path)
    notebook = cells.parse(path)
    runner = cells.StepRunner(notebook)
    assert runner.run(notebook.step("a")).ok
    outcome = runner.run(notebook.step("b"))
    assert isinstance(outcome.error, NameError)
