"""The test run never writes into the working tree, and it is where the perturbation sweep is
switched on.

Every file the code under test writes through ddmr.plotting (figures, tables, key_numbers.json)
goes to a temporary folder: $DDMR_FIGURES_DIR is set for the whole run, and, before nbval starts
a notebook's kernel, to a folder of that notebook's own.  After the notebook's last cell one more
test item, "written files", demands the files tools/outputs.py's WRITTEN declares for the
notebook, and no other, and holds each against the file of the same name in the tree's figures/
(what `make reproduce` last wrote; tools/outputs.py says how strictly).

`--perturb SIZE` (the perturbation sweep, tests/test_perturbation.py) gives every notebook kernel
an IPython start-up file that calls ddmr.layout.perturb_starts(SIZE), in an IPython folder of the
run's own ($IPYTHONDIR, read by IPython, not by ddmr): every integrator's initial state then moves
by the relative SIZE.  Without the option nothing is perturbed.
"""
from __future__ import annotations

import importlib.util
import os
import pathlib
import shutil
import tempfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parent
OUTPUT_VARIABLE = "DDMR_FIGURES_DIR"  # ddmr.plotting.OUTPUT_VARIABLE (not imported: keep ddmr
                                      # out of pytest's start, so that a broken ddmr fails tests)

_spec = importlib.util.spec_from_file_location("ddmr_outputs", ROOT / "tools" / "outputs.py")
outputs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(outputs)


def pytest_addoption(parser):
    parser.addoption("--perturb", metavar="SIZE", type=float, default=None,
                     help="move every integrator's initial state by the relative SIZE, in (0, 1e-6] "
                          "(such as 1e-12), in each notebook's kernel: the perturbation sweep")


def pytest_configure(config):
    config._ddmr_outputs = pathlib.Path(tempfile.mkdtemp(prefix="ddmr-test-outputs-"))
    os.environ[OUTPUT_VARIABLE] = str(config._ddmr_outputs / "unit-tests")
    size = config.getoption("--perturb")
    if size is not None:
        if not 0 < size <= 1e-6:
            raise pytest.UsageError(f"--perturb must be a relative size in (0, 1e-6], such as "
                                    f"1e-12, got {size!r}")
        os.environ["IPYTHONDIR"] = str(perturbing_ipython_dir(config._ddmr_outputs, size))


def perturbing_ipython_dir(folder, size):
    """An IPython folder in `folder` whose start-up file calls ddmr.layout.perturb_starts(size)
    in every kernel started with it as $IPYTHONDIR."""
    ipython = pathlib.Path(folder) / "ipython"
    startup = ipython / "profile_default" / "startup"
    startup.mkdir(parents=True)
    (startup / "00-ddmr-perturb.py").write_text(
        f"import ddmr.layout\nddmr.layout.perturb_starts({size!r})\n")
    return ipython


def pytest_unconfigure(config):
    folder = getattr(config, "_ddmr_outputs", None)
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)


def _notebook(item):
    """The nbval collector (IPyNbFile) of a notebook cell item, or None."""
    parent = item.parent
    return parent if type(parent).__name__ == "IPyNbFile" else None


def _folder(config, notebook) -> pathlib.Path:
    relative = pathlib.Path(str(notebook.path)).resolve().relative_to(ROOT)
    return config._ddmr_outputs / relative.with_suffix("")


class WrittenFiles(pytest.Item):
    """After a notebook's cells: it wrote the files tools/outputs.py's WRITTEN declares for it,
    and each stands for the tree's figures/."""

    def runtest(self):
        notebook = pathlib.Path(str(self.parent.path)).resolve().relative_to(ROOT).as_posix()
        found = outputs.differences(_folder(self.config, self.parent), ROOT / "figures",
                                    outputs.expected_files(notebook))
        if found:
            raise AssertionError(
                f"{self.parent.name}'s written files do not stand for the tree's figures/:\n  "
                + "\n  ".join(found) + "\nRun `make reproduce` and commit what it writes, or "
                "find what changed the figure (or what the notebook writes: tools/outputs.py's "
                "WRITTEN).")

    def reportinfo(self):
        return self.path, None, f"{self.parent.name}::written files"


#: Image outputs nbval must not compare byte for byte (it already skips PNG and JPEG): an image's
#: bytes follow the last bits of the data drawn; the written-files item compares it with a
#: tolerance instead.
IMAGE_OUTPUTS = ("image/gif",)


def pytest_collection_modifyitems(session, config, items):
    last = {}
    for index, item in enumerate(items):
        notebook = _notebook(item)
        if notebook is not None:
            last[notebook] = index
            if not set(IMAGE_OUTPUTS) <= set(notebook.skip_compare):
                notebook.skip_compare = tuple(notebook.skip_compare) + IMAGE_OUTPUTS
    for notebook, index in sorted(last.items(), key=lambda pair: -pair[1]):
        items.insert(index + 1, WrittenFiles.from_parent(notebook, name="written files"))


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    # Runs before the notebook's collector sets up (where nbval starts the kernel, which inherits
    # this environment).
    notebook = _notebook(item)
    if notebook is not None:
        folder = _folder(item.config, notebook)
        folder.mkdir(parents=True, exist_ok=True)
        os.environ[OUTPUT_VARIABLE] = str(folder)
