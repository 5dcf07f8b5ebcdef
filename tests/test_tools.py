"""The repository's tools: tools/run_notebooks.py and tools/errata.py name the file they cannot
read or write (and the runner checks before running), the runner keeps a notebook whose cell fails,
writes through a symlink, and reports a kernel that dies, a cell that never ends and a kill in one
line, leaving no temporary file and no kernel behind; the build folder is ignored."""
import contextlib
import importlib.util
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _runner(*args, cwd=ROOT):
    """The real command line, in a fresh interpreter: its exit status, its stdout and stderr."""
    return subprocess.run([sys.executable, str(ROOT / "tools" / "run_notebooks.py"), *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=120)


def _load_runner():
    spec = importlib.util.spec_from_file_location("run_notebooks", ROOT / "tools" / "run_notebooks.py")
    runner = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(runner)
    return runner


@contextlib.contextmanager
def _signals_kept():
    """The runner sets SIGTERM's and SIGHUP's handlers (and nbclient SIGINT's): run in this
    process, they are put back after it, so that this pytest worker keeps its own."""
    saved = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for sig, handler in saved.items():
            signal.signal(sig, handler)


def _main(capfd, *args):
    """tools/run_notebooks.py's main(args) in this process, as the interpreter would end it:
    (exit status, stdout, stderr), a sys.exit(message)'s message on stderr with status 1.
    capfd reads file descriptors 1 and 2, so a kernel that wrote to the runner's terminal would
    show in them as it would in a fresh process's; any other exception fails the test with its
    traceback.  In process, not a fresh interpreter: nbformat and nbclient are imported once
    (about 1.7 s each time otherwise); the tests that are about the process (a signal's exit
    status, the command line) use _runner."""
    runner = _load_runner()
    capfd.readouterr()
    status = 0
    with _signals_kept():
        try:
            runner.main([str(a) for a in args])
        except SystemExit as stop:
            status = stop.code if isinstance(stop.code, int) or stop.code is None else 1
            if isinstance(stop.code, str):
                sys.stderr.write(stop.code + "\n")
    out, err = capfd.readouterr()
    return subprocess.CompletedProcess(["tools/run_notebooks.py", *map(str, args)], status or 0, out, err)


@pytest.mark.slow
def test_runner_names_a_missing_or_broken_file(tmp_path, capfd):
    missing = _main(capfd, tmp_path / "nope.ipynb")
    assert missing.returncode != 0 and "nope.ipynb" in missing.stderr and "Traceback" not in missing.stderr
    broken = tmp_path / "broken.ipynb"
    broken.write_text("{not json")
    result = _main(capfd, broken)
    assert result.returncode != 0 and "broken.ipynb" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.slow
def test_runner_names_the_notebook_whose_cell_fails_and_keeps_it(tmp_path, capfd):
    import nbformat
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("assert 1 == 2, 'planted'")])
    path = tmp_path / "failing.ipynb"
    nbformat.write(nb, path)
    before = path.read_bytes()
    result = _main(capfd, path)
    assert result.returncode != 0 and "failing.ipynb" in result.stderr and "planted" in result.stderr
    assert path.read_bytes() == before


def test_build_folder_is_ignored():
    assert "build/" in (ROOT / ".gitignore").read_text().split()


# --- hostile input -------------------------------------------------------------------------------

def _run_in_process(path):
    """tools/run_notebooks.py's main() on path, in this process (its imports take seconds): the
    message it exits with; any other exception fails the test with its traceback."""
    runner = _load_runner()
    with pytest.raises(SystemExit) as exit:
        runner.main([str(path)])
    return str(exit.value.code)


def _errata(*args):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "errata.py"), *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


@contextlib.contextmanager
def _unwritable(path):
    """path made unwritable (mode 0555 or 0444, and immutable when root can do that), or skip."""
    mode = path.stat().st_mode
    path.chmod(0o555 if path.is_dir() else 0o444)
    immutable = os.geteuid() == 0 and subprocess.run(["chattr", "+i", str(path)],
                                                     capture_output=True).returncode == 0
    try:
        try:
            with open(path / "probe" if path.is_dir() else path, "a"):
                writable = True
        except OSError:
            writable = False
        if writable:
            pytest.skip(f"cannot make {path} unwritable here")
        yield path
    finally:
        if immutable:
            subprocess.run(["chattr", "-i", str(path)], check=True)
        path.chmod(mode)


@pytest.mark.parametrize("name, content", [
    ("object.ipynb", '{"a": 1}'), ("list.ipynb", "[]"), ("string.ipynb", '"text"'),
    ("v5.ipynb", '{"nbformat": 5, "nbformat_minor": 0, "metadata": {}, "cells": "x"}'),
    ("schema.ipynb", '{"nbformat": 4, "nbformat_minor": 5, "cells": [{"cell_type": "code"}], "metadata": {}}'),
    ("folder.ipynb", None), ("binary.ipynb", b"\x89PNG\r\n\x00\xff")])
def test_runner_names_every_file_that_is_not_a_notebook(tmp_path, name, content):
    path = tmp_path / name
    if content is None:
        path.mkdir()
    elif isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    message = _run_in_process(path)
    assert message.startswith(f"run_notebooks: {path}: ")
    assert "not a notebook" in message or "a folder, not a notebook" in message


def test_runner_checks_that_the_notebook_can_be_written_before_running_it(tmp_path):
    import nbformat
    marker = tmp_path / "ran"
    folder = tmp_path / "read-only"
    folder.mkdir()
    path = folder / "slow.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        f"open({str(marker)!r}, 'w').close()")]), path)
    before = path.read_bytes()
    with _unwritable(folder):
        message = _run_in_process(path)
    assert message.startswith(f"run_notebooks: {path}: its folder cannot be written")
    assert "nothing was run" in message
    assert not marker.exists() and path.read_bytes() == before


@pytest.mark.parametrize("kind", ["missing", "folder", "binary"])
def test_errata_tool_names_a_file_it_cannot_read(tmp_path, kind):
    path = tmp_path / "errata.md"
    if kind == "folder":
        path.mkdir()
    elif kind == "binary":
        path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff\xfe")
    result = _errata("--file", path)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"errata: {path}: ")


def test_errata_tool_names_a_file_it_cannot_write(tmp_path):
    path = tmp_path / "paper_errata.md"
    text = (ROOT / "paper_errata.md").read_text()
    stale = text.replace("<!-- summary:start -->\n", "<!-- summary:start -->\nstale\n", 1)
    path.write_text(stale)
    with _unwritable(path):
        result = _errata("--file", path, "--write")
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert f"errata: {path}: cannot be written" in result.stderr and path.read_text() == stale


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
@pytest.mark.parametrize("version, ok", [((3, 11, 2), False), ((3, 11, 4), False), ((3, 11, 5), True),
                                         ((3, 13, 0), True)])
def test_make_says_which_python_it_found_and_which_it_needs(tmp_path, version, ok):
    # a python3 that reports `version` (Debian bookworm's is 3.11.2; soupsieve 4.1.4 needs 3.11.5)
    fake = tmp_path / "python3"
    fake.write_text(f"#!{sys.executable}\nimport sys\ncode = sys.argv[2]\n"
                    f"sys.version_info = {(*version, 'final', 0)!r}\nexec(code)\n")
    fake.chmod(0o755)
    # --no-print-directory: under a make that ran `make -C` (make bench's fresh clone), MAKEFLAGS
    # carries -w, and make would print "Entering directory" lines around the message
    result = subprocess.run(["make", "-s", "--no-print-directory", "python-version", f"PYTHON={fake}"],
                            cwd=ROOT, capture_output=True, text=True, timeout=60)
    line = ".".join(map(str, version))
    assert (result.returncode == 0) is ok
    assert result.stdout.splitlines() == [f"{sys.executable} is Python {line}; ddmr needs Python >= 3.11.5"
                                          + ("" if ok else ": set PYTHON=/path/to/a newer python3")]


@pytest.mark.slow
def test_the_python_floor_is_what_the_pins_need():
    # the highest Requires-Python lower bound among the installed pins is pyproject's floor
    import importlib.metadata
    import tomllib
    from packaging.specifiers import SpecifierSet
    floor = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"]
    pins = {line.split("==")[0].strip().lower().replace("_", "-")
            for name in ("environment.txt", "environment-nodeps.txt")
            for line in (ROOT / name).read_text().splitlines() if "==" in line.split("#")[0]}
    needs = {}
    for dist in importlib.metadata.distributions():
        name = dist.metadata["Name"].lower().replace("_", "-")
        if name in pins and dist.metadata.get("Requires-Python"):
            needs[name] = SpecifierSet(dist.metadata["Requires-Python"])
    assert len(needs) > 100
    candidates = [f"3.11.{patch}" for patch in range(20)] + ["3.12.0", "3.13.0"]
    lowest = next(v for v in candidates if all(s.contains(v) for s in needs.values()))
    assert floor == f">={lowest}", sorted(n for n, s in needs.items() if not s.contains("3.11.0"))
    assert (ROOT / "README.md").read_text().count(f"Python {lowest} or newer") >= 1


# --- run_notebooks.py: a symlink, a kernel that dies, a cell that never ends, a kill --------------

def _notebook(path, *sources):
    import nbformat
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources]), path)
    return path


def _leftovers(*folders):
    return sorted(p.name for folder in folders for p in folder.iterdir() if ".tmp" in p.name)


@pytest.mark.slow
def test_runner_writes_through_a_symlinked_notebook(tmp_path, capfd):
    (tmp_path / "real").mkdir()
    target = _notebook(tmp_path / "real" / "nb.ipynb", "print(6 * 7)")
    link = tmp_path / "link.ipynb"
    link.symlink_to(pathlib.Path("real") / "nb.ipynb")
    result = _main(capfd, link)
    assert result.returncode == 0, result.stderr
    assert link.is_symlink() and link.resolve() == target.resolve()
    import nbformat
    assert nbformat.read(target, as_version=4).cells[0].outputs[0].text == "42\n"
    assert _leftovers(tmp_path, tmp_path / "real") == []


@pytest.mark.slow
def test_runner_names_a_kernel_that_dies_and_keeps_the_notebook(tmp_path, capfd):
    path = _notebook(tmp_path / "dies.ipynb", "x = 1",
                     "import os, sys\nprint('last words', file=sys.__stderr__, flush=True)\nos._exit(1)",
                     "y = 2")
    before = path.read_bytes()
    result = _main(capfd, path)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr == (f"run_notebooks: {path}: the kernel died while running cell 2 "
                             f"(last words) (the notebook is unchanged)\n")
    assert path.read_bytes() == before and _leftovers(tmp_path) == []


@pytest.mark.slow
def test_runner_bounds_a_cell_that_never_ends(tmp_path):
    path = _notebook(tmp_path / "slow.ipynb", "x = 1", "import time\ntime.sleep(60)", "y = 2")
    before = path.read_bytes()
    runner = _load_runner()
    with pytest.raises(runner.NotebookError) as error, _signals_kept():
        runner.run(path, timeout=2)
    assert str(error.value) == (f"{path}: cell 2 ran longer than 2 s, the limit for a cell "
                                f"(the notebook is unchanged)")
    assert path.read_bytes() == before and _leftovers(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP])
def test_a_killed_runner_leaves_no_temporary_and_no_kernel(tmp_path, sig):
    # a fresh process: the signal, the runner's exit status on it and its kernel's end are the test
    pid = tmp_path / "kernel.pid"
    path = _notebook(tmp_path / "long.ipynb", f"import os, time\nopen({str(pid)!r}, 'w').write("
                     f"str(os.getpid()))\ntime.sleep(120)")
    before = path.read_bytes()
    process = subprocess.Popen([sys.executable, str(ROOT / "tools" / "run_notebooks.py"), str(path)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (pid.exists() and pid.read_text()) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert _leftovers(tmp_path), "the runner had not made its temporary file"   # the writer's
    process.send_signal(sig)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130 and stderr == (
        f"run_notebooks: interrupted while running {path}; the notebook is unchanged\n")
    assert path.read_bytes() == before and _leftovers(tmp_path) == []
    kernel = int(pid.read_text())
    deadline = time.monotonic() + 30
    while _alive(kernel) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _alive(kernel), "the notebook's kernel outlived the runner"


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return pathlib.Path(f"/proc/{pid}/stat").is_file() and \
        pathlib.Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="needs git")
@pytest.mark.parametrize("name", ["reproduce/.01_main_scenario.ipynb.k3j2x9.tmp.ipynb",
                                  "figures/.fig3_path.svg.a8b7c6.tmp.svg", "figures/.notes.q1w2e3.tmp"])
def test_a_temporary_left_by_a_killed_writer_is_ignored_by_git(name):
    # SIGKILL leaves ddmr.files.atomic_path's temporary behind: git must not offer to commit it
    result = subprocess.run(["git", "check-ignore", "--no-index", "-q", name], cwd=ROOT)
    assert result.returncode == 0, f"{name} is not ignored (.gitignore)"


@pytest.mark.slow
@pytest.mark.parametrize("args, status, says", [
    ([], 2, "Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]"),
    (["--help"], 0, "Usage: python tools/run_notebooks.py NOTEBOOK [NOTEBOOK ...]"),
    (["--jobs", "2"], 2, "run_notebooks: --jobs: not an option (it takes notebooks only)"),
])
def test_runner_refuses_odd_arguments(args, status, says):
    # the real command line, in a fresh interpreter: its usage comes before the imports of
    # nbformat, nbclient and ddmr (1.7 s), which -X importtime shows were not made
    result = subprocess.run([sys.executable, "-X", "importtime", str(ROOT / "tools" / "run_notebooks.py"),
                             *args], capture_output=True, text=True, cwd=ROOT, timeout=120)
    imported = [line.split("|")[-1].strip() for line in result.stderr.splitlines()
                if line.startswith("import time:")]
    stderr = "".join(line + "\n" for line in result.stderr.splitlines() if not line.startswith("import time:"))
    assert result.returncode == status and "Traceback" not in stderr
    assert says in (result.stdout if status == 0 else stderr)
    assert not {"nbformat", "nbclient", "ddmr"} & set(imported), "imported before the usage"


def test_interrupt_checker_refuses_arguments():
    result = subprocess.run(["bash", str(ROOT / "tools" / "check_interrupts.sh"), "now"],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 2 and result.stderr.startswith("Usage: tools/check_interrupts.sh")
