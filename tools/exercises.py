"""Write student versions of the derivation notebooks: `make exercises`.

Usage: python tools/exercises.py [--out DIR] [NOTEBOOK ...]
       (default: every derivations/*.ipynb, written to exercises/)

In each step cell the lines between `### BEGIN SOLUTION` and `### END SOLUTION` are replaced, as
nbgrader does it, by

    # YOUR CODE HERE
    raise NotImplementedError()

using nbgrader's own ClearSolutions preprocessor (nbgrader is pinned in environment.txt; it
installs beside the pinned Jupyter without changing a pin), which also refuses a solution region
in a cell without nbgrader's solution metadata.  The checks cells stay as they are.  For a course
nbgrader grades (locked, graded checks that do not hand out the answer), see `make course`.
Outputs are cleared, so a student sees no answer.  exercises/ is not committed (.gitignore); it
is regenerated from the notebooks, never kept by hand.

A notebook it writes records so (cells.mark_written); it writes a target again only when it
wrote it and no cell's source changed since (a student's answers are kept), never over one of
its inputs nor over a file it did not write: it names the file and writes nothing.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

from ddmr.files import atomic_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
if str(ROOT / "tools") not in sys.path:
    sys.path.insert(0, str(ROOT / "tools"))
import cells  # noqa: E402  (tools/cells.py)

STUB = "raise NotImplementedError()"
TOOL = "tools/exercises.py"  # what a notebook it wrote records (cells.mark_written)


def student_version(nb):
    """A copy of the notebook `nb` with every solution region replaced by nbgrader's stub."""
    import nbformat
    from nbgrader.preprocessors import ClearSolutions, ClearOutput

    nb = nbformat.from_dict(nb)  # a copy; the preprocessors work in place
    # enforce_metadata (the default): nbgrader refuses a solution region outside a solution cell
    nb, _ = ClearSolutions().preprocess(nb, {})
    nb, _ = ClearOutput().preprocess(nb, {})
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    return nb


def stripped_cells(source_nb, student_nb):
    """Indices of the cells whose source the student version changed."""
    return [i for i, (a, b) in enumerate(zip(source_nb.cells, student_nb.cells)) if a.source != b.source]


def write(paths, out: pathlib.Path) -> list[pathlib.Path]:
    """The exercise of each derivation notebook in `paths`, written into the folder `out`.

    Every input and every target is checked before anything is written: a ValueError names the
    first that is wrong (an input that is not a derivation; a target that is an input, or a file
    this tool did not write, or one changed since: a student's work), and nothing is written."""
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file, not a folder")
    for path in paths:
        cells.derivation(path)  # a StructureError (a ValueError) names what is wrong
    targets = [out / pathlib.Path(path).name for path in paths]
    if len(set(targets)) != len(targets):
        raise ValueError(f"two notebooks given have the same name: {', '.join(map(str, paths))}")
    for target in targets:
        reason = cells.may_not_write(target, TOOL, paths)
        if reason:
            raise ValueError(f"{reason}; nothing was written (move it away, or choose another --out)")
    import nbformat  # here, after the checks: its import takes about 1.7 s

    out.mkdir(parents=True, exist_ok=True)
    for path, target in zip(paths, targets):
        nb = nbformat.read(path, as_version=4)
        student = cells.mark_written(student_version(nb), TOOL)
        with atomic_path(target) as tmp:  # an interrupt never leaves half a notebook
            nbformat.write(student, str(tmp))
        print(f"{target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}: "
              f"{len(stripped_cells(nb, student))} steps to fill in")
    return targets


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=cells.output, default=ROOT / "exercises")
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
        write(paths, args.out)
    except (ValueError, OSError) as error:  # a refusal (it names the file), or a disk's error
        sys.exit(f"tools/exercises.py: {error}")


if __name__ == "__main__":
    main(sys.argv[1:])
