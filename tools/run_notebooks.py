"""Execute notebooks in place, each in a fresh kernel, and store them deterministically.

Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]

Each notebook runs with its own folder as the working directory.  What is
written back carries no timing metadata, execution counts 1..N, and one
kernelspec, so that running twice gives identical bytes.
"""
import pathlib
import sys
import time

import nbformat
from nbclient import NotebookClient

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


def run(path: pathlib.Path, timeout: int = 600) -> float:
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    elapsed = time.perf_counter() - start
    nbformat.write(normalise(nb), path)
    return elapsed


def main(argv):
    if not argv:
        sys.exit(__doc__)
    for name in argv:  # the order given (the Makefile gives name order per folder)
        path = pathlib.Path(name)
        print(f"{path}: {run(path):.1f} s", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
