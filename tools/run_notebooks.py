"""Execute notebooks in place, each in a fresh kernel, and store them deterministically.

Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]

Each notebook runs with its own folder as the working directory, and writes its figures, tables
and JSON to this checkout's figures/ ($DDMR_FIGURES_DIR, unless it is set already).  What is
written back carries no timing metadata, execution counts 1..N, and one
kernelspec, so that running twice gives identical bytes.  It is written to a
temporary file beside the notebook and renamed into place, so an interrupt
never leaves half a notebook; a notebook whose cell fails is left as it was.
"""
import json
import os
import pathlib
import sys
import time

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

from ddmr.files import atomic_path

#: The checkout's figures/, where the notebooks it runs write (ddmr.plotting.figures_dir).
FIGURES = pathlib.Path(__file__).resolve().parent.parent / "figures"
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
    """The notebook at path, valid against its schema, or NotebookError naming path."""
    try:
        nb = nbformat.read(path, as_version=4)
        nbformat.validate(nb)
        return nb
    except FileNotFoundError:
        raise NotebookError(f"{path}: no such notebook") from None
    except IsADirectoryError:
        raise NotebookError(f"{path}: a folder, not a notebook") from None
    except OSError as error:
        raise NotebookError(f"{path}: cannot be read ({error.strerror})") from None
    except (json.JSONDecodeError, nbformat.reader.NotJSONError, UnicodeDecodeError) as error:
        raise NotebookError(f"{path}: not a notebook (not valid JSON: {str(error).splitlines()[0]})") from None
    except (nbformat.ValidationError, nbformat.NBFormatError) as error:   # JSON, not a notebook
        raise NotebookError(f"{path}: not a notebook ({str(error).strip().splitlines()[0]})") from None
    except (AttributeError, KeyError, TypeError, ValueError):   # what nbformat meets in a list, a string
        raise NotebookError(f"{path}: not a notebook (its JSON is not an object with nbformat, "
                            f"metadata and cells)") from None


def run(path: pathlib.Path, timeout: int = 600) -> float:
    """Execute the notebook at path in a fresh kernel and write it back (ddmr.files.atomic_path:
    the temporary file is made before the notebook runs, so that a folder that cannot be written
    is reported at once, not after the run; a failure leaves the file as it was)."""
    nb = read(path)
    writing = ran = False
    try:
        with atomic_path(path) as tmp:
            ran = True
            start = time.perf_counter()
            try:
                NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                               resources={"metadata": {"path": str(path.parent)}}).execute()
            except CellExecutionError as error:
                # nbclient's message holds the cell and its traceback; the file stays as it was
                raise NotebookError(f"{path}: a cell failed (the notebook is unchanged)\n{error}") from None
            elapsed = time.perf_counter() - start
            writing = True
            nbformat.write(normalise(nb), str(tmp))
    except OSError as error:
        if not ran:
            raise NotebookError(f"{path}: its folder cannot be written ({error.strerror}), so the "
                                f"executed notebook could not be stored; nothing was run") from None
        if writing:
            raise NotebookError(f"{path}: the executed notebook could not be written "
                                f"({error.strerror}); the file is unchanged") from None
        raise
    return elapsed


def main(argv):
    if not argv:
        sys.exit(__doc__)
    if not os.environ.get("DDMR_FIGURES_DIR", "").strip():   # the kernels inherit it
        os.environ["DDMR_FIGURES_DIR"] = str(FIGURES)
    for name in argv:  # the order given (the Makefile gives name order per folder)
        path = pathlib.Path(name)
        try:
            print(f"{path}: {run(path):.1f} s", flush=True)
        except NotebookError as error:
            sys.exit(f"run_notebooks: {error}")


if __name__ == "__main__":
    main(sys.argv[1:])
