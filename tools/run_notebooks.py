"""Execute notebooks in place, each in a fresh kernel, and store them deterministically.

Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]

Each notebook runs with its own folder as the working directory.  What is
written back carries no timing metadata, execution counts 1..N, and one
kernelspec, so that running twice gives identical bytes.  It is written to a
temporary file beside the notebook and renamed into place, so an interrupt
never leaves half a notebook; a notebook whose cell fails is left as it was.
"""
import json
import os
import pathlib
import sys
import tempfile
import time

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}


def normalise(nb):
    """Drop what differs between runs or machines: timings, ids of kernels, versions."""
    nb.metadata = nbformat.from_dict({"kernelspec": KERNELSPEC, "language_info": {"name": "python"}})
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        cell.metadata.pop("ExecuteTime", None)
        if cell.cell_type == "code":
            cell.outputs = merge_streams(cell.outputs)
    return nb


def merge_streams(outputs):
    """Join consecutive stream outputs of one stream: the kernel may flush a print in one
    message or in several, depending on timing, and the stored notebook must not."""
    merged = []
    for out in outputs:
        if (out.output_type == "stream" and merged and merged[-1].output_type == "stream"
                and merged[-1].name == out.name):
            merged[-1].text += out.text
        else:
            merged.append(out)
    return merged


class NotebookError(Exception):
    """A notebook that cannot be read or whose cell failed; the message names the notebook."""


def read(path: pathlib.Path):
    try:
        return nbformat.read(path, as_version=4)
    except FileNotFoundError:
        raise NotebookError(f"{path}: no such notebook") from None
    except (json.JSONDecodeError, nbformat.reader.NotJSONError, UnicodeDecodeError) as error:
        raise NotebookError(f"{path}: not a notebook (not valid JSON: {str(error).splitlines()[0]})") from None


def write(nb, path: pathlib.Path):
    """Write nb to a temporary file in the notebook's folder, then rename it onto path."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            nbformat.write(nb, handle)
        os.chmod(tmp, os.stat(path).st_mode & 0o777)   # the notebook keeps its permissions
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def run(path: pathlib.Path, timeout: int = 600) -> float:
    nb = read(path)
    start = time.perf_counter()
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                       resources={"metadata": {"path": str(path.parent)}}).execute()
    except CellExecutionError as error:
        # nbclient's message holds the cell and its traceback; the file stays as it was
        raise NotebookError(f"{path}: a cell failed (the notebook is unchanged)\n{error}") from None
    elapsed = time.perf_counter() - start
    write(normalise(nb), path)
    return elapsed


def main(argv):
    if not argv:
        sys.exit(__doc__)
    for name in argv:  # the order given (the Makefile gives name order per folder)
        path = pathlib.Path(name)
        try:
            print(f"{path}: {run(path):.1f} s", flush=True)
        except NotebookError as error:
            sys.exit(f"run_notebooks: {error}")


if __name__ == "__main__":
    main(sys.argv[1:])
