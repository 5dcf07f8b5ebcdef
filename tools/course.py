"""Write an nbgrader course from the derivation notebooks: `make course`.

Usage: python tools/course.py [--out DIR] [NOTEBOOK ...]
       (default: _build/course/, one assignment per derivations/*.ipynb)

    DIR/nbgrader_config.py            nbgrader reads it in DIR: no extra flags needed
    DIR/source/<stem>/<stem>.ipynb    one assignment per notebook, named by its file name
    DIR/source/<stem>/coursework.py   the checks' helpers (a copy of tools/coursework.py)

In DIR, `nbgrader generate_assignment <stem>` writes the student version to release/, and
`nbgrader autograde <stem>` grades submitted/<student>/<stem>/: each step's checks cell is a
locked test cell worth its points (one).  The figures a notebook writes go to DIR/figures/ (the
config sets DDMR_FIGURES_DIR), never into a checkout.

A course notebook is its derivation with three changes:
- the import cell imports coursework first, and is locked;
- a Markdown cell after the title says how the assignment works;
- each checks cell is the student version of the checks.  Its statements that call the ddmr
  function computing the step's answer (in ddmr.kinematics, ddmr.dynamics, ddmr.control; the
  notation helpers of TOOLS aside), and those that use what such a call returned, are dropped.
  Each dropped function becomes `assert not answer_called("ddmr.module.function")`, so an
  answer cell that calls it scores 0 for the step; and every name the answer cell binds from its
  solution region on that the checks use is held by its shape and by `agrees(name, [...])`,
  three numbers computed here from the solution (tools/coursework.py).  The other checks (the
  properties, the comparisons with the paper's printed equations) stay as they are.  The cell
  imports, in its first lines, each helper it uses (agrees, shape_of, answer_called from
  coursework; is_zero, sp, ... as the derivation's checks cell does), so that an answer cell
  that rebinds one does not change what the checks do.
The derivations in the repository, the instructor's version, keep their comparisons with ddmr.

What no check in the student's kernel can prevent (nbgrader runs the checks there): an answer
cell can patch a module the checks import (coursework.agrees, sympy), undo the record of its
calls, or rebind a builtin or a name an earlier step defined; the course's checks hold against a
careless student, not against one who sets out to defeat them.

A later step builds on the student's own earlier results, so a wrong step also costs the steps
that use it: each check tests what the notebook computed, and crediting a later step on its own
would mean putting the correct earlier results into the student's notebook, which hands them out.
"""
from __future__ import annotations

import argparse
import ast
import contextlib
import copy
import dataclasses
import importlib
import importlib.util
import inspect
import io
import json
import pathlib
import shutil
import sys

from ddmr.files import atomic_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
TOOLS_DIR = ROOT / "tools"
if str(TOOLS_DIR) not in sys.path:
    sys.path.insert(0, str(TOOLS_DIR))
import cells  # noqa: E402  (tools/cells.py)

OUT = ROOT / "_build" / "course"
COURSE_ID = "ddmr-derivations"
TOOL = "tools/course.py"  # what a course notebook it wrote records (cells.mark_written)
#: What a course's own nbgrader_config.py, which is kept, may lack of the one this tool writes.
CONFIG_SETTINGS = ("c.Execute.timeout", "DDMR_FIGURES_DIR")
ANSWER_MODULES = ("ddmr.kinematics", "ddmr.dynamics", "ddmr.control")  # = coursework.WATCHED
#: Functions of those modules that are notation or tools, not a step's answer.
TOOLS = {"ddmr.kinematics.tidy", "ddmr.kinematics.q_vector", "ddmr.kinematics.q_dot_vector",
         "ddmr.kinematics.nu_vector", "ddmr.kinematics.solve_linear", "ddmr.dynamics.tau_vector",
         "ddmr.dynamics.lambda_vector", "ddmr.control.rotation"}
#: First in the course's import cell: importing coursework wraps ddmr's answer functions before
#: the import cell binds them (so that answer_called sees every call).
IMPORT_LINE = "import coursework  # course only: the checks see which ddmr functions an answer calls"
#: What the student checks take from coursework (each checks cell imports those it uses).
COURSEWORK_HELPERS = ("agrees", "answer_called", "shape_of")

INTRO = """**This notebook is an assignment.** Each cell that says `# YOUR CODE HERE` is a step to \
derive: replace `raise NotImplementedError()` by the lines that compute what the cell's text asks \
for, under the names the cell after it uses. That next cell is locked and worth {points}: it holds \
your result against the properties it must have and against numbers computed from the solution at \
fixed test points, and it fails if your answer calls the `ddmr` function that computes it. Locked \
cells without points are given steps: run them. Run the cells in order; a later step builds on \
your earlier results."""

NO_EXERCISE = """**This notebook is part of the course but has no step to derive:** its cells are locked; \
run them in order."""

CONFIG = '''"""nbgrader's configuration for the course written by `make course` (tools/course.py)."""
import os
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
c = get_config()  # noqa: F821 - nbgrader provides it
c.CourseDirectory.root = str(HERE)
c.CourseDirectory.course_id = "{course_id}"
c.Execute.timeout = 600  # seconds per cell: a derivation step can take a minute on a loaded machine
# what the notebooks write (figures, tables) goes here, never into a checkout's figures/
# (a variable set but blank is an error in ddmr: replaced, as if unset)
if not os.environ.get("DDMR_FIGURES_DIR", "").strip():
    os.environ["DDMR_FIGURES_DIR"] = str(HERE / "figures")
'''


def import_aliases(imports: str) -> dict:
    """Each name the import cell binds to a ddmr module or to something in one: name -> dotted path."""
    aliases = {}
    for node in ast.parse(imports).body:
        if isinstance(node, ast.Import):
            for alias in node.names:
                aliases[alias.asname or alias.name.split(".")[0]] = alias.name if alias.asname else alias.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.module:
            for alias in node.names:
                aliases[alias.asname or alias.name] = f"{node.module}.{alias.name}"
    return aliases


def _resolve(dotted: str):
    module_name, _, attribute = dotted.rpartition(".")
    try:
        return importlib.import_module(dotted)
    except ImportError:
        return getattr(importlib.import_module(module_name), attribute, None) if module_name else None


def is_answer_function(dotted: str) -> bool:
    """A function of ddmr.kinematics, ddmr.dynamics or ddmr.control that is not a notation helper."""
    module_name = dotted.rpartition(".")[0]
    if module_name not in ANSWER_MODULES or dotted in TOOLS:
        return False
    target = _resolve(dotted)
    return callable(target) and not inspect.isclass(target) and getattr(target, "__module__", None) == module_name


def called(call: ast.Call, aliases: dict) -> str | None:
    """The dotted name of the ddmr answer function a call node calls, if it calls one."""
    func, dotted = call.func, None
    if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id in aliases:
        dotted = f"{aliases[func.value.id]}.{func.attr}"
    elif isinstance(func, ast.Name) and func.id in aliases:
        dotted = aliases[func.id]
    return dotted if dotted and is_answer_function(dotted) else None


def answer_calls(node: ast.AST, aliases: dict) -> list:
    """The ddmr answer functions a statement calls, by their dotted names."""
    found = []
    for call in ast.walk(node):
        dotted = called(call, aliases) if isinstance(call, ast.Call) else None
        if dotted and dotted not in found:
            found.append(dotted)
    return found


def _names(node: ast.AST, context) -> set:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, context)}


def bound_from_solution(answer: str) -> set:
    """The names the answer cell binds from its solution region on (not inside comprehensions)."""
    begin = next(i for i, line in enumerate(answer.splitlines(), 1) if line.strip() == cells.BEGIN)
    bound = set()

    def visit(node):
        if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp, ast.Lambda)):
            return
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            bound.add(node.id)
        for child in ast.iter_child_nodes(node):
            visit(child)

    for statement in ast.parse(answer).body:
        if getattr(statement, "end_lineno", statement.lineno) > begin:
            visit(statement)
    return bound


@dataclasses.dataclass
class Statement:
    text: str             # its lines, with the comments just above it
    dropped: bool         # calls the answer's ddmr function, or uses what such a call returned
    calls: list           # the answer functions it calls
    message: str | None   # its first assert's message, when that is a plain string
    names: set            # the names it loads
    stores: set           # the names it binds
    assignment: bool      # it only binds names (no assert, no call for its effect)
    node: ast.stmt        # the statement itself (an import is cut to the names still used)

    @property
    def is_import(self) -> bool:
        return isinstance(self.node, (ast.Import, ast.ImportFrom))


def checks_statements(checks: str, aliases: dict) -> tuple[str, list]:
    """The header lines of a checks cell and its top-level statements, each marked kept or dropped."""
    lines = checks.splitlines()
    header_end = 0
    while header_end < len(lines) and lines[header_end].startswith(("# checks: ", "# erratum ")):
        header_end += 1
    statements, tainted, start = [], set(), header_end
    for node in ast.parse(checks).body:
        text = "\n".join(lines[start:node.end_lineno])  # with the comments above it
        start = node.end_lineno
        calls, loads = answer_calls(node, aliases), _names(node, ast.Load)
        dropped = bool(calls) or bool(loads & tainted)
        if dropped:
            tainted |= _names(node, ast.Store)
        message = next((a.msg.value for a in ast.walk(node) if isinstance(a, ast.Assert)
                        and isinstance(a.msg, ast.Constant) and isinstance(a.msg.value, str)), None)
        statements.append(Statement(text, dropped, calls, message, loads, _names(node, ast.Store),
                                    isinstance(node, (ast.Assign, ast.AnnAssign)), node))
    used = set()  # an assignment that no kept statement after it uses is dropped with the rest
    for statement in reversed(statements):
        if not statement.dropped and statement.assignment and not statement.stores & used:
            statement.dropped = True
        if not statement.dropped:
            used |= statement.names
    return "\n".join(lines[:header_end]), statements


def describe(shape) -> str:
    if isinstance(shape, tuple) and len(shape) == 2:
        return f"a {shape[0]}x{shape[1]} matrix"
    if shape == ():
        return "one expression (not a matrix)"
    if isinstance(shape, dict):
        return f"a dict with the keys {', '.join(shape)}"
    return f"a sequence of {len(shape)}"


def _import_text(node: ast.stmt, used: set) -> str | None:
    """An import statement cut to the names in `used` (None when none is left)."""
    kept = [a for a in node.names if (a.asname or a.name.split(".")[0]) in used]
    if not kept:
        return None
    node = copy.copy(node)
    node.names = kept
    return ast.unparse(node)


def student_checks(step: cells.Step, aliases: dict, values: dict, coursework,
                   functions=None) -> tuple[str, dict]:
    """The student version of a step's checks cell, and what was done (for the report).

    It imports each helper it uses itself (the course's from coursework, the derivation's as its
    checks cell imports them), so that an answer cell that rebinds one changes nothing here;
    `functions`: the notebook's own functions (cells.step_functions), whose helpers count too."""
    header, statements = checks_statements(step.checks, aliases)
    forbidden = sorted({c for s in statements for c in s.calls})
    checks_tree = ast.parse(step.checks)
    free = _names(checks_tree, ast.Load) - _names(checks_tree, ast.Store)
    targets = sorted(free & bound_from_solution(step.source))
    out = []
    for dotted in forbidden:
        out.append(f'assert not answer_called("{dotted}"), (\n'
                   f'    "{step.name}: derive it; the answer cell calls {dotted}, which computes it")')
    out += [s.text for s in statements if not s.dropped and not s.is_import]
    held, skipped = [], []
    for name in targets:
        try:
            numbers = coursework.fingerprint(values[name])
        except (TypeError, ValueError, KeyError):
            skipped.append(name)
            continue
        shape = coursework.shape_of(values[name])
        # what the instructor's check of this name said; else what the step's dropped checks said
        referencing = [s for s in statements if s.dropped and name in s.names] or [s for s in statements if s.dropped]
        message = next((s.message for s in referencing if s.message),
                       f"{step.name}: {name} is wrong (it has other values at the course's test points)")
        out.append(f"assert shape_of({name}) == {shape!r}, {json.dumps(f'{step.name}: {name} should be {describe(shape)}')}")
        out.append(f"assert agrees({name}, [{', '.join(map(coursework.format_number, numbers))}]), (\n"
                   f"    {json.dumps(message, ensure_ascii=False)})")
        held.append(name)
    if not held and not any(not s.dropped and "assert" in s.text for s in statements):
        raise RuntimeError(f"{step.name}: its student checks would check nothing")
    used = cells.used_names("\n".join(out), functions)
    own = [name for name in COURSEWORK_HELPERS if name in used]
    lines = [f"from coursework import {', '.join(own)}"] if own else []
    lines += [text for s in statements if s.is_import and (text := _import_text(s.node, used))]
    out = ([header] if header else []) + lines + ([""] if lines else []) + out
    return "\n".join(out), {"forbidden": forbidden, "held": held, "skipped": skipped,
                            "dropped": sum(s.dropped for s in statements)}


def load_coursework():
    """tools/coursework.py as the module `coursework` (importing it wraps ddmr's functions)."""
    spec = importlib.util.spec_from_file_location("coursework", TOOLS_DIR / "coursework.py")
    if "coursework" not in sys.modules:
        module = importlib.util.module_from_spec(spec)
        sys.modules["coursework"] = module
        spec.loader.exec_module(module)
    return sys.modules["coursework"]


def student_notebook(path, quiet: bool = True):
    """The course version of the derivation notebook at `path` (nbformat), a report per step, the
    StepRunner of the course notebook's steps, and each graded step's namespace just after its
    solution ran (a test reuses the last two, so that it does not run the solutions again).

    Each graded step's solution runs as an answer cell would, its student checks are written
    from what it computed, and then they run on it: a solution that does not pass them, or that
    calls a function they forbid, stops the build (so the source gets full marks)."""
    import nbformat  # here, not at the top: its import takes about 1.7 s, which bad input skips

    path = pathlib.Path(path)
    notebook = cells.parse(path)
    # coursework imports SymPy and wraps ddmr's answer functions (about 0.6 s): only a graded
    # step runs here, so a notebook without one does not need it
    coursework = load_coursework() if any(step.has_solution for step in notebook.steps) else None
    # the steps run after the course notebook's own import cell, as a student's kernel runs them
    course_notebook = dataclasses.replace(notebook, imports=IMPORT_LINE + "\n" + notebook.imports)
    runner = cells.StepRunner(course_notebook, before_cell=coursework.new_cell if coursework else None)
    aliases = import_aliases(notebook.imports)
    functions = cells.step_functions(notebook)
    nb = nbformat.read(path, as_version=4)
    report, answered = {}, {}
    for step in notebook.steps:
        if not step.has_solution:
            continue
        with contextlib.redirect_stdout(io.StringIO()) if quiet else contextlib.nullcontext():
            namespace = runner.namespace(step)
            outcome = runner.run_own(step, namespace)  # kept for the steps after it: run once
            if not outcome.ok:
                raise RuntimeError(f"{path.name}, step {step.name!r}: the solution fails:\n{outcome.text}")
            answered[step.name] = cells._copy(namespace)
            checks, report[step.name] = student_checks(step, aliases, namespace, coursework, functions)
            unimported = cells.unimported_helpers(checks, runner.helpers(), functions)
            if unimported:
                raise RuntimeError(f"{path.name}, step {step.name!r}: its student checks use "
                                   f"{', '.join(unimported)} without importing them")
            outcome = runner.run_cell(checks, namespace, f"{path.name}:{step.name}:student checks")
        if not outcome.ok:
            raise RuntimeError(f"{path.name}, step {step.name!r}: the solution fails its student checks:\n"
                               f"{outcome.text}\n{checks}")
        nb.cells[step.checks_index].source = checks
    imports = nb.cells[notebook.imports_index]
    imports.source = IMPORT_LINE + "\n" + imports.source
    imports.metadata["nbgrader"] = cells.nbgrader_metadata("locked", "imports")
    points = sum(c.metadata.get("nbgrader", {}).get("points", 0) for c in nb.cells)
    intro = nbformat.v4.new_markdown_cell(INTRO.format(points=f"{cells.POINTS} point" + ("s" if cells.POINTS != 1 else ""))
                                          if report else NO_EXERCISE)
    intro.id = "coursework-intro"
    first_code = next(i for i, c in enumerate(nb.cells) if c.cell_type == "code")
    nb.cells.insert(min(1, first_code), intro)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    nb.metadata["ddmr_course"] = {"points": points}
    return nb, report, runner, answered


def create_gradebook(path: pathlib.Path) -> None:
    """An empty nbgrader gradebook, unless there is one.  nbgrader creates a missing one by running
    the `alembic` command by name (`alembic heads`, for the revision to stamp it with), which fails
    unless the environment's bin/ is on PATH and costs a fresh interpreter (about 2.3 s); made
    here, with the head read in this process from nbgrader's own migrations, the nbgrader commands
    need neither flags nor an activated environment."""
    if path.exists():
        return
    import nbgrader.api
    from alembic.script import ScriptDirectory
    from nbgrader.dbutil import ALEMBIC_DIR

    head = ScriptDirectory(ALEMBIC_DIR).get_current_head()
    asked = nbgrader.api.get_alembic_version
    nbgrader.api.get_alembic_version = lambda: head
    try:
        with nbgrader.api.Gradebook(f"sqlite:///{path}", course_id=COURSE_ID):
            pass
    finally:
        nbgrader.api.get_alembic_version = asked


def _first_line(path: pathlib.Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8").split("\n", 1)[0]
    except (OSError, UnicodeDecodeError):
        return None


def check_targets(out: pathlib.Path, paths) -> None:
    """A ValueError naming the first input or target that is wrong, before anything is written:
    an input that is not a derivation; --out a file; a course notebook this tool did not write,
    or one changed since (the instructor's edits); a coursework.py it did not write."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file, not a folder")
    for path in paths:
        cells.derivation(path)  # a StructureError (a ValueError) names what is wrong
    stems = [path.stem for path in paths]
    if len(set(stems)) != len(stems):
        raise ValueError(f"two notebooks given have the same name: {', '.join(map(str, paths))}")
    ours = _first_line(TOOLS_DIR / "coursework.py")
    for path in paths:
        folder = out / "source" / path.stem
        if folder.exists() and not folder.is_dir():
            raise ValueError(f"{folder} is a file, not an assignment's folder; nothing was written")
        reason = cells.may_not_write(folder / path.name, TOOL, paths)
        helpers = folder / "coursework.py"
        if reason is None and helpers.exists() and _first_line(helpers) != ours:
            reason = f"{helpers} exists and was not written by {TOOL}"
        if reason:
            raise ValueError(f"{reason}; nothing was written (move it away, or choose another --out)")
    config = out / "nbgrader_config.py"
    if config.exists() and not config.is_file():
        raise ValueError(f"{config} is not a file; nothing was written")


def write(out: pathlib.Path, paths, quiet: bool = False) -> dict:
    """The course directory `out`: nbgrader_config.py, unless it has one, and one assignment per
    notebook.  Only this tool's assignments (source/<stem>/<stem>.ipynb and its coursework.py) are
    written, each file atomically, after every notebook is built; a course's own config, its
    other assignments and files, gradebook, releases and submissions are left as they are."""
    out, paths = pathlib.Path(out), [pathlib.Path(path) for path in paths]
    check_targets(out, paths)
    built = [(path, *student_notebook(path)[:2]) for path in paths]  # all, before any is written
    (out / "source").mkdir(parents=True, exist_ok=True)
    config, ours = out / "nbgrader_config.py", CONFIG.replace("{course_id}", COURSE_ID)
    if not config.exists():
        with atomic_path(config) as tmp:
            tmp.write_text(ours)
    elif (kept := config.read_text(encoding="utf-8", errors="replace")) != ours and not quiet:
        lacks = [setting for setting in CONFIG_SETTINGS if setting not in kept]
        print(f"{config}: the course's own, kept" + (f" (tools/course.py's would also set "
                                                       f"{', '.join(lacks)})" if lacks else ""))
    create_gradebook(out / "gradebook.db")
    import nbformat

    reports = {}
    for path, nb, report in built:
        folder = out / "source" / path.stem
        folder.mkdir(parents=True, exist_ok=True)
        with atomic_path(folder / "coursework.py") as tmp:
            shutil.copyfile(TOOLS_DIR / "coursework.py", tmp)
        target = folder / path.name
        with atomic_path(target) as tmp:  # an interrupt never leaves half a notebook
            nbformat.write(cells.mark_written(nb, TOOL), tmp)
        reports[path.stem] = report
        if not quiet:
            held = sum(len(r["held"]) for r in report.values())
            forbidden = sorted({f for r in report.values() for f in r["forbidden"]})
            print(f"{target.relative_to(out)}: {len(report)} graded steps, {nb.metadata['ddmr_course']['points']} points; "
                  f"{held} results held by numbers; the answers may not call {len(forbidden)} ddmr functions")
    return reports


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=cells.output, default=OUT)
    parser.add_argument("notebooks", nargs="*", type=pathlib.Path)
    args = parser.parse_args(argv)
    paths = args.notebooks or sorted((ROOT / "derivations").glob("*.ipynb"))
    folders = [p for p in paths if p.is_dir()]
    if folders:
        sys.exit(f"{folders[0]} is a folder, not a notebook")
    missing = [p for p in paths if not p.is_file()]
    if missing:
        sys.exit(f"no such notebook: {', '.join(map(str, missing))}")
    try:
        write(args.out, paths)
    except (ValueError, RuntimeError, OSError) as error:  # a refusal, a failing solution, a disk
        sys.exit(f"tools/course.py: {error}")
    print(f"in {args.out}: nbgrader generate_assignment NAME, then nbgrader autograde NAME "
          f"({', '.join(p.stem for p in paths)})")


if __name__ == "__main__":
    import os

    # the steps draw with Agg; set for matplotlib to read when a step imports it (importing it
    # here to call matplotlib.use costs 0.15 s where no step runs)
    os.environ["MPLBACKEND"] = "Agg"
    main(sys.argv[1:])
