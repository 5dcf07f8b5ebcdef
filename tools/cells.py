"""The cells of a derivation notebook as a course author lifts them: the import cell and the steps.

A notebook in derivations/ is an import cell (its first code cell, imports only) followed by
step cells.  Each step cell carries the Jupyter tag `step` and begins with the line

    # step: NAME | needs: OTHER, ANOTHER

naming itself and every earlier step it needs (`| needs: ...` is left out when it needs only
the import cell).  Its derivation lines sit between `### BEGIN SOLUTION` and
`### END SOLUTION` (nbgrader's markers); the asserts that check them sit outside.

parse(path)             the import cell and the steps of a notebook, with their structure checked
StepRunner(notebook)    runs a step with only the import cell and the steps it names, in a fresh
                        namespace

Used by tests/test_steps.py, tests/test_exercises.py and tools/exercises.py.
"""
from __future__ import annotations

import ast
import copy
import dataclasses
import json
import pathlib
import re
import traceback
import types

HEADER = re.compile(r"^# step: (?P<name>[A-Za-z0-9_-]+)(?: \| needs: (?P<needs>[A-Za-z0-9_, -]+))?\s*$")
BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"
TAG = "step"


class StructureError(ValueError):
    """A notebook that does not follow the layout above (the message names the cell)."""


@dataclasses.dataclass(frozen=True)
class Step:
    name: str
    needs: tuple
    source: str
    index: int  # position among the notebook's cells

    @property
    def has_solution(self) -> bool:
        return BEGIN in self.source


@dataclasses.dataclass(frozen=True)
class Notebook:
    path: pathlib.Path
    imports: str
    steps: tuple

    def step(self, name: str) -> Step:
        return next(s for s in self.steps if s.name == name)


def _source(cell) -> str:
    return "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]


def check_imports_only(source: str, where: str) -> None:
    for node in ast.parse(source).body:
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


def parse(path) -> Notebook:
    """The import cell and the step cells of the notebook at `path`, checked."""
    path = pathlib.Path(path)
    cells = [c for c in json.loads(path.read_text())["cells"]]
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
        if TAG not in cell.get("metadata", {}).get("tags", []):
            raise StructureError(f"{where}: a code cell after the import cell must carry the tag {TAG!r}")
        match = HEADER.match(source.splitlines()[0] if source else "")
        if not match:
            raise StructureError(f"{where}: the first line must be '# step: NAME | needs: ...', "
                                 f"got {source.splitlines()[:1]}")
        name = match["name"]
        needs = tuple(n.strip() for n in (match["needs"] or "").split(",") if n.strip())
        if name in names:
            raise StructureError(f"{where}: the step name {name!r} is used twice")
        unknown = [n for n in needs if n not in names]
        if unknown:
            raise StructureError(f"{where}: step {name!r} needs {unknown}, which are not earlier steps")
        check_markers(source, where)
        names.add(name)
        steps.append(Step(name=name, needs=needs, source=source, index=index))
    return Notebook(path=path, imports=imports, steps=tuple(steps))


def _copy(namespace: dict) -> dict:
    """A namespace whose mutable containers are copies, so a step cannot change its siblings'."""
    out = {}
    for key, value in namespace.items():
        if isinstance(value, (dict, list, set)) or type(value).__name__ == "MutableDenseMatrix":
            value = copy.copy(value)
        out[key] = value
    return out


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
    text: str = ""  # the traceback, when there was an error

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
    each step it names, in notebook order.  Those names come from running each named step the
    same way (with only the steps *it* names), once: since a step must name every step it needs,
    that is what running the named cells in order would give, at the cost of one pass.
    """

    def __init__(self, notebook: Notebook):
        self.notebook = notebook
        self._imports = None
        self._outputs = {}

    def _import_namespace(self) -> dict:
        if self._imports is None:
            namespace = {"__name__": "__main__"}
            outcome = execute(self.notebook.imports, namespace, f"{self.notebook.path.name}:imports")
            if not outcome.ok:
                raise RuntimeError(f"the import cell failed:\n{outcome.text}")
            self._imports = namespace
        return self._imports

    def prerequisites(self, step: Step) -> tuple:
        order = [s.name for s in self.notebook.steps]
        return tuple(sorted(step.needs, key=order.index))

    def namespace(self, step: Step) -> dict:
        """A fresh namespace: the import cell's names and those the named steps define."""
        namespace = _copy(self._import_namespace())
        for name in self.prerequisites(step):
            namespace.update(_copy(self._output(self.notebook.step(name), needed_by=step)))
        for key, value in namespace.items():  # a function a step defined sees this namespace,
            if (isinstance(value, types.FunctionType) and value.__globals__ is not namespace
                    and value.__globals__.get("__name__") == "__main__"):  # as in one notebook
                namespace[key] = types.FunctionType(value.__code__, namespace, value.__name__,
                                                    value.__defaults__, value.__closure__)
        return namespace

    def _output(self, step: Step, needed_by: Step) -> dict:
        """The names a step defines (or rebinds), when run with only the steps it names."""
        if step.name not in self._outputs:
            namespace = self.namespace(step)
            before, snapshot = dict(namespace), _copy(namespace)  # snapshot: to see in-place changes
            outcome = execute(step.source, namespace, f"{self.notebook.path.name}:{step.name}")
            if not outcome.ok:
                raise RuntimeError(f"step {step.name!r}, needed by {needed_by.name!r}, failed when run "
                                   f"with {list(self.prerequisites(step)) or 'the import cell'}:\n{outcome.text}")
            self._outputs[step.name] = {
                k: v for k, v in namespace.items()
                if k not in before or before[k] is not v or _changed_in_place(snapshot[k], v)}
        return self._outputs[step.name]

    def run(self, step: Step, source: str | None = None) -> Outcome:
        """Run `source` (the step's own by default) after the import cell and the steps it names."""
        try:
            namespace = self.namespace(step)
        except RuntimeError as error:
            return Outcome(error, str(error))
        return execute(step.source if source is None else source, namespace,
                       f"{self.notebook.path.name}:{step.name}")
