"""Every step of a derivation notebook can be lifted, and its exercise version asks for work.

Per notebook, one test (so that the steps run once): every step, its answer cell and then its
checks cell, runs with only the import cell and the steps its first line names, in a fresh
namespace; and every step with a solution region, as `make exercises` writes it (nbgrader's
stub in place of the region), fails there, while with the region simply deleted it fails too.
Layout: tools/cells.py (the parser refuses a notebook off the layout, naming the cell; tested
below); the exercise tool itself is tested in tests/test_exercises.py."""
import contextlib
import importlib.util
import io
import pathlib
import sys

import nbformat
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
    monkeypatch.setenv("DDMR_FIGURES_DIR", str(tmp_path))


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_steps_lift_and_exercises_need_their_solutions(path):
    notebook = cells.parse(path)  # raises StructureError naming the cell on a bad layout
    assert notebook.steps, f"{path.name} has no step cells"
    runner = cells.StepRunner(notebook)
    failures = []
    # each step's cell ends by rebinding the import cell's helpers to objects that fail when
    # used: its checks cell, which imports the helpers it uses itself, must not notice (what the
    # step defines is kept from this run for the steps after it, without the rebinding: each
    # step runs once)
    rebound = cells.tripwires(runner.helpers())
    for step in notebook.steps:
        outcome = runner.run(step, then=rebound)
        if not outcome.ok:
            failures.append(f"step {step.name!r} (cell {step.index}, {outcome.stage}) failed with only "
                            f"{list(runner.prerequisites(step)) or 'the import cell'}:\n{outcome.text}")
    assert not failures, "\n\n".join(failures)

    # The exercise version: each stripped step stops at nbgrader's stub, and needs its solution.
    source = nbformat.read(path, as_version=4)
    student = exercises.student_version(source)
    by_index = {step.index: step for step in notebook.steps}
    stripped = exercises.stripped_cells(source, student)
    assert sorted(stripped) == sorted(s.index for s in notebook.steps if s.has_solution)
    for index in stripped:
        step, exercise = by_index[index], student.cells[index].source
        assert exercises.STUB in exercise and cells.BEGIN not in exercise
        assert student.cells[step.checks_index].source == step.checks, f"{step.name}: its checks changed"
        outcome = runner.run(step, exercise)
        assert isinstance(outcome.error, NotImplementedError), (
            f"{path.name}, step {step.name!r}: the exercise did not stop at the stub:\n{outcome.text}")
        empty = runner.run(step, exercise.replace(exercises.STUB, "pass"))
        assert not empty.ok, f"{path.name}, step {step.name!r}: its checks pass without the solution"


def _cell(source, kind=None, name=None, tags=None):
    cell = nbformat.v4.new_code_cell(source)
    if kind:
        cell.metadata["tags"] = tags if tags is not None else (["checks"] if kind == "checks" else ["step"])
        cell.metadata["nbgrader"] = cells.nbgrader_metadata(kind, name)
    return cell


def _notebook(tmp_path, *code_cells, markdown_at=()):
    nb = nbformat.v4.new_notebook()
    nb.cells = [_cell(c) if isinstance(c, str) else c for c in code_cells]
    for position in markdown_at:
        nb.cells.insert(position, nbformat.v4.new_markdown_cell("text"))
    path = tmp_path / f"nb{len(list(tmp_path.iterdir()))}.ipynb"
    nbformat.write(nb, path)
    return path


SOLVED = "# step: b | needs: a\n### BEGIN SOLUTION\ny = x + 1\n### END SOLUTION"
CHECKS = '# checks: b\nassert y == 2, "y: should be x + 1"'
LOCKED_A = '# step: a\nx = 1'
LOCKED_CHECKS = '# checks: a\nassert x == 1, "x: should be 1"'


def test_the_layout_parses(tmp_path):
    ok = _notebook(tmp_path, "import math", _cell(LOCKED_A, "locked", "a"),
                   _cell(LOCKED_CHECKS, "locked_checks", "a"),
                   _cell(SOLVED, "answer", "b"), _cell(CHECKS, "checks", "b"),
                   _cell("# step: c | needs: a, b\nz = x + y", "locked", "c"))
    notebook = cells.parse(ok)
    assert [s.name for s in notebook.steps] == ["a", "b", "c"]
    a, b, c = notebook.steps
    assert a.checks == LOCKED_CHECKS and a.checks_index == a.index + 1 and not a.has_solution
    assert b.has_solution and b.checks == CHECKS and b.checks_index == b.index + 1
    assert c.checks is None and c.checks_index is None  # a locked step that checks nothing
    runner = cells.StepRunner(notebook)
    assert runner.run(a).ok and runner.run(b).ok and runner.run(c).ok
    wrong = runner.run(b, SOLVED.replace("x + 1", "x + 2"))
    assert isinstance(wrong.error, AssertionError) and wrong.stage == "checks"
    wrong = runner.run(a, LOCKED_A.replace("x = 1", "x = 3"))  # a locked step's checks run too
    assert isinstance(wrong.error, AssertionError) and wrong.stage == "checks"


def test_layout_errors_name_the_cell(tmp_path):
    """The parser refuses what a course author could not lift or nbgrader could not grade."""
    locked_a = _cell(LOCKED_A, "locked", "a")
    checks_a = _cell(LOCKED_CHECKS, "locked_checks", "a")
    answer_b, checks_b = _cell(SOLVED, "answer", "b"), _cell(CHECKS, "checks", "b")
    bad = {
        "more than imports": ("import math\nx = 1", locked_a),
        "not Python": ("import math", _cell("# step: a\nx = = 1", "locked", "a")),
        "carry the tag": ("import math", _cell("# step: a\npass", "locked", "a", tags=[])),
        "first line must be": ("import math", _cell("x = 1", "locked", "x")),
        "not earlier steps": ("import math", _cell("# step: a | needs: b\npass", "locked", "a"),
                              _cell("# step: b\npass", "locked", "b")),
        "used twice": ("import math", locked_a, _cell("# step: a\nx = 2", "locked", "a")),
        "without": ("import math", _cell("# step: a\n### BEGIN SOLUTION\nx = 1", "answer", "a")),
        "must be its checks cell": ("import math", locked_a, answer_b, _cell("# step: c\npass", "locked", "c")),
        "must be '# checks: b'": ("import math", locked_a, answer_b,
                                  _cell('# checks: c\nassert y, "y"', "checks", "b")),
        "must be '# checks: a'": ("import math", locked_a, _cell(CHECKS, "locked_checks", "a")),
        "belong in its checks cell": ("import math", locked_a,
                                      _cell(SOLVED + '\nassert y, "y"', "answer", "b"), checks_b),
        "belong in its checks cell ": ("import math", _cell(LOCKED_A + '\nassert x, "x"', "locked", "a")),
        "asserts nothing": ("import math", locked_a, answer_b, _cell("# checks: b\ny", "checks", "b")),
        "asserts nothing ": ("import math", locked_a, _cell("# checks: a\nx", "locked_checks", "a")),
        "has no message": ("import math", locked_a, _cell("# checks: a\nassert x == 1", "locked_checks", "a")),
        "directly follow": ("import math", locked_a, checks_a,
                            _cell(LOCKED_CHECKS, "locked_checks", "a")),
        "directly follow ": ("import math", checks_a, locked_a),
        "nbgrader metadata": ("import math", _cell("# step: a\nx = 1", "answer", "a")),
        "locked checks cell must be": ("import math", locked_a, _cell(LOCKED_CHECKS, "checks", "a")),
        "whole number of points": ("import math", locked_a, answer_b, _cell(CHECKS, "locked_checks", "b")),
        "no checks cell after it": ("import math", locked_a, answer_b),
    }
    for message, code_cells in bad.items():
        with pytest.raises(cells.StructureError, match=message.strip()):
            cells.parse(_notebook(tmp_path, *code_cells))
    with pytest.raises(cells.StructureError, match="must be its checks cell"):  # Markdown between the two
        cells.parse(_notebook(tmp_path, "import math", locked_a, answer_b, checks_b, markdown_at=(3,)))
    with pytest.raises(cells.StructureError, match="directly follow"):
        cells.parse(_notebook(tmp_path, "import math", locked_a, checks_a, markdown_at=(2,)))


def test_a_step_that_needs_an_unnamed_step_fails(tmp_path):
    path = _notebook(tmp_path, "import math", _cell(LOCKED_A, "locked", "a"),
                     _cell("# step: b\npass", "locked", "b"),
                     _cell('# checks: b\nassert x == 1, "x"', "locked_checks", "b"))
    notebook = cells.parse(path)
    runner = cells.StepRunner(notebook)
    assert runner.run(notebook.step("a")).ok
    outcome = runner.run(notebook.step("b"))
    assert isinstance(outcome.error, NameError)


def test_names_from_a_checks_cell_do_not_reach_later_steps(tmp_path):
    """A later step gets what answer cells define; a helper a checks cell defines stays there."""
    path = _notebook(tmp_path, "import math", _cell(LOCKED_A, "locked", "a"),
                     _cell(SOLVED, "answer", "b"),
                     _cell(CHECKS + "\nhelper = 3", "checks", "b"),
                     _cell("# step: c | needs: a, b\nh = helper", "locked", "c"))
    notebook = cells.parse(path)
    outcome = cells.StepRunner(notebook).run(notebook.step("c"))
    assert isinstance(outcome.error, NameError) and "helper" in str(outcome.error)


def test_a_checks_cell_imports_the_helpers_it_uses(tmp_path):
    """A helper of the import cell (a module, a function) used by a checks cell without its own
    import is refused, naming the line to add; the symbols and data it may take as they are."""
    imports = "import math\nfrom fractions import Fraction\nfrom math import pi"
    uses = '# checks: b\nassert math.isclose(y, 2) and Fraction(1) < pi, "y: should be x + 1"'
    path = _notebook(tmp_path, imports, _cell(LOCKED_A, "locked", "a"), _cell(SOLVED, "answer", "b"),
                     _cell(uses, "checks", "b"))
    runner = cells.StepRunner(cells.parse(path))
    with pytest.raises(cells.StructureError,
                       match=r"use Fraction, math .*'import math\\nfrom fractions import Fraction'"):
        runner.run(runner.notebook.step("b"))
    imported = uses.replace("# checks: b\n", "# checks: b\nimport math\nfrom fractions import Fraction\n")
    path = _notebook(tmp_path, imports, _cell(LOCKED_A, "locked", "a"), _cell(SOLVED, "answer", "b"),
                     _cell(imported, "checks", "b"))
    notebook = cells.parse(path)
    runner = cells.StepRunner(notebook)
    assert runner.run(notebook.step("b")).ok  # pi, a number, needs no import
    rebinding = SOLVED.replace("### END SOLUTION", "### END SOLUTION\n" + cells.tripwires(["math", "Fraction"]))
    assert runner.run(notebook.step("b"), rebinding).ok  # the checks' own imports win
    late = imported.replace("import math\n", "") + "\nimport math"  # an import after its use
    path = _notebook(tmp_path, imports, _cell(LOCKED_A, "locked", "a"), _cell(SOLVED, "answer", "b"),
                     _cell(late, "checks", "b"))
    with pytest.raises(cells.StructureError, match="use math "):
        cells.StepRunner(cells.parse(path)).run(cells.parse(path).step("b"))


@pytest.mark.slow
def test_the_index_of_steps_is_current():
    assert cells.INDEX.read_text() == cells.index(), (
        "derivations/steps.md is out of date: run python -m tools.cells index")
    rows = {row["qualified"]: row for row in cells.index_rows()}
    assert rows["01:contact_points"]["graded"] and not rows["01:printed_1"]["graded"]
    assert "E4" in rows["01:printed_1"]["paper"] and "(10)" in rows["02:printed_10"]["paper"]


def test_a_step_name_in_two_notebooks_must_be_qualified():
    with pytest.raises(SystemExit, match=r"01:positions, 03:positions"):
        cells.find("positions")
    assert cells.find("03:positions")[0].path.name.startswith("03")
    assert cells.find("derivations/01_kinematics_and_constraints.ipynb", "positions")[0].path.name.startswith("01")
    with pytest.raises(SystemExit, match="no step 'nowhere'"):
        cells.find("03:nowhere")


def test_a_lifted_step_carries_its_explanation_with_absolute_links(tmp_path):
    url = "https://example.org/ddmr"   # the address a course author passes with --url
    lifted = cells.lift(*cells.find("01:wheel_rows"), url)
    text = "\n".join(c.source for c in lifted.cells if c.cell_type == "markdown")
    assert "](../" not in text and f"]({url}/blob/main/paper_errata.md#e7)" in text
    assert f"({url}/raw/main/figures/robot_schematic.svg)" in text  # an image, by its raw address
    assert "The $5 \\times 2$ map and $\\Lambda S = 0$" in text and "2. Positions of $A$, $C$" in text  # own text
    path = tmp_path / "lifted.ipynb"
    nbformat.write(lifted, path)
    notebook = cells.parse(path)  # the layout holds
    source = cells.parse(ROOT / "derivations" / "01_kinematics_and_constraints.ipynb")
    wanted = {"wheel_rows", *source.step("wheel_rows").needs}
    assert [s.name for s in notebook.steps] == [s.name for s in source.steps if s.name in wanted]


@pytest.mark.slow
def test_a_lifted_step_runs(tmp_path):
    """`python -m tools.cells lift` writes a notebook that runs top to bottom in a fresh kernel.
    (The lift runs in this process, its main() given the command line's arguments: the fresh
    kernel is the test, a fresh interpreter for the lift would add 1.8 s of imports; the command
    line itself runs in test_course's test_the_command_lines_print_no_traceback.)"""
    from nbclient import NotebookClient

    out = tmp_path / "reduction.ipynb"
    with contextlib.redirect_stdout(io.StringIO()):
        assert cells.main(["lift", "03:reduction", "--out", str(out), "--url", "https://example.org/ddmr"]) == 0
    nb = nbformat.read(out, as_version=4)
    assert sum(c.cell_type == "code" for c in nb.cells) == 1 + 2 * 4 + 1  # imports, 4 steps with checks, notation
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    assert not [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]


def _checkout(tmp_path, remote):
    """A folder like a checkout: a CITATION.cff without repository-code, a git remote origin."""
    import subprocess

    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "CITATION.cff").write_text('cff-version: 1.2.0\ntitle: "ddmr"\n')
    subprocess.run(["git", "-C", str(tmp_path), "remote", "add", "origin", remote], check=True)
    return tmp_path


def test_a_lifted_notebook_carries_no_credentials(tmp_path, monkeypatch):
    """A remote (or a --url) with a user and a token gives links without them."""
    checkout = _checkout(tmp_path / "checkout", "https://someone:SECRET-TOKEN@example.org/team/ddmr.git")
    monkeypatch.setattr(cells, "ROOT", checkout)
    assert cells.repository_url() == "https://example.org/team/ddmr"
    out = tmp_path / "lifted.ipynb"
    assert cells.main(["lift", "01:wheel_rows", "--out", str(out)]) == 0
    text = out.read_text()
    assert "SECRET-TOKEN" not in text and "someone" not in text
    assert "](https://example.org/team/ddmr/blob/main/paper_errata.md#e7)" in text
    assert cells.main(["lift", "01:wheel_rows", "--out", str(out), "--url",
                       "https://someone:SECRET-TOKEN@example.org:8443/team/ddmr/"]) == 0
    text = out.read_text()
    assert "SECRET-TOKEN" not in text and "someone" not in text
    assert "](https://example.org:8443/team/ddmr/blob/main/paper_errata.md#e7)" in text


def test_public_addresses():
    cases = {
        "https://someone:TOKEN@example.org/team/ddmr.git": "https://example.org/team/ddmr",
        "https://TOKEN@Example.org/team/ddmr/": "https://example.org/team/ddmr",
        "git@example.org:team/ddmr.git": "https://example.org/team/ddmr",
        "ssh://git@example.org:2222/team/ddmr.git": "https://example.org/team/ddmr",
        "http://example.org:8080/team/ddmr?x=1#y": "http://example.org:8080/team/ddmr",
    }
    for given, public in cases.items():
        assert cells.public_address(given) == public, given
    for bad in ("", "/a/local/folder", "file:///a/folder", "https://", "https://example.org:99999/x"):
        with pytest.raises(ValueError, match="not a public address"):
            cells.public_address(bad)
