"""`make mutate` (tools/mutate.py) and how it finds what it changes (tools/targets.py): each
target by where it lives and its structure, so a reformat and a renamed local variable move
nothing; a target gone or found twice stops the run naming its row; bad arguments, a run that
dies and a SIGTERM are each reported in one line."""
import ast
import doctest
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


sys.path.insert(0, str(ROOT / "tools"))   # tools/ is not a package
import mutate  # noqa: E402
import targets  # noqa: E402

ROWS = mutate.MUTATIONS + mutate.ERRATUM_CELLS


@pytest.mark.slow
def test_every_target_is_found_once_in_the_tree():
    assert mutate.check_targets(ROOT, ROWS) == []


def test_the_examples_of_targets_hold():
    assert doctest.testmod(targets, optionflags=doctest.ELLIPSIS).failed == 0


# --- what a pattern matches --------------------------------------------------------------------

SOURCE = '''\
import sympy as sp
from ddmr.symbols import d


def f(point, scale=2):
    """A docstring."""
    A = sp.Matrix([1, 2])
    C = A - d * sp.Matrix([3, 4])  # a comment
    total = {"\u03c9 A": A, "C": C * scale}  # a wide character before a target's column
    return total


class Robot:
    @property
    def I(self):  # noqa: E743
        return self.I_a + 2 * self.m_w


KINEMATICS = {"C": (1, 2), "A": (3, d)}
'''


@pytest.mark.parametrize("scope, pattern", [
    ("f", "C = A - d * sp.Matrix([3, 4])"),
    ("f", "c_point = a_point - d * sp.Matrix([3, 4])"),    # locals match any locals
    ("f", "C * scale"),
    ("f", '{"\u03c9 A": ..., "C": ...}'),
    ("Robot.I", "self.I_a + 2 * self.m_w"),
    ("KINEMATICS", '{"C": ..., "A": (3, d)}'),
])
def test_a_pattern_matches_its_node_whatever_the_local_names(scope, pattern):
    assert isinstance(targets.find(SOURCE, scope, pattern).node, ast.AST)


@pytest.mark.parametrize("scope, pattern, why", [
    ("f", "C = A - e * sp.Matrix([3, 4])", "no match"),          # d is a module's: only itself
    ("f", "C = A - d * np.Matrix([3, 4])", "no match"),          # so is sp
    ("f", "C = C - d * sp.Matrix([3, 4])", "no match"),          # one name, one local
    ("f", "C = A + d * sp.Matrix([3, 4])", "no match"),
    ("f", "sp.Matrix(...)", "2 matches (lines 7, 8), not one"),
    ("f", "...", "matches"),
    ("g", "A", "the module defines no 'g' (it defines: Robot, f)"),
    ("Robot.J", "A", "Robot defines no 'J'"),
])
def test_a_pattern_that_matches_no_node_or_several_is_refused(scope, pattern, why):
    with pytest.raises(targets.TargetError, match="no match|matches|defines") as error:
        targets.find(SOURCE, scope, pattern)
    assert why in str(error.value)


def test_a_replacement_keeps_the_rest_of_the_text_and_follows_renamed_locals():
    renamed = SOURCE.replace("A = ", "a_point = ").replace("C = A", "C = a_point").replace(
        'A": A', 'A": a_point')
    out = targets.replace(renamed, "f", "C = A - d * sp.Matrix([3, 4])", "C = A + d * sp.Matrix([3, 4])")
    assert out == renamed.replace("C = a_point - d", "C = a_point + d")
    # an expression is put in parentheses: its operators cannot bind to its neighbours
    out = targets.replace(SOURCE, "f", "d * sp.Matrix([3, 4])", "d + sp.Matrix([3, 4])")
    assert "C = A - (d + sp.Matrix([3, 4]))  # " in out
    # holes carry what they matched, in reading order; a statement may become two, indented
    out = targets.replace(SOURCE, "f", "C * scale", "C / scale")
    assert 'total = {"\u03c9 A": A, "C": (C / scale)}  # a wide' in out
    out = targets.replace(SOURCE, "f", '{"\u03c9 A": ..., "C": ...}', '{"\u03c9 A": ..., "C": -...}')
    assert "total = {'\u03c9 A': A, 'C': -(C * scale)}  # a wide" in out
    out = targets.replace(SOURCE, "f", "return total", "total = None\nreturn total")
    assert "    total = None\n    return total\n" in out


@pytest.mark.parametrize("pattern, replacement, why", [
    ("C * scale", "C = 1", "must be one"),
    ("C * scale", "...", "as many `...`"),
    ("C * scale", "C *", "is not Python"),
    ("C * scale\nA", "A", "one expression or one statement"),
])
def test_a_replacement_that_does_not_fit_is_refused(pattern, replacement, why):
    with pytest.raises(targets.TargetError, match=why):
        targets.replace(SOURCE, "f", pattern, replacement)


# --- the rows of make mutate ---------------------------------------------------------------------

def _copy_of_the_tree(tmp_path):
    shutil.copytree(ROOT / "ddmr", tmp_path / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "derivations").mkdir()
    for rel in mutate.NB.values():
        shutil.copy(ROOT / rel, tmp_path / rel)
    return tmp_path


@pytest.mark.parametrize("row, message", [
    (mutate.M("gone", "ddmr.kinematics:no_such_function", "x", "y", "00_parameters"),
     "mutation 'gone' (ddmr.kinematics:no_such_function, pattern `x`): the module defines no "
     "'no_such_function' (it defines: "),
    (mutate.M("twice", "ddmr.kinematics:point_positions", "d * heading()", "d", "00_parameters"),
     "mutation 'twice' (ddmr.kinematics:point_positions, pattern `d * heading()`): in "
     "point_positions: 2 matches (lines "),
    (mutate.M("moved", "ddmr.kinematics:point_positions", "C = A - 2 * d * heading()", "C = A",
              "00_parameters"),
     "mutation 'moved' (ddmr.kinematics:point_positions, pattern `C = A - 2 * d * heading()`): "
     "in point_positions: no match for `C = A - 2 * d * heading()` (a statement (Assign)); its "
     "layout and its local names do not matter"),
    (mutate.M("module", "ddmr.no_such_module:f", "x", "y", "00_parameters"),
     "mutation 'module' (ddmr.no_such_module:f, pattern `x`): no module ddmr.no_such_module "
     "(looked for ddmr/no_such_module.py)"),
    (mutate.E("E0", "05_error_dynamics:no_such_step", "x", "y", "no_such_step"),
     "mutation 'E0' (05_error_dynamics:no_such_step, pattern `x`): 05_error_dynamics.ipynb has "
     "no step 'no_such_step' (its steps: "),
    (mutate.E("E0", "05_error_dynamics:printed_14", "[sp.sin(phi), sp.cos(phi), 9]", "y",
              "printed_14"),
     "mutation 'E0' (05_error_dynamics:printed_14, pattern `[sp.sin(phi), sp.cos(phi), 9]`): "
     "step printed_14's cells: no match"),
    (mutate.M("place", "kinematics.point_positions", "x", "y", "00_parameters"),
     "`where` must be 'ddmr.MODULE:QUALNAME' or 'NOTEBOOK:STEP'"),
])
def test_a_target_not_found_once_names_its_row_and_what_was_looked_for(row, message):
    (problem,) = mutate.check_targets(ROOT, [row])
    assert message in problem


def _renamed(source: str, scope_node: ast.AST, old: str, new: str) -> str:
    """source with every use of the local `old` inside scope_node renamed `new` (by position)."""
    lines = source.splitlines(keepends=True)
    spots = sorted(((n.lineno, n.col_offset, n.end_col_offset) for n in ast.walk(scope_node)
                    if isinstance(n, ast.Name) and n.id == old), reverse=True)
    for lineno, start, end in spots:
        line = lines[lineno - 1].encode()
        assert line[start:end] == old.encode()
        lines[lineno - 1] = (line[:start] + new.encode() + line[end:]).decode()
    return "".join(lines)


def _normal(text: str, renames=()) -> str:
    """The tree of text without docstrings (ruff reflows them), renamed names put back."""
    tree = ast.parse(text)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
            body[0].value.value = ""
        if isinstance(node, ast.Name):
            node.id = dict(renames).get(node.id, node.id)
    return ast.dump(tree)


def _target_source(root, row):
    """(path, text, the scope's node, the match) of a row in the tree under root."""
    place, _, scope = row.where.partition(":")
    if place in mutate.NB:
        nb, indices = mutate._step_cells(root, place, scope)
        for index in indices:
            text = "".join(nb["cells"][index]["source"])
            found = targets.matches(text, None, row.pattern)
            if found:
                return (root / mutate.NB[place], index), text, ast.parse(text), found[0]
    path = mutate.module_path(root, place)
    text = path.read_text()
    return (path, None), text, targets.scope_node(ast.parse(text), scope), targets.find(text, scope, row.pattern)


def _write(where, text):
    path, cell = where
    if cell is None:
        path.write_text(text)
    else:
        nb = json.loads(path.read_text())
        nb["cells"][cell]["source"] = text
        path.write_text(json.dumps(nb))


def _read(where):
    path, cell = where
    return path.read_text() if cell is None else "".join(json.loads(path.read_text())["cells"][cell]["source"])


@pytest.mark.slow
def test_every_target_survives_a_reformat_and_renamed_local_variables(tmp_path):
    """The issue's case: ddmr (and the notebooks) reformatted by ruff at another line length,
    a local variable renamed in every target's function (or cell) that binds one; every row is
    still found once, and its mutation lands on the same node, the same way."""
    copy = _copy_of_the_tree(tmp_path)
    before = {row: _target_source(ROOT, row) for row in ROWS}
    ruff = pathlib.Path(sys.executable).with_name("ruff")
    subprocess.run([str(ruff), "format", "--isolated", "--line-length", "60", "--quiet",
                    str(copy / "ddmr"), *(str(copy / rel) for rel in mutate.NB.values())], check=True)
    after = {row: _target_source(copy, row) for row in ROWS}
    moved = [row.name for row in ROWS
             if ast.get_source_segment(before[row][1], before[row][3].node)
             != ast.get_source_segment(_read(after[row][0]), after[row][3].node)]
    assert len(moved) >= 20, moved    # the reformat changed the text of most targets
    # rename one local of each target (its first bound local that is not an argument)
    renames = {}   # (path, cell) -> {old: new}
    for row in ROWS:
        where, text, scope, match = _target_source(copy, row)
        arguments = {a.arg for n in ast.walk(scope) if isinstance(n, ast.arguments)
                     for a in n.posonlyargs + n.args + n.kwonlyargs}
        local = sorted(set(match.names.values()) & targets.local_names(scope) - arguments
                       - set(renames.get(where, {}).values()))
        if local and local[0] not in renames.get(where, {}):
            renames.setdefault(where, {})[local[0]] = f"renamed_{local[0]}"
            _write(where, _renamed(text, scope, local[0], f"renamed_{local[0]}"))
    renamed_in = {(path.name, old) for (path, _), names in renames.items() for old in names}
    assert ("dynamics.py", "phid") in renamed_in and ("kinematics.py", "C") in renamed_in
    assert len(renamed_in) >= 25, renamed_in
    assert mutate.check_targets(copy, ROWS) == []
    for row in ROWS:
        (original,) = mutate.mutated_files(ROOT, row).items()
        (changed,) = mutate.mutated_files(copy, row).items()
        where = before[row][0]   # the tree under ROOT is read, never written
        back = {new: old for old, new in renames.get((copy / where[0].relative_to(ROOT), where[1]),
                                                     {}).items()}
        if where[1] is None:
            texts = original[1], changed[1]
        else:
            texts = ("".join(json.loads(t)["cells"][where[1]]["source"]) for t in (original[1], changed[1]))
        texts = list(texts)
        assert _normal(texts[0]) == _normal(texts[1], back.items()), row.name
        assert _normal(texts[0]) != _normal(_read(where)), row.name   # and it did mutate


# --- the command line --------------------------------------------------------------------------

def _mutate(*args, env=None):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "mutate.py"), *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120, env=env)


@pytest.mark.parametrize("args, message", [
    (["--jobs", "0"], "mutate: argument --jobs: must be at least 1, got 0"),
    (["--jobs", "-3"], "mutate: argument --jobs: must be at least 1, got -3"),
    (["--jobs", "two"], "mutate: argument --jobs: must be a whole number of workers, got 'two'"),
    (["--only"], "mutate: argument --only: expected at least one argument"),
    (["--only", "no such mutation"], "mutate: --only no such mutation: no mutation's name or place "
                                     "holds it (--list shows them)"),
    (["stray"], "mutate: unrecognized arguments: stray"),
])
def test_odd_arguments_are_refused_in_one_line(args, message):
    result = _mutate(*args)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith(message) and result.stderr.count("\n") == 1, result.stderr


def test_only_selects_mutations_and_erratum_cells():
    result = _mutate("--list", "--only", "E24")
    assert result.returncode == 0
    lines = result.stdout.splitlines()
    assert lines[0].startswith("(15) printed with -d omega (E24 wrong): 05_error_dynamics:printed_15")
    assert [line.split(":")[0] for line in lines[1:]] == ["E24"] * 4


def _killer(tmp_path, code):
    """A copy of ddmr whose notebook 00 runs `code` in its second cell."""
    import nbformat
    shutil.copytree(ROOT / "ddmr", tmp_path / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
    (tmp_path / "derivations").mkdir()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1"),
                                         nbformat.v4.new_code_cell(code)])
    nbformat.write(nb, tmp_path / mutate.NB["00_parameters"])
    return tmp_path


@pytest.mark.slow
@pytest.mark.parametrize("code, detail", [
    ("import os, signal\nos.kill(os.getpid(), signal.SIGKILL)", "killed by SIGKILL"),
    ("import os\nos._exit(3)", "exit status 3 (nothing on stderr)"),
])
def test_a_run_that_dies_is_reported_by_how_it_died(tmp_path, code, detail):
    (outcome,) = mutate._run(_killer(tmp_path, code), "00_parameters")
    assert outcome["status"] == "died" and outcome["detail"].startswith(detail)
    assert mutate._verdict(outcome) == f"NOT CAUGHT: the run died: {outcome['detail']}"


def test_a_run_started_as_the_interrupt_comes_is_ended(tmp_path, monkeypatch):
    # the interrupt between the run's start and its entry in _RUNNING, which the kill misses
    popen = subprocess.Popen

    def started_as_interrupted(*args, **kwargs):
        process = popen(*args, **kwargs)
        monkeypatch.setattr(mutate, "_STOPPING", True)
        return process
    monkeypatch.setattr(mutate.subprocess, "Popen", started_as_interrupted)
    (outcome,) = mutate._run(_killer(tmp_path, "import time\ntime.sleep(60)"), "00_parameters",
                             timeout=10)
    assert outcome == {"status": "died", "detail": "killed by SIGKILL"}


def _runs(pid):
    """The process ids of pid's children, from every thread (mutate starts its runs from a pool)."""
    return [int(child) for task in pathlib.Path(f"/proc/{pid}/task").iterdir()
            for child in (task / "children").read_text().split()]


def _ended(pid):
    """Whether process pid has ended (a zombie has)."""
    try:
        return pathlib.Path(f"/proc/{pid}/stat").read_text().split()[2] == "Z"
    except (FileNotFoundError, ProcessLookupError):
        return True


@pytest.mark.slow
def test_sigterm_removes_the_copies_and_ends_the_runs(tmp_path):
    env = dict(os.environ, TMPDIR=str(tmp_path))
    process = subprocess.Popen([sys.executable, str(ROOT / "tools" / "mutate.py"), "--only",
                                "Christoffel", "--jobs", "1"], cwd=ROOT, env=env, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    runs = []
    while not runs and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
        runs = _runs(process.pid)
    assert runs and list(tmp_path.glob("ddmr-mutate-*")), "the run never started"
    process.send_signal(signal.SIGTERM)   # the run just started (derivations/02 runs for 20 s)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, (stdout, stderr)
    assert stderr == "mutate: interrupted; the temporary copies are removed\n"
    assert list(tmp_path.iterdir()) == []
    assert all(_ended(pid) for pid in runs), "a run outlived the command"


def _report(monkeypatch, capsys, outcome_of):
    """_run_all's tables and exit status when each run's outcome is outcome_of(mutation, steps)."""
    monkeypatch.setattr(mutate, "_job", lambda base, index, m, key, steps=(): [
        dict(outcome_of(m, steps), seconds=1.0) for _ in range(max(len(steps), 1))])
    args = type("Args", (), {"jobs": 1})
    rows = [m for m in mutate.MUTATIONS if m.name == "Table I's I"]
    audits = [m for m in mutate.ERRATUM_CELLS if m.name == "E11"]
    status = mutate._run_all(args, rows, audits)
    return status, capsys.readouterr().out


CAUGHT = {"status": "failed", "error": "AssertionError", "cell": 7, "step": "# step: s", "line": "assert x"}


def test_all_caught_exits_0(monkeypatch, capsys):
    status, out = _report(monkeypatch, capsys, lambda m, steps: CAUGHT if m else {"status": "passed"})
    assert status == 0 and "1 of 1 mutation runs caught" in out and "1 of 1 erratum cells" in out


@pytest.mark.parametrize("outcome_of, says", [
    (lambda m, steps: {"status": "passed"}, "| Table I's I | `00_parameters:printed_m_and_I` | "
                                             "00_parameters | NOT CAUGHT: the run passes |"),
    (lambda m, steps: (CAUGHT if m else {"status": "died", "detail": "killed by SIGKILL"}),
     "| 00_parameters | FAILS: the run died: killed by SIGKILL (1 s) |"),
    (lambda m, steps: (CAUGHT if m else CAUGHT if not steps else {"status": "passed"}),
     "| 00_parameters | FAILS: AssertionError in cell 7 (s): assert x (1 s) |"),
    (lambda m, steps: (CAUGHT if m else {"status": "passed"} if not steps else CAUGHT),
     "unmutated, the marked step 02_dynamics_about_A:printed_I FAILS: AssertionError in cell 7 "
     "(s): assert x"),
])
def test_a_miss_or_a_failing_unmutated_run_exits_1_and_says_which(monkeypatch, capsys, outcome_of, says):
    status, out = _report(monkeypatch, capsys, outcome_of)
    assert status == 1 and says in out, out


@pytest.mark.parametrize("broken, row", [
    ("derivations/05_error_dynamics.ipynb", "(14) printed as a rotation (E22 wrong)"),
    ("ddmr/control.py", "rotation by -phi"),
])
def test_a_file_that_cannot_be_read_names_the_row(tmp_path, broken, row):
    copy = _copy_of_the_tree(tmp_path)
    (copy / broken).write_bytes(b"\xff\xfe{ not a notebook")
    (problem,) = mutate.check_targets(copy, [m for m in ROWS if m.name == row])
    assert problem.startswith(f"mutation {row!r} (") and "its file cannot be read (" in problem
