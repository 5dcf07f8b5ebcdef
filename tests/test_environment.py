"""The environment the Makefile builds: what it leaves out on purpose."""
import importlib.util
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_rfc3987_syntax_is_left_out_and_jsonschema_still_validates_a_notebook():
    # jsonschema imports rfc3987_syntax whenever it is installed (its "iri" format checker), and
    # that module compiles a grammar as it is imported: 1.6 s of CPU in every process that
    # imports nbformat.  The Makefile removes it after installing environment.txt.
    assert "rfc3987-syntax" in (ROOT / "Makefile").read_text()
    assert importlib.util.find_spec("rfc3987_syntax") is None, (
        "rfc3987_syntax is installed: this .venv predates the Makefile's removal of it; rebuild "
        "it with `make clean-venv` and then `make test`")
    # a fresh process, as nbgrader's commands are: nbformat validates, no grammar is compiled
    done = subprocess.run(
        [sys.executable, "-c", "import sys, nbformat; nbformat.validate(nbformat.v4.new_notebook()); "
         "print(sorted(m for m in sys.modules if m.split('.')[0] in ('rfc3987_syntax', 'lark')))"],
        capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and done.stdout.strip() == "[]", done.stdout + done.stderr
