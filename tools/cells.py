"""The cells of a derivation notebook as a course author lifts them: the import cell and the steps.

A notebook in derivations/ is an import cell (its first code cell, imports only) followed by
steps.  A step is a cell tagged `step` that begins with the line

    # step: NAME | needs: OTHER, ANOTHER

naming itself and every earlier step it needs (`| needs: ...` is left out when it needs only
the import cell), and that holds no assert.  Its asserts sit in its **checks cell**, the cell
directly after it: tagged `checks`, beginning with `# checks: NAME`.  A step is

- an **answer cell and its checks cell**: the derivation lines of the answer cell sit between
  `### BEGIN SOLUTION` and `### END SOLUTION` (nbgrader's markers).  nbgrader metadata: the
  answer cell is a solution cell, the checks cell a locked, graded test cell;
- a **locked step**: no solution region; nbgrader: locked, not graded.  Its checks cell, when
  it checks anything, is locked and not graded too.

Every assert carries a message that says what is wrong.  Names a later step uses come from
the steps' own cells, never from a checks cell.  A checks cell imports, in its first lines,
each helper it uses that the import cell binds (a module, or anything callable that is not a
SymPy expression: `is_zero`, `sp`, `kin`, ...), so that an answer cell that rebinds one cannot
change what the checks do (`check_helper_imports`; the symbols and data it takes from the
import cell as they are).

parse(path)               the import cell and the steps of a notebook, with their layout checked
StepRunner(notebook)      runs a step (answer, then checks) with only the import cell and the
                          steps it names, in a fresh namespace
lift(notebook, step)      a notebook of the import cell, the steps needed and the step, each with
                          the Markdown that explains it, links made absolute
index()                   the table of every step of derivations/ (derivations/steps.md)

Command line (from the repository root):

    python -m tools.cells lift derivations/03_dynamics_about_C.ipynb reduction [--out FILE]
    python -m tools.cells lift 03:reduction            (or a step name unique across notebooks)
    python -m tools.cells index [--check]              (writes derivations/steps.md)

Used by tests/test_steps.py, tests/test_exercises.py, tools/exercises.py, tools/course.py and
tools/mutate.py.
"""
from __future__ import annotations

import argparse
import ast
import copy
import dataclasses
import hashlib
import inspect
import json
import pathlib
import re
import sys
import traceback
import types
import urllib.parse

from ddmr.files import atomic_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
DERIVATIONS = ROOT / "derivations"
INDEX = DERIVATIONS / "steps.md"

NAME = r"[A-Za-z0-9_-]+"
HEADER = re.compile(rf"^# step: (?P<name>{NAME})(?: \| needs: (?P<needs>[A-Za-z0-9_, -]+))?\s*$")
CHECKS_HEADER = re.compile(rf"^# checks: (?P<name>{NAME})\s*$")
BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"
TAG, CHECKS_TAG = "step", "checks"
POINTS = 1  # each graded step is worth one point


class StructureError(ValueError):
    """A notebook that does not follow the layout above (the message names the cell)."""


def nbgrader_metadata(kind: str, name: str, points: int = POINTS) -> dict:
    """The nbgrader cell metadata of a cell of step `name`: an "answer" cell, its graded
    "checks" cell, a "locked" step or a locked step's "locked_checks" (locked, not graded)."""
    common = {"schema_version": 3}
    if kind == "answer":
        return {"grade": False, "grade_id": name, "locked": False, "solution": True, **common}
    if kind == "checks":
        return {"grade": True, "grade_id": f"{name}-checks", "locked": True, "points": points,
                "solution": False, **common}
    if kind == "locked":
        return {"grade": False, "grade_id": name, "locked": True, "solution": False, **common}
    if kind == "locked_checks":
        return {"grade": False, "grade_id": f"{name}-checks", "locked": True, "solution": False,
                **common}
    raise ValueError(f"kind must be 'answer', 'checks', 'locked' or 'locked_checks', got {kind!r}")


@dataclasses.dataclass(frozen=True)
class Step:
    name: str
    needs: tuple
    source: str                 # the answer cell, or the locked step's only cell
    index: int                  # its position among the notebook's cells
    checks: str | None = None   # its checks cell, if it has one
    checks_index: int | None = None

    @property
    def has_solution(self) -> bool:
        return BEGIN in self.source


@dataclasses.dataclass(frozen=True)
class Notebook:
    path: pathlib.Path
    imports: str
    steps: tuple
    cells: tuple = ()  # every cell of the notebook, as read (for lift and index)
    imports_index: int = 0

    def step(self, name: str) -> Step:
        for step in self.steps:
            if step.name == name:
                return step
        raise KeyError(f"{self.path.name} has no step {name!r} (its steps: "
                       f"{', '.join(s.name for s in self.steps)})")


def _source(cell) -> str:
    return "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]


def check_imports_only(source: str, where: str) -> None:
    for node in _syntax(source, where).body:
        if not isinstance(node, (ast.Import, ast.ImportFrom)):
            raise StructureError(f"{where}: the import cell holds more than imports "
                                 f"(line {node.lineno}: {ast.get_source_segment(source, node)!r})")


def check_markers(source: str, where: str) -> None:
    """Markers come in BEGIN/END pairs, not nested, each on a line of its own."""
    inside = False
    for line in source.splitlines():
        stripped = line.strip()
        if BEGIN in line or END in line:
            if stripped not in (BEGIN, END):
                raise StructureError(f"{where}: a solution marker must be alone on its line: {line!r}")
            if (stripped == BEGIN) == inside:
                raise StructureError(f"{where}: unbalanced {stripped!r}")
            inside = stripped == BEGIN
    if inside:
        raise StructureError(f"{where}: {BEGIN!r} without {END!r}")


def asserts(code) -> list[ast.Assert]:
    """The assert statements of a cell's source (or of its parsed tree)."""
    tree = ast.parse(code) if isinstance(code, str) else code
    return [node for node in ast.walk(tree) if isinstance(node, ast.Assert)]


def check_messages(source: str, where: str) -> None:
    """Every assert says what is wrong when it fails."""
    for node in asserts(source):
        if node.msg is None:
            raise StructureError(f"{where}: the assert on line {node.lineno} has no message "
                                 f"({ast.get_source_segment(source, node)[:80]!r})")


def read_cells(path: pathlib.Path) -> list:
    """The cells of the notebook at `path`, or a StructureError that says why there are none."""
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise StructureError(f"{path}: no such notebook") from None
    except IsADirectoryError:
        raise StructureError(f"{path}: a folder, not a notebook") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise StructureError(f"{path.name}: not a notebook (not JSON: {error})") from None
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list) or not all(isinstance(c, dict) and "cell_type" in c for c in cells):
        raise StructureError(f"{path.name}: not a notebook (no list of cells)")
    for index, cell in enumerate(cells):
        source = cell.get("source")
        if source is None:
            raise StructureError(f"{path.name}, cell {index}: the cell has no source")
        if not isinstance(source, (str, list)) or not all(isinstance(s, str) for s in source):
            raise StructureError(f"{path.name}, cell {index}: its source is not text ({source!r:.40})")
    return cells


def _syntax(source: str, where: str) -> ast.Module:
    try:
        return ast.parse(source)
    except SyntaxError as error:
        raise StructureError(f"{where}: not Python (line {error.lineno}: {error.msg})") from None


def _check_metadata(cell, kind: str, name: str, where: str) -> None:
    found = cell.get("metadata", {}).get("nbgrader")
    expected = nbgrader_metadata(kind, name)
    if kind == "checks" and isinstance(found, dict):
        points = found.get("points")
        if not isinstance(points, int) or isinstance(points, bool) or points < 1:
            raise StructureError(f"{where}: the checks cell needs a whole number of points >= 1, got {points!r}")
        expected["points"] = points
    if found != expected:
        raise StructureError(f"{where}: the nbgrader metadata of this {kind.replace('_', ' ')} cell "
                             f"must be {expected}, got {found}")


def _checks_cell(step: Step, cell, index: int, path: pathlib.Path) -> Step:
    """`step` with the checks cell at `index` (which directly follows its cell), checked."""
    where = f"{path.name}, cell {index}"
    source = _source(cell)
    first_line = source.splitlines()[0] if source else ""
    match = CHECKS_HEADER.match(first_line)
    if not match or match["name"] != step.name:
        raise StructureError(f"{where}: the first line must be '# checks: {step.name}', got {first_line!r}")
    if BEGIN in source or END in source:
        raise StructureError(f"{where}: a checks cell holds no solution region")
    if not asserts(_syntax(source, where)):
        raise StructureError(f"{where}: the checks cell of {step.name!r} asserts nothing")
    check_messages(source, where)
    _check_metadata(cell, "checks" if step.has_solution else "locked_checks", step.name, where)
    return dataclasses.replace(step, checks=source, checks_index=index)


def parse(path) -> Notebook:
    """The import cell and the steps of the notebook at `path`, checked."""
    path = pathlib.Path(path)
    cells = read_cells(path)
    code = [(i, c) for i, c in enumerate(cells) if c["cell_type"] == "code"]
    if not code:
        raise StructureError(f"{path.name}: no code cell")
    first_index, first = code[0]
    imports = _source(first)
    check_imports_only(imports, f"{path.name}, cell {first_index}")
    steps, names = [], set()
    for index, cell in code[1:]:
        where = f"{path.name}, cell {index}"
        source = _source(cell)
        tags = cell.get("metadata", {}).get("tags", [])
        first_line = source.splitlines()[0] if source else ""
        last = steps[-1] if steps else None
        is_checks = CHECKS_TAG in tags or CHECKS_HEADER.match(first_line)
        if (last is not None and last.has_solution and last.checks is None
                and not (is_checks and index == last.index + 1)):
            raise StructureError(f"{path.name}, cell {last.index}: step {last.name!r} has a solution "
                                 f"region, so the cell directly after it must be its checks cell "
                                 f"(tag {CHECKS_TAG!r}, first line '# checks: {last.name}')")
        if is_checks:
            if last is None or last.checks is not None or index != last.index + 1:
                raise StructureError(f"{where}: a checks cell must directly follow the cell of its step")
            steps[-1] = _checks_cell(last, cell, index, path)
            continue
        if TAG not in tags:
            raise StructureError(f"{where}: a code cell after the import cell must carry the tag {TAG!r}")
        match = HEADER.match(first_line)
        if not match:
            raise StructureError(f"{where}: the first line must be '# step: NAME | needs: ...', "
                                 f"got {first_line!r}")
        name = match["name"]
        needs = tuple(n.strip() for n in (match["needs"] or "").split(",") if n.strip())
        if name in names:
            raise StructureError(f"{where}: the step name {name!r} is used twice")
        unknown = [n for n in needs if n not in names]
        if unknown:
            raise StructureError(f"{where}: step {name!r} needs {unknown}, which are not earlier steps")
        check_markers(source, where)
        if asserts(_syntax(source, where)):
            raise StructureError(f"{where}: the asserts of step {name!r} belong in its checks cell "
                                 f"(tag {CHECKS_TAG!r}, first line '# checks: {name}', directly "
                                 f"after it), not in the step's cell")
        names.add(name)
        step = Step(name=name, needs=needs, source=source, index=index)
        _check_metadata(cell, "answer" if step.has_solution else "locked", name, where)
        steps.append(step)
    if steps and steps[-1].has_solution and steps[-1].checks is None:
        raise StructureError(f"{path.name}, cell {steps[-1].index}: step {steps[-1].name!r} has no "
                             f"checks cell after it")
    return Notebook(path=path, imports=imports, steps=tuple(steps), cells=tuple(cells),
                    imports_index=first_index)


# --- the helpers a checks cell imports itself ----------------------------------------------------

def import_bindings(imports: str) -> dict:
    """Each name the import cell binds -> the import statement that binds it, cut to that name."""
    bindings = {}
    for node in ast.parse(imports).body:
        for alias in node.names:
            one = copy.copy(node)
            one.names = [alias]
            bindings[alias.asname or alias.name.split(".")[0]] = one
    return bindings


def is_helper(value) -> bool:
    """A module, or anything callable that is not a SymPy expression (a symbol is callable)."""
    sympy = sys.modules.get("sympy")  # not imported: nothing is a SymPy expression
    return inspect.ismodule(value) or (
        callable(value) and not (sympy is not None and isinstance(value, sympy.Basic)))


def _leading_imports(tree: ast.Module) -> set:
    """The names bound by the import statements that open a cell."""
    bound = set()
    for node in tree.body:
        if not isinstance(node, (ast.Import, ast.ImportFrom)):
            break
        bound |= {alias.asname or alias.name.split(".")[0] for alias in node.names}
    return bound


def _loads(node) -> set:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}


def step_functions(notebook: Notebook) -> dict:
    """The functions the steps' cells define (by name), each with the names its body loads."""
    return {node.name: _loads(node) for step in notebook.steps
            for node in ast.parse(step.source).body if isinstance(node, ast.FunctionDef)}


def unimported_helpers(checks: str, helpers, functions=None) -> list:
    """The helpers (names) a checks cell uses, itself or through the notebook's own `functions`
    it calls (name -> the names their bodies load), without importing them in its first lines
    (an import there rebinds the name for those functions too: they share the cell's globals)."""
    tree = ast.parse(checks)
    stores = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and not isinstance(n.ctx, ast.Load)}
    return sorted((used_names(tree, functions) & set(helpers)) - _leading_imports(tree) - stores)


def used_names(code, functions=None) -> set:
    """The names a cell loads, and those loaded by the notebook's `functions` it calls."""
    functions = functions or {}
    used, todo = set(), _loads(ast.parse(code) if isinstance(code, str) else code)
    while todo:
        name = todo.pop()
        if name not in used:
            used.add(name)
            todo |= functions.get(name, set())
    return used


def import_lines(imports: str, names) -> str:
    """The import statements that bind `names` as the import cell binds them, in its order."""
    lines, bindings = [], import_bindings(imports)
    for node in ast.parse(imports).body:
        kept = [a for a in node.names if (a.asname or a.name.split(".")[0]) in set(names)]
        if kept:
            one = copy.copy(node)
            one.names = kept
            lines.append(ast.unparse(one))
    missing = set(names) - set(bindings)
    if missing:
        raise ValueError(f"the import cell binds no {', '.join(sorted(missing))}")
    return "\n".join(lines)


def helpers(notebook: Notebook, namespace: dict) -> list:
    """The helpers the import cell binds (`namespace`: the names it bound when it ran)."""
    return [name for name in import_bindings(notebook.imports)
            if name in namespace and is_helper(namespace[name])]


def check_helper_imports(notebook: Notebook, namespace: dict) -> None:
    """Each checks cell imports the helpers it uses (`namespace`: the import cell's names)."""
    functions, bound = step_functions(notebook), helpers(notebook, namespace)
    for step in notebook.steps:
        if step.checks is None:
            continue
        missing = unimported_helpers(step.checks, bound, functions)
        if missing:
            raise StructureError(
                f"{notebook.path.name}, cell {step.checks_index}: the checks of {step.name!r} use "
                f"{', '.join(missing)} from the import cell; import them in the cell's first lines "
                f"(an answer cell could rebind them): {import_lines(notebook.imports, missing)!r}")


REBOUND = '''
class _Rebound:
    """A helper as an answer cell rebound it: any use fails."""

    def __init__(self, name):
        self.name = name

    def __getattr__(self, attribute):
        raise RuntimeError(f"the checks used {self.name} as the answer cell rebound it")

    def __call__(self, *args, **kwargs):
        raise RuntimeError(f"the checks used {self.name} as the answer cell rebound it")
'''


def tripwires(names) -> str:
    """Code that rebinds `names` to objects that fail when used.  Appended to an answer cell, it
    shows that the checks cell after it uses its own imports, not what the answer cell bound."""
    return REBOUND + "".join(f"{name} = _Rebound({name!r})\n" for name in names)


def _copy(namespace: dict) -> dict:
    """A namespace whose mutable containers are copies, so a step cannot change its siblings'."""
    out = {}
    for key, value in namespace.items():
        if isinstance(value, (dict, list, set)) or type(value).__name__ == "MutableDenseMatrix":
            value = copy.copy(value)
        out[key] = value
    return out


def adopt_functions(namespace: dict) -> dict:
    """`namespace`, its functions that the notebook's cells defined made to see it as their
    globals, as in one kernel (so a checks cell's import rebinds a name for them too)."""
    for key, value in namespace.items():
        if (isinstance(value, types.FunctionType) and value.__globals__ is not namespace
                and value.__globals__.get("__name__") == "__main__"):
            namespace[key] = types.FunctionType(value.__code__, namespace, value.__name__,
                                                value.__defaults__, value.__closure__)
    return namespace


def _changed_in_place(snapshot, value) -> bool:
    """True when a container differs from the copy taken before the step ran."""
    if snapshot is value:
        return False
    try:
        return bool(snapshot != value)
    except Exception:  # noqa: BLE001 - elements that do not compare (arrays): assume changed
        return True


@dataclasses.dataclass
class Outcome:
    error: BaseException | None
    text: str = ""      # the traceback, when there was an error
    stage: str = ""     # where it failed: "needs", "answer" or "checks"

    @property
    def ok(self) -> bool:
        return self.error is None


def execute(source: str, namespace: dict, label: str) -> Outcome:
    try:
        exec(compile(source, label, "exec"), namespace)
    except Exception as error:  # noqa: BLE001 - the outcome reports it
        return Outcome(error, traceback.format_exc(limit=-3))
    return Outcome(None)


class StepRunner:
    """Runs steps of one notebook, each with only the import cell and the steps it names.

    A step runs in a fresh namespace that holds the import cell's names and the names defined by
    each step it names (by its answer cell, or its locked cell), in notebook order.  Those names
    come from running each named step the same way (with only the steps *it* names), once:
    since a step must name every step it needs, that is what running the named cells in order
    would give, at the cost of one pass.  `before_cell`, if given, is called before each cell
    runs (tools/course.py uses it as IPython's pre_run_cell).
    """

    def __init__(self, notebook: Notebook, before_cell=None):
        self.notebook = notebook
        self.before_cell = before_cell or (lambda: None)
        self._imports = None
        self._outputs = {}

    def run_cell(self, source: str, namespace: dict, label: str) -> Outcome:
        """Run one cell's source in `namespace`, after calling before_cell."""
        self.before_cell()
        return execute(source, namespace, label)

    def _import_namespace(self) -> dict:
        if self._imports is None:
            namespace = {"__name__": "__main__"}
            outcome = self.run_cell(self.notebook.imports, namespace, f"{self.notebook.path.name}:imports")
            if not outcome.ok:
                raise RuntimeError(f"the import cell failed:\n{outcome.text}")
            check_helper_imports(self.notebook, namespace)
            self._imports = namespace
        return self._imports

    def helpers(self) -> list:
        """The helpers the import cell binds (that each checks cell imports itself)."""
        return helpers(self.notebook, self._import_namespace())

    def prerequisites(self, step: Step) -> tuple:
        order = [s.name for s in self.notebook.steps]
        return tuple(sorted(step.needs, key=order.index))

    def namespace(self, step: Step) -> dict:
        """A fresh namespace: the import cell's names and those the named steps define."""
        namespace = _copy(self._import_namespace())
        for name in self.prerequisites(step):
            namespace.update(_copy(self.defined(self.notebook.step(name), needed_by=step)))
        return adopt_functions(namespace)

    def defined(self, step: Step, needed_by: Step | None = None) -> dict:
        """The names a step's answer (or locked) cell defines or rebinds, run with only the steps it names."""
        if step.name not in self._outputs:
            outcome = self.run_own(step, self.namespace(step))
            if not outcome.ok:
                who = f", needed by {needed_by.name!r}," if needed_by is not None else ""
                raise RuntimeError(f"step {step.name!r}{who} failed when run "
                                   f"with {list(self.prerequisites(step)) or 'the import cell'}:\n{outcome.text}")
        return self._outputs[step.name]

    def run_own(self, step: Step, namespace: dict) -> Outcome:
        """Run the step's own cell in `namespace` (a fresh self.namespace(step)) and keep what it
        defines for the steps that need it, so that they do not run it again (copies: what runs
        in `namespace` next, its checks, cannot change them)."""
        before, snapshot = dict(namespace), _copy(namespace)  # snapshot: to see in-place changes
        outcome = self.run_cell(step.source, namespace, f"{self.notebook.path.name}:{step.name}")
        if outcome.ok and step.name not in self._outputs:
            self._outputs[step.name] = _copy({
                k: v for k, v in namespace.items()
                if k not in before or before[k] is not v or _changed_in_place(snapshot[k], v)})
        return outcome

    def run(self, step: Step, source: str | None = None, checks: str | None = None,
            namespace: dict | None = None, then: str | None = None) -> Outcome:
        """Run `source` (the step's own answer by default), then `checks` (its own checks cell by
        default), after the import cell and the steps it names.  `then`, if given, runs after the
        answer as if appended to its cell (what the step itself defines is kept without it, for
        the steps that need it).  `namespace`, if given, receives what ran (to read the answer's
        values)."""
        try:
            names = self.namespace(step)
        except RuntimeError as error:
            return Outcome(error, str(error), "needs")
        label = f"{self.notebook.path.name}:{step.name}"
        outcome = self.run_own(step, names) if source is None else self.run_cell(source, names, label)
        if outcome.ok and then is not None:
            outcome = execute(then, names, label)  # the same cell: no before_cell
        outcome.stage = "answer"
        checks = step.checks if checks is None else checks
        if outcome.ok and checks is not None:
            outcome = self.run_cell(checks, names, f"{label}:checks")
            outcome.stage = "checks"
        if namespace is not None:
            namespace.update(names)
        return outcome


# --- the notebooks the tools write --------------------------------------------------------------

WRITTEN = "ddmr_written"  # notebook metadata: which tool wrote it, and a hash of its cells' sources


def _sources_hash(nb) -> str:
    return hashlib.sha256(json.dumps([_source(c) for c in nb["cells"]]).encode()).hexdigest()


def mark_written(nb, tool: str):
    """`nb` (nbformat JSON) marked as written by `tool`: it may write it again while no cell's
    source has changed (outputs may: a student ran it)."""
    nb["metadata"][WRITTEN] = {"by": tool, "cells": _sources_hash(nb)}
    return nb


def may_not_write(path, tool: str, inputs=()) -> str | None:
    """Why `tool` may not write the notebook `path`, or None: it is one of the notebooks the tool
    reads (`inputs`), a folder, or a file the tool did not write or that was changed since."""
    path = pathlib.Path(path)
    if any(path.resolve() == pathlib.Path(i).resolve() for i in inputs):
        return f"{path} is one of the notebooks it reads"
    if not path.exists():
        return None
    if path.is_dir():
        return f"{path} is a folder"
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
        mark = nb["metadata"][WRITTEN]
        by, written = mark["by"], mark["cells"]
        changed = written != _sources_hash(nb)
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError):
        by = None
    if by != tool:
        return f"{path} exists and was not written by {tool}"
    if changed:
        return f"{path} was changed since {tool} wrote it"
    return None


# --- lifting a step, with its explanation -------------------------------------------------------

def public_address(url: str) -> str:
    """`url` as a public web address: an ssh remote (git@host:owner/name, ssh://...) made https,
    the user and password (a token) dropped, and the query, a trailing .git and / with them."""
    url = url.strip()
    scp = re.fullmatch(r"(?:[^@/:]+@)?([A-Za-z0-9.-]+):(?!//)([^:]+)", url)  # git@host:owner/name
    if scp:
        url = f"ssh://{scp[1]}/{scp[2]}"
    parts = urllib.parse.urlsplit(url)
    try:
        host, port = parts.hostname, parts.port
    except ValueError:  # a port that is not a number, or out of range
        host = None
    if parts.scheme in ("ssh", "git+ssh"):
        scheme, port = "https", None  # the ssh port is not the web server's
    else:
        scheme = parts.scheme
    if scheme not in ("https", "http") or not host:
        raise ValueError(f"{url!r} is not a public address (https://host/owner/name)")
    netloc = (f"[{host}]" if ":" in host else host) + (f":{port}" if port else "")
    return urllib.parse.urlunsplit((scheme, netloc, parts.path.removesuffix("/").removesuffix(".git")
                                    .rstrip("/"), "", ""))


def repository_url() -> str:
    """The repository's public address: CITATION.cff's repository-code, else the checkout's git
    remote `origin` (as an https address), either without a user or password; pass `--url` to
    `lift` where there is neither."""
    citation = ROOT / "CITATION.cff"
    text = citation.read_text() if citation.is_file() else ""
    match = re.search(r"^repository-code:\s*\"?([^\"\s]+)\"?\s*$", text, re.MULTILINE)
    if match:
        return public_address(match[1])
    import subprocess

    remote = subprocess.run(["git", "-C", str(ROOT), "remote", "get-url", "origin"],
                            capture_output=True, text=True).stdout.strip()
    try:
        address = public_address(remote)
    except ValueError:
        address = ""
    if address.startswith("https://"):
        return address
    raise RuntimeError("the repository has no public address (no repository-code in CITATION.cff, "
                       "no https or ssh git remote 'origin'): pass --url https://... to lift, so "
                       "that the lifted notebook's links to the errata and figures work")


LINK = re.compile(r"(!?)\[([^\]]*)\]\((?!https?:|#|mailto:)([^)\s]+)\)")


def absolute_links(markdown: str, notebook_dir: str = "derivations", url: str | None = None) -> str:
    """Markdown with every relative link (the errata's ../paper_errata.md#eN, a figure, another
    notebook) made absolute to the repository: /blob/main/ for a page, /raw/main/ for an image."""
    url = public_address(url) if url else repository_url()

    def absolute(match):
        bang, text, target = match.groups()
        path = (pathlib.PurePosixPath(notebook_dir) / target).as_posix()
        parts = []
        for part in path.split("/"):  # resolve ../ without touching the file system
            if part == ".." and not parts:
                raise ValueError(f"the link {target!r} leads out of the repository")
            if part == "..":
                parts.pop()
            elif part != ".":
                parts.append(part)
        return f"{bang}[{text}]({url}/{'raw' if bang else 'blob'}/main/{'/'.join(parts)})"

    return LINK.sub(absolute, markdown)


def explanation(notebook: Notebook, index: int) -> list[dict]:
    """The Markdown cells directly above the code cell at `index` (back to the previous code cell)."""
    cells = []
    for cell in reversed(notebook.cells[:index]):
        if cell["cell_type"] == "code":
            break
        if cell["cell_type"] == "markdown":
            cells.append(cell)
    return cells[::-1]


def _closure(notebook: Notebook, step: Step) -> list[Step]:
    """The step and every step it needs, in notebook order (a step names all it needs)."""
    wanted = set(step.needs) | {step.name}
    return [s for s in notebook.steps if s.name in wanted]


def lift(notebook: Notebook, name: str, url: str | None = None) -> dict:
    """A notebook (nbformat 4 JSON) of the import cell, the steps `name` needs and the step,
    each with the Markdown that explains it and its checks cell; links made absolute."""
    import nbformat

    url = public_address(url) if url else repository_url()
    step = notebook.step(name)
    path = notebook.path.resolve()
    # a copy outside the checkout: its links were written for derivations/, where it came from
    rel = (path.relative_to(ROOT) if path.is_relative_to(ROOT)
           else pathlib.Path(DERIVATIONS.name) / path.name).as_posix()
    folder = pathlib.PurePosixPath(rel).parent.as_posix()
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python",
                                  "name": "python3"}, "language_info": {"name": "python"}}
    nb.cells.append(nbformat.v4.new_markdown_cell(
        f"# Step `{name}`, lifted from [{pathlib.PurePosixPath(rel).name}]({url}/blob/main/{rel})\n\n"
        f"The import cell, the steps it needs ({', '.join(f'`{s}`' for s in step.needs) or 'none'}) "
        f"and the step, each with the text that explains it. Written by "
        f"`python -m tools.cells lift {rel} {name}`."))
    nb.cells.append(nbformat.v4.new_code_cell(notebook.imports))
    for lifted in _closure(notebook, step):
        for cell in explanation(notebook, lifted.index):
            nb.cells.append(nbformat.v4.new_markdown_cell(absolute_links(_source(cell), folder, url)))
        for index in (lifted.index, lifted.checks_index):
            if index is not None:
                original = notebook.cells[index]
                cell = nbformat.v4.new_code_cell(_source(original))
                cell.metadata = copy.deepcopy({k: v for k, v in original.get("metadata", {}).items()
                                               if k in ("tags", "nbgrader")})
                nb.cells.append(cell)
    for i, cell in enumerate(nb.cells):
        cell.id = f"lifted-{i}"
    return nb


# --- the index of steps ------------------------------------------------------------------------

EQUATION = re.compile(r"\((\d{1,2})\)")
ERRATUM = re.compile(r"# erratum (E\d+)")


def notebooks() -> list[pathlib.Path]:
    return sorted(DERIVATIONS.glob("*.ipynb"))


def qualified(path: pathlib.Path, name: str) -> str:
    """A step's name qualified by its notebook's number: '03:positions'."""
    return f"{pathlib.Path(path).name[:2]}:{name}"


def derivation(path: pathlib.Path) -> Notebook:
    """parse(path), its StructureError saying that `path` is not a derivation notebook."""
    try:
        return parse(path)
    except StructureError as error:
        raise StructureError(f"{path} is not a derivation notebook ({error})") from None


def _notebook_named(spec: str) -> pathlib.Path | None:
    """The notebook `spec` names: a path to a file, or a derivation's stem or two-digit number."""
    path = pathlib.Path(spec)
    if path.is_file():
        return path.resolve()
    matches = [p for p in notebooks() if spec and (spec in (p.stem, p.name[:2]) or path.stem == p.stem)]
    return matches[0] if len(matches) == 1 else None


def find(spec: str, step: str | None = None) -> tuple[Notebook, str]:
    """The notebook and step named by `spec` (a path, a stem or its two-digit number, with
    `step`), by 'NN:step', or by a step name that only one notebook has."""
    if step is None and ":" in spec:
        spec, step = spec.split(":", 1)
    if step is None:  # a bare step name: it must be unique across the notebooks
        owners = [p for p in notebooks() if spec in {s.name for s in derivation(p).steps}]
        if not owners and _notebook_named(spec) is not None:
            notebook = derivation(_notebook_named(spec))
            raise SystemExit(f"name a step of {notebook.path.name} too: {spec}:STEP, one of "
                             f"{', '.join(s.name for s in notebook.steps)}")
        if len(owners) != 1:
            raise SystemExit(f"step {spec!r} is in {len(owners)} notebooks"
                             + (f": qualify it ({', '.join(qualified(p, spec) for p in owners)})" if owners else ""))
        return parse(owners[0]), spec
    if spec and pathlib.Path(spec).is_dir():
        raise SystemExit(f"{spec} is a folder, not a notebook")
    path = _notebook_named(spec)
    if path is None:
        raise SystemExit(f"no derivation notebook {spec!r} (try one of {', '.join(p.stem for p in notebooks())})")
    notebook = derivation(path)
    try:
        notebook.step(step)
    except KeyError as error:
        raise SystemExit(error.args[0]) from None
    return notebook, step


def message_subjects(source: str) -> list[str]:
    """What a cell's asserts check: the part of each message before its first ': '."""
    subjects = []
    for node in asserts(source):
        text = node.msg.value if isinstance(node.msg, ast.Constant) else "".join(
            v.value if isinstance(v, ast.Constant) else "{" + ast.unparse(v.value) + "}"
            for v in getattr(node.msg, "values", []))  # an f-string: its fields as {name}
        subject = str(text).split(": ")[0].strip()
        if subject and subject not in subjects:
            subjects.append(subject)
    return subjects


def index_rows() -> list[dict]:
    rows = []
    for path in notebooks():
        notebook = parse(path)
        for step in notebook.steps:
            heading = ""
            for cell in notebook.cells[:step.index][::-1]:  # the nearest heading above the step
                if cell["cell_type"] == "markdown":
                    lines = [l for l in _source(cell).splitlines() if l.startswith("#")]
                    if lines:
                        heading = lines[-1].lstrip("#").strip()
                        break
            comments = [line.split("#", 1)[1] for line in step.source.splitlines() if "#" in line]
            equations = sorted(set(EQUATION.findall("\n".join([heading, *comments]))), key=int)
            errata = sorted(set(ERRATUM.findall(step.source + (step.checks or ""))), key=lambda e: int(e[1:]))
            rows.append({
                "notebook": path.stem, "step": step.name, "qualified": qualified(path, step.name),
                "needs": list(step.needs), "section": heading,
                "paper": ", ".join([f"({e})" for e in equations] + errata),
                "graded": step.has_solution,
                "checks": list(message_subjects(step.checks or "")),
            })
    return rows


def index() -> str:
    """derivations/steps.md: every step, with what it needs, the paper's equations and what it checks."""
    def cell(text):
        return text.replace("|", "\\|").replace("\n", " ")

    lines = ["# The steps of the derivations", "",
             "Written by `python -m tools.cells index` (a test keeps it current); do not edit by hand.",
             "Each step is one answer cell and its graded checks cell (**graded**), or one locked cell",
             "and, when it checks anything, its locked, ungraded checks cell; lift one with",
             "`python -m tools.cells lift NN:step`. A step name used in two notebooks is",
             "qualified by the notebook's number (`01:positions`, `03:positions`). Notebooks 01 and 03 also",
             "define some of the same names (`C`, `e`, `n`, `qd`, `Lam_C`; `C` is A - d e in 01 and (x, y) itself",
             "in 03): lift steps of the two into separate notebooks.", "",
             "| notebook | step | needs | paper | section | graded | checks |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    def code(items):  # step names and the subjects of the checks are code, not prose
        return ", ".join(f"`{item}`" for item in items)

    for row in index_rows():
        lines.append(f"| {row['notebook']} | `{row['qualified']}` | {cell(code(row['needs']))} | "
                     f"{cell(row['paper'])} | {cell(row['section'])} | {'yes' if row['graded'] else ''} | "
                     f"{cell(code(row['checks']))} |")
    return "\n".join(lines) + "\n"


def output(text: str) -> pathlib.Path:
    """An --out argument (argparse's type): a path, not blank."""
    if not text.strip():
        raise argparse.ArgumentTypeError("is blank: name where to write")
    return pathlib.Path(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.cells", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    lift_parser = commands.add_parser("lift", help="write a notebook of a step, what it needs, and their text")
    lift_parser.add_argument("notebook", help="a notebook (path, stem or NN), 'NN:step', or a unique step name")
    lift_parser.add_argument("step", nargs="?")
    lift_parser.add_argument("--out", type=output, help="default: lifted_NN_step.ipynb here")
    lift_parser.add_argument("--url", help="the repository's public address, for the links (default: "
                             "CITATION.cff's repository-code, else the git remote origin)")
    index_parser = commands.add_parser("index", help=f"write derivations/{INDEX.name}")
    index_parser.add_argument("--check", action="store_true", help="only say whether it is current")
    args = parser.parse_args(argv)
    try:
        return _lift(args) if args.command == "lift" else _index(args)
    except (ValueError, RuntimeError, OSError) as error:  # StructureError is a ValueError
        sys.exit(f"python -m tools.cells {args.command}: {error}")


LIFT = "python -m tools.cells lift"  # what a notebook it wrote records (mark_written)


def _lift(args) -> int:
    notebook, name = find(args.notebook, args.step)
    out = args.out or pathlib.Path(f"lifted_{notebook.path.name[:2]}_{name}.ipynb")
    reason = may_not_write(out, LIFT, [notebook.path])
    if reason:
        raise ValueError(f"{reason}; nothing was written (move it away, or choose another --out)")
    import nbformat  # here, after the checks: its import takes about 1.7 s

    lifted = mark_written(lift(notebook, name, args.url), LIFT)
    with atomic_path(out) as tmp:  # an interrupt never leaves half a notebook
        nbformat.write(lifted, tmp)
    print(f"{out}: step {qualified(notebook.path, name)} with {len(notebook.step(name).needs)} steps it needs")
    return 0


def _index(args) -> int:
    text = index()
    if args.check:
        current = INDEX.is_file() and INDEX.read_text() == text
        print(f"{INDEX.relative_to(ROOT)} is {'current' if current else 'out of date: run python -m tools.cells index'}")
        return 0 if current else 1
    with atomic_path(INDEX) as tmp:
        tmp.write_text(text)
    print(f"{INDEX.relative_to(ROOT)}: {len(index_rows())} steps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
