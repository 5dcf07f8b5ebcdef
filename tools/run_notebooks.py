"""Execute notebooks in place, each in a fresh kernel, and store them deterministically.

Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]

Each notebook runs with its own folder as the working directory, and writes its figures, tables
and JSON to this checkout's figures/ ($DDMR_FIGURES_DIR, unless it is set already).  What is
written back carries no timing metadata, execution counts 1..N, and one
kernelspec, so that running twice gives identical bytes.  It is written to a
temporary file beside the notebook and renamed into place, so an interrupt
(Ctrl-C, SIGTERM, SIGHUP) never leaves half a notebook; a symlinked notebook
stays a link, its target rewritten.  A notebook whose cell fails, whose kernel
dies or whose cell runs longer than TIMEOUT seconds is left as it was.
"""
import functools
import json
import os
import pathlib
import signal
import sys
import tempfile
import time

# nbformat, nbclient and ddmr are imported where a notebook is read or run, not here: importing
# them takes about 1.7 s, which a mistyped command line should not wait for to hear its usage.

#: The checkout's figures/, where the notebooks it runs write (ddmr.plotting.figures_dir).
FIGURES = pathlib.Path(__file__).resolve().parent.parent / "figures"
KERNELSPEC = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
TIMEOUT = 600  # seconds for one cell (the slowest, extensions/07's contact runs, take about 60)


def normalise(nb):
    """Drop what differs between runs or machines: timings, ids of kernels, versions."""
    import nbformat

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
    import nbformat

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


@functools.cache
def _client_class():
    """nbclient's NotebookClient, told apart when its own SIGINT/SIGTERM handler ends the kernel
    (a class made on first use: see the imports).

    While a notebook runs, nbclient answers SIGINT and SIGTERM by shutting the kernel down; the
    running cell then fails as if the kernel had died, and nbclient's second clean-up (of a
    kernel already gone) fails on an assert.  Here the clean-up runs once, and a clean-up that
    comes while a cell runs marks the run as interrupted."""
    from nbclient import NotebookClient

    class Client(NotebookClient):
        interrupted = False
        _in_cell = False
        running = 0   # the code cell running (1..N), or that ran last

        async def async_execute_cell(self, cell, cell_index, *args, **kwargs):
            self._in_cell = True
            self.running = sum(c.cell_type == "code" for c in self.nb.cells[:cell_index + 1])
            try:
                return await super().async_execute_cell(cell, cell_index, *args, **kwargs)
            finally:
                self._in_cell = False

        async def _async_cleanup_kernel(self):
            self.interrupted |= self._in_cell
            if self.km is not None:
                await super()._async_cleanup_kernel()

    return Client


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _hang_up(signum, frame):   # as SIGTERM, which nbclient's handler answers while a notebook runs
    os.kill(os.getpid(), signal.SIGTERM)


def _on_signals():
    """SIGTERM and SIGHUP end the run as Ctrl-C does (set again before each notebook: nbclient
    resets SIGTERM's handler when a notebook ends)."""
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGHUP, _hang_up)


def _execute(client, log):
    """Run the notebook; the kernel's own messages (its log, a C library's output, a crash's last
    words) go to `log`, not to the terminal: what a cell prints reaches the notebook anyway."""
    try:
        client.execute(stderr=log)
    except Exception:
        if client.interrupted:   # nbclient's SIGINT/SIGTERM handler ended the kernel
            raise KeyboardInterrupt from None
        raise


def _last_words(log) -> str:
    """The kernel's last line on stderr that is not its routine log, as ' (LINE)', or ''."""
    log.seek(0)
    lines = [line.strip() for line in log.read().decode(errors="replace").splitlines()]
    said = [line for line in lines if line and not line.startswith("[IPKernelApp]")]
    return f" ({said[-1][:200]})" if said else ""


def run(path: pathlib.Path, timeout: int = TIMEOUT) -> float:
    """Execute the notebook at path in a fresh kernel and write it back (ddmr.files.atomic_path:
    the temporary file is made before the notebook runs, so that a folder that cannot be written
    is reported at once, not after the run; a failure leaves the file as it was).  A symlink is
    written through: its target is replaced, the link kept."""
    import nbformat
    from jupyter_client.kernelspec import NoSuchKernel
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    from ddmr.files import atomic_path

    nb = read(path)
    writing = ran = False
    try:
        with atomic_path(path.resolve()) as tmp:
            ran = True
            start = time.perf_counter()
            client = _client_class()(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                             resources={"metadata": {"path": str(path.parent)}})
            _on_signals()
            try:
                with tempfile.TemporaryFile() as log:
                    try:
                        _execute(client, log)
                    except DeadKernelError:
                        raise NotebookError(f"{path}: the kernel died while running cell "
                                            f"{client.running}{_last_words(log)} (the notebook is "
                                            f"unchanged)") from None
            except CellExecutionError as error:
                # nbclient's message holds the cell and its traceback; the file stays as it was
                raise NotebookError(f"{path}: a cell failed (the notebook is unchanged)\n{error}") from None
            except CellTimeoutError:
                raise NotebookError(f"{path}: cell {client.running} ran longer than {timeout} s, the "
                                    f"limit for a cell (the notebook is unchanged)") from None
            except NoSuchKernel:
                raise NotebookError(f"{path}: no Jupyter kernel named python3 (install ipykernel "
                                    f"in this environment); nothing was run") from None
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
    usage = __doc__.split("\n\n")[1]
    if argv in (["-h"], ["--help"]):
        print(usage)
        return
    if not argv:
        print(usage, file=sys.stderr)
        sys.exit(2)
    options = [a for a in argv if a.startswith("-")]
    if options:
        print(f"run_notebooks: {options[0]}: not an option (it takes notebooks only)\n{usage}",
              file=sys.stderr)
        sys.exit(2)
    if not os.environ.get("DDMR_FIGURES_DIR", "").strip():   # the kernels inherit it
        os.environ["DDMR_FIGURES_DIR"] = str(FIGURES)
    for name in argv:  # the order given (the Makefile gives name order per folder)
        path = pathlib.Path(name)
        try:
            print(f"{path}: {run(path):.1f} s", flush=True)
        except NotebookError as error:
            sys.exit(f"run_notebooks: {error}")
        except KeyboardInterrupt:
            print(f"run_notebooks: interrupted while running {path}; the notebook is unchanged",
                  file=sys.stderr)
            sys.exit(130)


if __name__ == "__main__":
    main(sys.argv[1:])
