"""The nbgrader round trip of `make course` (tools/course.py), in a temporary folder: the course
written, `nbgrader generate_assignment`, then `nbgrader autograde` of a correct submission (full
marks), the released notebook unchanged (0), a wrong first step (it costs the steps built on it),
and a wrong last step with an answer copied from ddmr (0 for those two steps only), the scores
read from nbgrader's gradebook.  No extra flags, no activated environment.

tools/course.py runs in this process, its main() given the command line's arguments: nbgrader's
handling of the course is the test (its commands run as a student's instructor runs them), and a
fresh interpreter for the course would add about 3 s of imports; the command line itself runs
in tests/test_course.py (`make course`, and its refusals)."""
import contextlib
import io
import pathlib
import shutil
import sqlite3
import subprocess
import sys

import nbformat
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DERIVATIONS = ROOT / "derivations"


def _nbgrader(*args, cwd):
    done = subprocess.run([str(pathlib.Path(sys.executable).with_name("nbgrader")), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, f"nbgrader {' '.join(args)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done


def write_course(folder, notebook):
    """`tools/course.py --out folder notebook`, in this process (its coursework put back after)."""
    import matplotlib

    matplotlib.use("Agg")  # as tools/course.py's command line does (MPLBACKEND=Agg)
    if str(ROOT / "tools") not in sys.path:
        sys.path.insert(0, str(ROOT / "tools"))
    import course

    ours = "coursework" not in sys.modules  # else a test module's, which puts it back itself
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            assert not course.main(["--out", str(folder), str(notebook)])
    finally:
        if ours and "coursework" in sys.modules:
            sys.modules.pop("coursework").unwatch()


@pytest.mark.slow
def test_nbgrader_grades_the_course(tmp_path, monkeypatch):
    """generate_assignment and autograde with no extra flags; scores from nbgrader's gradebook."""
    name = "05_error_dynamics"
    monkeypatch.setenv("DDMR_FIGURES_DIR", str(tmp_path / "figures"))
    folder = tmp_path / "course"
    write_course(folder, DERIVATIONS / f"{name}.ipynb")
    # tools/course.py stamps the gradebook with nbgrader's migration head, which it reads from
    # alembic's ScriptDirectory: it must be the head `alembic heads` names, what nbgrader itself
    # would have stamped (nbgrader.api.get_alembic_version runs that command and takes its first
    # word).  alembic.command.heads is what the command runs (the `alembic` script calls
    # alembic.config.main, which dispatches `heads` to it): here, in this process, with nbgrader's
    # own alembic.ini, rather than a fresh interpreter that imports nbgrader again (2.7 s of CPU).
    from alembic import command
    from alembic.config import Config
    from nbgrader.dbutil import _temp_alembic_ini

    heads = io.StringIO()
    with _temp_alembic_ini(f"sqlite:///{folder / 'gradebook.db'}") as ini:
        command.heads(Config(ini, stdout=heads))
    head = heads.getvalue().split()[0]
    with contextlib.closing(sqlite3.connect(folder / "gradebook.db")) as db:
        assert db.execute("SELECT version_num FROM alembic_version").fetchall() == [(head,)]
    _nbgrader("generate_assignment", name, cwd=folder)
    released = nbformat.read(folder / "release" / name / f"{name}.ipynb", 4)
    source = nbformat.read(folder / "source" / name / f"{name}.ipynb", 4)
    answers = {c.metadata.nbgrader["grade_id"]: c.source for c in source.cells
               if c.metadata.get("nbgrader", {}).get("solution")}
    assert released.cells[1].cell_type == "markdown" and "assignment" in released.cells[1].source

    def submit(student, changes=()):
        nb = nbformat.from_dict(released)
        for cell in nb.cells:
            grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
            if cell.metadata.get("nbgrader", {}).get("solution"):
                cell.source = answers[grade_id]
                for step, old, new in changes:
                    if step == grade_id:
                        assert old in cell.source
                        cell.source = cell.source.replace(old, new)
        (folder / "submitted" / student / name).mkdir(parents=True)
        nbformat.write(nb, folder / "submitted" / student / name / f"{name}.ipynb")

    submit("correct")
    (folder / "submitted" / "unchanged" / name).mkdir(parents=True)
    shutil.copy(folder / "release" / name / f"{name}.ipynb", folder / "submitted" / "unchanged" / name)
    submit("wrong_first", [("error_pose", "q_e = Rot.T * pose_difference", "q_e = Rot * pose_difference")])
    submit("wrong_and_copied", [("error_dynamics_C", 'robot_rates["C"]', 'robot_rates["A"]'),
                                ("error_pose", "q_e = Rot.T * pose_difference", "q_e = control.error_pose()")])
    _nbgrader("autograde", name, cwd=folder)

    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{folder / 'gradebook.db'}") as gradebook:
        scores = {}
        for student in ("correct", "unchanged", "wrong_first", "wrong_and_copied"):
            submission = gradebook.find_submission(name, student)
            scores[student] = (submission.score, submission.max_score,
                               {g.cell.name.removesuffix("-checks"): g.score for g in submission.notebooks[0].grades})
    steps = ["error_pose", "raw_derivative", "error_dynamics_C", "error_dynamics_A"]
    assert scores["correct"] == (4, 4, dict.fromkeys(steps, 1)), scores
    assert scores["unchanged"] == (0, 4, dict.fromkeys(steps, 0)), scores
    # a wrong first step costs the steps built on it (all of them here) ...
    assert scores["wrong_first"] == (0, 4, dict.fromkeys(steps, 0)), scores
    # ... a wrong last step only itself; an answer copied from ddmr scores 0, the steps after it do not
    assert scores["wrong_and_copied"] == (2, 4, {"error_pose": 0, "raw_derivative": 1, "error_dynamics_C": 0,
                                                 "error_dynamics_A": 1}), scores
    assert {p.name for p in (folder / "autograded").iterdir()} == {"correct", "unchanged", "wrong_first", "wrong_and_copied"}
